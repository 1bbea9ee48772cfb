#include "motion/speed_features.hpp"

#include <algorithm>
#include <cmath>

namespace dkf::motion {

namespace {
constexpr double kBounceMeanTau_s = 0.5;
}  // namespace

SpeedFeatures::SpeedFeatures(double window_s, double max_gap_s)
    : window_s_(window_s), max_gap_s_(max_gap_s) {}

void SpeedFeatures::restart() {
  have_prev_ = false;
  filled_s_ = 0.0;
  diff_power_.setZero();
  band_power_.setZero();
}

void SpeedFeatures::observe(const ImuSample& raw) {
  const double dt = prev_t_ ? raw.t_s - *prev_t_ : 0.0;
  prev_t_ = raw.t_s;
  if (!(dt > 0.0) || dt > max_gap_s_) {
    restart();
    if (!(dt > 0.0)) return;
  }
  // Increments are the rates' integrals over the interval: their mean rates carry the vibration.
  const double to_rate = raw.kind == ImuSample::Kind::kIncrement ? 1.0 / dt : 1.0;
  Eigen::Matrix<double, 6, 1> x;
  x << raw.accel_b * to_rate, raw.gyro_b * to_rate;
  if (!x.allFinite()) {
    restart();
    return;
  }
  omega_b_ = x.tail<3>();
  const Eigen::Vector2d bounce(x(2), x(4));  // vertical specific force, pitch rate
  if (!have_prev_) {
    prev_x_ = x;
    slow_mean_ = bounce;
    have_prev_ = true;
    return;
  }
  // Averages in time rather than records, so that the features mean the same at any IMU rate
  // apart from the first difference's band, which the rate sets.
  const double a = std::min(1.0, dt / window_s_);
  const double a_mean = std::min(1.0, dt / kBounceMeanTau_s);
  diff_power_ += a * ((x - prev_x_).array().square().matrix() - diff_power_);
  slow_mean_ += a_mean * (bounce - slow_mean_);
  band_power_ += a * ((bounce - slow_mean_).array().square().matrix() - band_power_);
  prev_x_ = x;
  filled_s_ += dt;
}

std::optional<SpeedFeatures::Vec> SpeedFeatures::features() const {
  if (filled_s_ < 3.0 * window_s_) return std::nullopt;
  Vec f;
  f << 1.0, diff_power_.array().sqrt().matrix(), band_power_.array().sqrt().matrix();
  return f;
}

}  // namespace dkf::motion
