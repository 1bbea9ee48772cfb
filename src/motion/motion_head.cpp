#include "motion/motion_head.hpp"

#include <algorithm>
#include <cmath>

namespace dkf::motion {

namespace {

double sigmoid(double z) {
  // Split by sign so that exp never overflows.
  if (z >= 0.0) return 1.0 / (1.0 + std::exp(-z));
  const double e = std::exp(z);
  return e / (1.0 + e);
}

/// log sigma in [log lo, log hi] and its derivative with respect to z.
struct Bounded {
  double log_sigma, dlog_dz;
};
Bounded bounded_log_sigma(double z, double lo, double hi) {
  const double a = std::log(lo), b = std::log(hi), s = sigmoid(z);
  return {a + (b - a) * s, (b - a) * s * (1.0 - s)};
}

/// Gaussian NLL of the residual r under sigma = exp(log_sigma), without the constant, and its
/// derivative with respect to log sigma.
double nll(double r, double log_sigma, double& dlog) {
  const double q = r * r * std::exp(-2.0 * log_sigma);
  dlog = 1.0 - q;
  return log_sigma + 0.5 * q;
}

}  // namespace

HeadOutput decode(const HeadSpec& s, const Head& z) {
  HeadOutput o;
  o.sigma_lat_mps =
      std::exp(bounded_log_sigma(z[0], s.sigma_lat_min_mps, s.sigma_lat_max_mps).log_sigma);
  o.sigma_up_mps =
      std::exp(bounded_log_sigma(z[1], s.sigma_lat_min_mps, s.sigma_lat_max_mps).log_sigma);
  o.forward_speed_mps = s.speed_mean_mps + s.speed_std_mps * z[2];
  o.sigma_forward_mps =
      std::exp(bounded_log_sigma(z[3], s.sigma_fwd_min_mps, s.sigma_fwd_max_mps).log_sigma);
  o.p_stationary = sigmoid(z[4]);
  return o;
}

double head_loss(const HeadSpec& s, const Head& z, const HeadTarget& t, Head& dz,
                 LossParts* parts) {
  LossParts p{};
  double dlog = 0.0;
  const Bounded lat = bounded_log_sigma(z[0], s.sigma_lat_min_mps, s.sigma_lat_max_mps);
  p[0] = nll(t.v_lat_mps, lat.log_sigma, dlog);
  dz[0] = dlog * lat.dlog_dz;
  const Bounded up = bounded_log_sigma(z[1], s.sigma_lat_min_mps, s.sigma_lat_max_mps);
  p[1] = nll(t.v_up_mps, up.log_sigma, dlog);
  dz[1] = dlog * up.dlog_dz;
  const Bounded fwd = bounded_log_sigma(z[3], s.sigma_fwd_min_mps, s.sigma_fwd_max_mps);
  const double mu = s.speed_mean_mps + s.speed_std_mps * z[2];
  const double r = t.v_fwd_mps - mu;
  p[2] = nll(r, fwd.log_sigma, dlog);
  dz[3] = dlog * fwd.dlog_dz;
  // d/dmu of 0.5 r^2 / sigma^2 = -r / sigma^2.
  dz[2] = -r * std::exp(-2.0 * fwd.log_sigma) * s.speed_std_mps;
  // Binary cross-entropy in its stable form: softplus(z) - y z.
  const double z4 = z[4];
  p[3] = std::max(z4, 0.0) + std::log1p(std::exp(-std::abs(z4))) - t.stationary * z4;
  dz[4] = sigmoid(z4) - t.stationary;
  if (parts) *parts = p;
  return p[0] + p[1] + p[2] + p[3];
}

}  // namespace dkf::motion
