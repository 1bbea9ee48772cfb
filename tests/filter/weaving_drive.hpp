#pragma once
// The simulated drive of several filter tests: a car weaving at 12 m/s (sim::weaving) with an IMU
// at 50 Hz and a GNSS fix every 10th epoch (0.2 s), optionally with constant IMU biases and with
// white noise on the fixes.
#include <Eigen/Core>
#include <cmath>
#include <random>
#include <vector>

#include "common/imu_sample.hpp"
#include "geodesy/wgs84.hpp"
#include "sim/scenarios.hpp"

namespace dkf::test {

struct WeavingDrive {
  sim::TruthRun tr;
  std::vector<GnssFix> gnss;
};

struct WeavingDriveSpec {
  double duration_s = 120.0;
  bool imu_biases = false;   ///< gyro (2, -1, 3) 1e-5 rad/s, accelerometer (0.02, -0.01, 0) m/s^2
  double fix_noise_m = 0.0;  ///< true white noise per axis (0: the fixes are the truth)
  double fix_sigma_m = 0.3;  ///< the sigma the fixes state
  unsigned seed = 7;         ///< of the fixes' noise
};

inline WeavingDrive weaving_drive(const WeavingDriveSpec& s) {
  WeavingDrive d;
  d.tr = sim::generate_truth(sim::weaving(12.0), 0.85, 0.15, 100.0, s.duration_s, 50.0);
  if (s.imu_biases) {
    for (auto& r : d.tr.rates) {
      r.gyro_b += Eigen::Vector3d(2e-5, -1e-5, 3e-5);
      r.accel_b += Eigen::Vector3d(0.02, -0.01, 0.0);
    }
  }
  std::mt19937 rng(s.seed);
  std::normal_distribution<double> n(0.0, s.fix_noise_m > 0.0 ? s.fix_noise_m : 1.0);
  const auto noise = [&] { return s.fix_noise_m > 0.0 ? n(rng) : 0.0; };
  for (std::size_t i = 0; i < d.tr.truth.size(); i += 10) {
    const NavState& x = d.tr.truth[i];
    const geodesy::Radii R = geodesy::radii(x.lat_rad);
    GnssFix f;
    f.t_s = x.t_s;
    f.lat_rad = x.lat_rad + noise() / (R.R_M_m + x.h_m);
    f.lon_rad = x.lon_rad + noise() / ((R.R_N_m + x.h_m) * std::cos(x.lat_rad));
    f.h_m = x.h_m - noise();
    f.sigma_ned_m = Eigen::Vector3d::Constant(s.fix_sigma_m);
    d.gnss.push_back(f);
  }
  return d;
}

}  // namespace dkf::test
