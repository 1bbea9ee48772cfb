#pragma once
// The simulated car the eval tests drive: a weaving 12 m/s drive at 100 Hz from sim::scenarios,
// with small constant gyro and accelerometer biases on the IMU and the exact truth as its reference
// (with velocity and attitude). GNSS fixes, where a test needs them, come from
// with_reference_fixes, which the filter and motion tests' own drives share (exact_fixes).
#include <string>
#include <vector>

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

/// A GNSS fix at the exact truth every `every` records, stating sigma_ned_m (no noise added:
/// sim::simulate_gnss draws noise of the sigma it states).
inline std::vector<GnssFix> exact_fixes(const std::vector<NavState>& truth, std::size_t every,
                                        const Eigen::Vector3d& sigma_ned_m) {
  std::vector<GnssFix> fixes;
  for (std::size_t i = 0; i < truth.size(); i += every) {
    GnssFix f;
    f.t_s = truth[i].t_s;
    f.lat_rad = truth[i].lat_rad;
    f.lon_rad = truth[i].lon_rad;
    f.h_m = truth[i].h_m;
    f.sigma_ned_m = sigma_ned_m;
    fixes.push_back(f);
  }
  return fixes;
}

/// The drive with a GNSS fix taken from its exact reference every `every` records (sigma 0.1 m).
inline Dataset with_reference_fixes(Dataset ds, std::size_t every) {
  ds.gnss = exact_fixes(ds.reference, every, Eigen::Vector3d::Constant(0.1));
  return ds;
}

}  // namespace dkf::test
