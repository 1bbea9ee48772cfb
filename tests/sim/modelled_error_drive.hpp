#pragma once
// The simulated drive of the Monte-Carlo consistency tests (filter NEES, GNSS correlated error,
// per-epoch motion variances): the city profile at 20 Hz with 1 Hz GNSS, and the simulator's IMU
// errors restricted to those the filter models (white noise and Gauss-Markov biases), so that a
// filter told these parameters is consistent. Each test sets its own GNSS errors and outages.
#include <Eigen/Core>

#include "sim/scenarios.hpp"
#include "sim/simulate.hpp"

namespace dkf::test {

inline sim::SimConfig modelled_error_drive(double duration_s) {
  sim::SimConfig c;
  c.profile = sim::city_drive();
  c.duration_s = duration_s;
  c.imu_rate_hz = 20.0;
  sim::GyroDatasheet g;
  sim::AccelDatasheet a;
  g.arw_deg_sqrt_h = 0.3;
  g.gm_sigma_deg_h = 10.0;
  g.gm_tau_s = 500.0;
  a.vrw_mps_sqrt_h = 0.05;
  a.gm_sigma_mg = 0.5;
  a.gm_tau_s = 500.0;
  c.imu.gyro = sim::gyro_from_datasheet(g);
  c.imu.accel = sim::accel_from_datasheet(a);
  c.gnss.rate_hz = 1.0;
  c.gnss.sigma_ned_m = Eigen::Vector3d(0.5, 0.5, 1.0);
  return c;
}

}  // namespace dkf::test
