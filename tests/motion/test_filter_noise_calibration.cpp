// The IMU error model's factors a motion model carries: each scales its own term of the filter's
// options and nothing else.
#include <gtest/gtest.h>

#include <cmath>

#include "motion/filter_noise_calibration.hpp"

using namespace dkf;

TEST(FilterNoiseCalibration, EachFactorScalesItsOwnTermOnly) {
  filter::FilterOptions o;
  o.ekf.imu = filter::ImuErrorModel::from_datasheet(0.2, 0.05, 2.0, 50.0, 600.0, 900.0);
  o.ekf.initial.gyro_bias_radps = 1e-5;
  o.ekf.initial.acc_bias_mps2 = 0.0;  // left to the model's steady state
  o.unaided_imu = {5.0, 1e-4, 0.0};
  const filter::FilterOptions before = o;
  motion::FilterNoiseCalibration c;
  EXPECT_TRUE(c.identity());
  c.log_scale = Eigen::Vector4d(std::log(2.0), std::log(0.5), std::log(4.0), std::log(0.25));
  EXPECT_FALSE(c.identity());
  c.apply(o);
  EXPECT_DOUBLE_EQ(o.ekf.imu.arw_rad_per_sqrt_s, 2.0 * before.ekf.imu.arw_rad_per_sqrt_s);
  EXPECT_DOUBLE_EQ(o.ekf.imu.vrw_mps_per_sqrt_s, 0.5 * before.ekf.imu.vrw_mps_per_sqrt_s);
  EXPECT_DOUBLE_EQ(o.ekf.imu.gyro_bias_sigma_radps, 4.0 * before.ekf.imu.gyro_bias_sigma_radps);
  EXPECT_DOUBLE_EQ(o.ekf.imu.acc_bias_sigma_mps2, 0.25 * before.ekf.imu.acc_bias_sigma_mps2);
  EXPECT_DOUBLE_EQ(o.ekf.initial.gyro_bias_radps, 4e-5);
  EXPECT_EQ(o.ekf.initial.acc_bias_mps2, 0.0);  // still "the model's steady state"
  EXPECT_DOUBLE_EQ(o.unaided_imu.arw_rad_per_sqrt_s, 2e-4);
  EXPECT_EQ(o.unaided_imu.vrw_mps_per_sqrt_s, 0.0);  // still "the aided one"
  EXPECT_EQ(o.unaided_imu.after_s, 5.0);
  // The correlation times, the attitude and velocity sigmas and the rest are untouched.
  EXPECT_EQ(o.ekf.imu.gyro_bias_tau_s, before.ekf.imu.gyro_bias_tau_s);
  EXPECT_EQ(o.ekf.imu.acc_bias_tau_s, before.ekf.imu.acc_bias_tau_s);
  EXPECT_EQ(o.ekf.initial.att_rad, before.ekf.initial.att_rad);
  EXPECT_EQ(o.ekf.initial.vel_mps, before.ekf.initial.vel_mps);
  EXPECT_EQ(o.max_imu_gap_s, before.max_imu_gap_s);
}
