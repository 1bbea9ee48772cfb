#pragma once
// Features of the raw IMU stream that grow with the vehicle's speed: the road and the drivetrain
// shake the body harder the faster it goes. Per axis of the specific force and the angular rate,
// the RMS of the first difference (the highest band, wheel and engine vibration) and, for the
// vertical specific force and the pitch rate, the RMS about a 0.5 s running mean (the body's
// bounce and pitch on the road's unevenness), each averaged over a window of a few tenths of a
// second. Exponential averages: O(1) per record, a few doubles of memory.
#include <Eigen/Core>
#include <optional>

#include "common/imu_sample.hpp"

namespace dkf::motion {

class SpeedFeatures {
 public:
  /// The regression's inputs: a constant, then the RMS values (m/s^2, rad/s).
  static constexpr int kSize = 9;
  using Vec = Eigen::Matrix<double, kSize, 1>;

  /// window_s: the averaging time constant; max_gap_s: a longer step restarts the averages.
  SpeedFeatures(double window_s, double max_gap_s);

  void observe(const ImuSample& raw);
  /// The features once the window has filled since the last restart; nothing before.
  std::optional<Vec> features() const;
  /// The last record's angular rate, rad/s (body frame).
  const Eigen::Vector3d& omega_b_radps() const { return omega_b_; }

 private:
  void restart();

  double window_s_, max_gap_s_;
  std::optional<double> prev_t_;
  Eigen::Matrix<double, 6, 1> prev_x_ = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> diff_power_ = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Vector2d slow_mean_ = Eigen::Vector2d::Zero(), band_power_ = Eigen::Vector2d::Zero();
  Eigen::Vector3d omega_b_ = Eigen::Vector3d::Zero();
  double filled_s_ = 0.0;  ///< time since the restart
  bool have_prev_ = false;
};

}  // namespace dkf::motion
