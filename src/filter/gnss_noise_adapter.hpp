#pragma once
// GNSS noise adapted from the innovations (innovation-based adaptive estimation: Mohamed & Schwarz
// 1999, "Adaptive Kalman filtering for INS/GPS", J. Geodesy 73, Eq. 31, diagonal form): the
// innovation y = z - H x- of a consistent filter has covariance S = H P- H^T + R, so
// R_hat = E[y y^T] - H P- H^T. Per axis, both expectations are exponentially weighted averages over
// the accepted updates with time constant tau; the sigma used for a fix is sqrt(R_hat), bounded
// below by min_fraction times the receiver's (or configured) sigma and above by sigma_max. Why:
// KITTI's GNSS is the OXTS solution, whose errors are correlated over seconds
// (data/kitti/extract_100hz/ NOTES-consistency.md), and an RTKLIB sigma is a formal one; both make
// the filter's S too small, and a gate on such an S rejects genuine fixes.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace dkf::filter {

struct GnssNoiseAdaptation {
  double time_constant_s = 0.0;  ///< tau of the averages; 0: off (the fix's sigmas as given)
  double sigma_max = 10.0;       ///< cap on the adapted sigma (m for positions, m/s for velocities)
  /// The estimate is used once the averages hold this much weight (1 - exp(-t/tau) after t).
  double min_weight = 0.5;
  /// The adapted sigma is at least this fraction of the fix's own: 1 only ever widens it; below 1
  /// it may also narrow a configured floor that is wider than the data's noise.
  double min_fraction = 1.0;
};

/// A plain value (copied with the filter).
class GnssNoiseAdapter {
 public:
  GnssNoiseAdapter() = default;
  explicit GnssNoiseAdapter(const GnssNoiseAdaptation& o) : opt_(o) {}

  bool enabled() const { return opt_.time_constant_s > 0.0; }

  /// The standard deviations to use for a fix whose own are sigma_fix.
  Eigen::Vector3d sigma(const Eigen::Vector3d& sigma_fix) const {
    if (!enabled() || weight_ < opt_.min_weight) return sigma_fix;
    Eigen::Vector3d s;
    for (int i = 0; i < 3; ++i) {
      const double r_hat = (mean_y2_(i) - mean_hph_(i)) / weight_;
      const double adapted = r_hat > 0.0 ? std::min(std::sqrt(r_hat), opt_.sigma_max) : 0.0;
      s(i) = std::max(opt_.min_fraction * sigma_fix(i), adapted);
    }
    return s;
  }

  /// After an accepted update at t_s: its innovation y and the diagonal of H P- H^T.
  void observe(double t_s, const Eigen::Vector3d& y, const Eigen::Vector3d& hph_diag) {
    if (!enabled()) return;
    const double dt = has_last_ ? std::max(0.0, t_s - last_t_s_) : 0.0;
    // Bias-corrected exponential average: the weights of the samples so far sum to weight_.
    const double keep = has_last_ ? std::exp(-dt / opt_.time_constant_s) : 0.0;
    const double a = 1.0 - std::exp(-std::max(dt, 1e-3) / opt_.time_constant_s);
    mean_y2_ = keep * mean_y2_ + a * y.cwiseAbs2();
    mean_hph_ = keep * mean_hph_ + a * hph_diag;
    weight_ = keep * weight_ + a;
    last_t_s_ = t_s;
    has_last_ = true;
  }

 private:
  GnssNoiseAdaptation opt_;
  Eigen::Vector3d mean_y2_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_hph_ = Eigen::Vector3d::Zero();
  double weight_ = 0.0;
  double last_t_s_ = 0.0;
  bool has_last_ = false;
};

}  // namespace dkf::filter
