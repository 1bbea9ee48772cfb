#pragma once
// Global scale factors of the filter's IMU error model, set through the filter with a motion model.
// AI-IMU learns such factors for its process and initial covariances alongside its network
// (Brossard, Barrau, Bonnabel 2020, section V): what the constraint's updates can correct depends
// on how the covariance grows between them, so the two are fitted together on the training drives'
// dead-reckoning error (`dkf motion tune`, experimental.tune_mode filter_noise). Per factor, the
// configured value is multiplied by exp(log_scale): the white noise of the gyros (ARW) and of the
// accelerometers (VRW), and the steady-state sigmas of the gyro and accelerometer biases (their
// Gauss-Markov driving noise and, where the configuration leaves the initial bias sigmas to the
// model, the initial ones).
#include <Eigen/Core>
#include <cmath>

#include "filter/filter.hpp"

namespace dkf::motion {

struct FilterNoiseCalibration {
  /// arw, vrw, gyro bias, accelerometer bias; log of the factor.
  Eigen::Vector4d log_scale = Eigen::Vector4d::Zero();

  bool identity() const { return log_scale.isZero(0.0); }
  /// The factors themselves, in the same order.
  Eigen::Vector4d factors() const { return log_scale.array().exp(); }

  /// The options with the factors applied (a configured initial bias sigma, when not 0, too, and
  /// the unaided white noise where it is set).
  void apply(filter::FilterOptions& o) const {
    const Eigen::Vector4d f = factors();
    auto& imu = o.ekf.imu;
    imu.arw_rad_per_sqrt_s *= f(0);
    imu.vrw_mps_per_sqrt_s *= f(1);
    imu.gyro_bias_sigma_radps *= f(2);
    imu.acc_bias_sigma_mps2 *= f(3);
    o.unaided_imu.arw_rad_per_sqrt_s *= f(0);
    o.unaided_imu.vrw_mps_per_sqrt_s *= f(1);
    o.ekf.initial.gyro_bias_radps *= f(2);
    o.ekf.initial.acc_bias_mps2 *= f(3);
  }

  /// The range a model file may hold and the tuner searches: a factor within e^±5 (1/150 to 150).
  static constexpr double kMaxAbsLogScale = 5.0;
};

}  // namespace dkf::motion
