#include "eval/allan.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace dkf::eval {

std::vector<AllanPoint> overlapping_allan_deviation(std::span<const double> x, double tau0_s,
                                                    int points_per_decade) {
  if (!(tau0_s > 0.0)) throw std::invalid_argument("allan: sample interval must be positive");
  const std::size_t n = x.size();
  std::vector<AllanPoint> out;
  if (n < 3) return out;
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(n);
  // theta[k] = sum of the first k (mean-removed) increments, compensated (Kahan) so a long record
  // keeps its last digits.
  std::vector<double> theta(n + 1, 0.0);
  double sum = 0.0, comp = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double y = (x[k] - mean) - comp;
    const double t = sum + y;
    comp = (t - sum) - y;
    sum = t;
    theta[k + 1] = sum;
  }
  const std::size_t m_max = (n - 1) / 2;
  std::size_t last = 0;
  for (int i = 0;; ++i) {
    const auto m = static_cast<std::size_t>(
        std::floor(std::pow(10.0, static_cast<double>(i) / points_per_decade)));
    if (m > m_max) break;
    if (m == last) continue;
    last = m;
    const std::size_t terms = n + 1 - 2 * m;  // theta has n + 1 entries
    double acc = 0.0;
    for (std::size_t k = 0; k < terms; ++k) {
      const double d = theta[k + 2 * m] - 2.0 * theta[k + m] + theta[k];
      acc += d * d;
    }
    const double tau = static_cast<double>(m) * tau0_s;
    out.push_back({tau, std::sqrt(acc / (2.0 * tau * tau * static_cast<double>(terms))), terms, m});
  }
  return out;
}

AllanFit fit_allan(const std::vector<AllanPoint>& all, double white_tau_max_s, double min_clusters,
                   double fit_tau_max_s) {
  AllanFit f;
  std::vector<AllanPoint> c;
  for (const AllanPoint& p : all) {
    const double clusters = static_cast<double>(p.terms) / static_cast<double>(p.m);
    if (clusters >= min_clusters && (fit_tau_max_s <= 0.0 || p.tau_s <= fit_tau_max_s) &&
        p.adev > 0.0)
      c.push_back(p);
  }
  if (c.empty()) return f;

  // Graphical readings. log sigma = log N - 0.5 log tau: with the slope fixed the intercept is a
  // mean.
  double s = 0.0;
  int cnt = 0;
  for (const AllanPoint& p : c) {
    if (p.tau_s > white_tau_max_s && cnt > 0) break;
    s += std::log(p.adev) + 0.5 * std::log(p.tau_s);
    ++cnt;
  }
  f.white_slope = std::exp(s / cnt);
  std::size_t imin = 0;
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c[i].adev < c[imin].adev) imin = i;
  f.bias_instability_min = c[imin].adev / 0.664;
  f.bias_instability_tau_s = c[imin].tau_s;

  // Joint fit, linear in (N^2, (0.664 B)^2, K^2). The variance of an Allan variance estimate is
  // about 2 sigma^4 / edf with edf ~ the cluster count, so each squared residual is weighted by
  // clusters / sigma^4 (relative errors). Terms that come out negative are dropped and the rest
  // refitted.
  const double kBi = 2.0 * std::log(2.0) / M_PI;  // (0.664)^2
  std::array<bool, 3> active{true, true, true};
  Eigen::Vector3d coef = Eigen::Vector3d::Zero();
  for (int pass = 0; pass < 3; ++pass) {
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (const AllanPoint& p : c) {
      const double v = p.adev * p.adev;
      const double w = static_cast<double>(p.terms) / static_cast<double>(p.m) / (v * v);
      const Eigen::Vector3d phi(active[0] ? 1.0 / p.tau_s : 0.0, active[1] ? 1.0 : 0.0,
                                active[2] ? p.tau_s / 3.0 : 0.0);
      A += w * phi * phi.transpose();
      b += w * v * phi;
    }
    for (int j = 0; j < 3; ++j)
      if (!active[j]) A(j, j) = 1.0;
    coef = A.ldlt().solve(b);
    bool changed = false;
    for (int j = 0; j < 3; ++j)
      if (active[j] && coef[j] < 0.0) active[j] = false, changed = true;
    if (!changed) break;
  }
  f.white = active[0] ? std::sqrt(std::max(coef[0], 0.0)) : 0.0;
  f.bias_instability = active[1] ? std::sqrt(std::max(coef[1], 0.0) / kBi) : 0.0;
  f.rate_random_walk = active[2] ? std::sqrt(std::max(coef[2], 0.0)) : 0.0;
  return f;
}

}  // namespace dkf::eval
