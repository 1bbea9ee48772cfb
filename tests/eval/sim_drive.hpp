#pragma once
// The simulated car the eval tests drive: a weaving 12 m/s drive at 100 Hz from sim::scenarios,
// with small constant gyro and accelerometer biases on the IMU and the exact truth as its reference
// (with velocity and attitude). GNSS fixes, where a test needs them, come from
// with_reference_fixes.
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

/// The drive with a GNSS fix taken from its exact reference every `every` records (sigma 0.1 m).
inline Dataset with_reference_fixes(Dataset ds, std::size_t every) {
  for (std::size_t i = 0; i < ds.reference.size(); i += every) {
    GnssFix f;
    f.t_s = ds.reference[i].t_s;
    f.lat_rad = ds.reference[i].lat_rad;
    f.lon_rad = ds.reference[i].lon_rad;
    f.h_m = ds.reference[i].h_m;
    f.sigma_ned_m = Eigen::Vector3d::Constant(0.1);
    ds.gnss.push_back(f);
  }
  return ds;
}

}  // namespace dkf::test
