#pragma once
// The factor of a down-weighted GNSS fix (FilterOptions::gnss_downweight_below_chi2): a fix beyond
// the gate is applied with R scaled by lambda, chosen so that its normalised innovation
// y^T (H P H^T + lambda R)^-1 y equals the gate (Chang 2014, "Robust Kalman filtering based on
// Mahalanobis distance as outlier judging criterion", J. Geodesy 88). It is solved on the
// diagonal of S, which the gate test already has: the NIS is monotone in lambda there, so a
// bisection in log lambda finds it; no library root finder is needed for one scalar.
#include <Eigen/Core>
#include <cmath>

namespace dkf::filter {

/// y: the innovation; s_diag: the diagonal of S = H P H^T + R; sigma_m: the fix's sigmas (R's
/// square root); gate_chi2 > 0. At least 1 (a fix already within the gate keeps its R).
inline double downweight_factor(const Eigen::Vector3d& y, const Eigen::Vector3d& s_diag,
                                const Eigen::Vector3d& sigma_m, double gate_chi2) {
  const Eigen::Vector3d r_m2 = sigma_m.cwiseAbs2();
  const Eigen::Vector3d hph = (s_diag - r_m2).cwiseMax(0.0);
  const auto nis = [&](double lambda) {
    return (y.cwiseAbs2().array() / (hph + lambda * r_m2).array()).sum();
  };
  if (nis(1.0) <= gate_chi2) return 1.0;
  double lo = 0.0, hi = std::log(1e12);
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (nis(std::exp(mid)) > gate_chi2 ? lo : hi) = mid;
  }
  return std::exp(hi);
}

}  // namespace dkf::filter
