#pragma once
// Stochastic model of the IMU errors the filter assumes: white noise on rate and specific force
// (angle and velocity random walk) and first-order Gauss-Markov biases (Noureldin et al. 2013,
// section 4.5).
#include "common/units.hpp"

namespace dkf::filter {

struct ImuErrorModel {
  double arw_rad_per_sqrt_s = 0.0;     ///< angle random walk (gyro white-noise density)
  double vrw_mps_per_sqrt_s = 0.0;     ///< velocity random walk (accelerometer white-noise density)
  double gyro_bias_sigma_radps = 0.0;  ///< steady-state standard deviation of the gyro bias
  double acc_bias_sigma_mps2 = 0.0;  ///< steady-state standard deviation of the accelerometer bias
  double gyro_bias_tau_s = 3600.0;   ///< correlation time, beta_gyro = 1 / tau
  double acc_bias_tau_s = 3600.0;    ///< correlation time, beta_acc = 1 / tau

  /// From the units data sheets use: deg/sqrt(h), m/s/sqrt(h), deg/h, mGal, s.
  static ImuErrorModel from_datasheet(double arw_deg_sqrt_h, double vrw_mps_sqrt_h,
                                      double gyro_bias_deg_h, double acc_bias_mgal,
                                      double gyro_tau_s, double acc_tau_s) {
    ImuErrorModel m;
    m.arw_rad_per_sqrt_s = units::deg_per_sqrt_h(arw_deg_sqrt_h);
    m.vrw_mps_per_sqrt_s = units::mps_per_sqrt_h(vrw_mps_sqrt_h);
    m.gyro_bias_sigma_radps = units::deg_per_h(gyro_bias_deg_h);
    m.acc_bias_sigma_mps2 = units::mgal(acc_bias_mgal);
    m.gyro_bias_tau_s = gyro_tau_s;
    m.acc_bias_tau_s = acc_tau_s;
    return m;
  }
};

}  // namespace dkf::filter
