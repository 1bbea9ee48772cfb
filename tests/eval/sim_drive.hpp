#pragma once
// The simulated car the eval tests drive: a weaving 12 m/s drive at 100 Hz from sim::scenarios,
// with small constant gyro and accelerometer biases on the IMU and the exact truth as its reference
// (with velocity and attitude). GNSS fixes, where a test needs them, are added by the test.
#include <string>

#include "common/dataset.hpp"
#include "sim/scenarios.hpp"

namespace dkf::test {

inline Dataset biased_weaving_drive(double duration_s, const std::string& name) {
  auto tr = sim::generate_truth(sim::weaving(12.0), 0.85, 0.15, 100.0, duration_s, 50.0);
  Dataset ds;
  ds.name = name;
  for (auto& s : tr.rates) {
    s.gyro_b += Eigen::Vector3d(2e-5, -1e-5, 3e-5);
    s.accel_b += Eigen::Vector3d(0.02, -0.01, 0.0);
  }
  ds.imu = tr.rates;
  ds.reference = tr.truth;
  return ds;
}

}  // namespace dkf::test
