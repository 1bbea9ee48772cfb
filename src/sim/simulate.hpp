#pragma once
// The simulator's top level: a motion profile, an IMU error model, a temperature profile and a GNSS
// receiver in, a Dataset out (IMU records with errors, GNSS fixes, the exact truth as reference),
// in the form every loader of the project produces, so that all commands run on it as on real data.
#include <cstdint>
#include <string>
#include <vector>

#include "common/dataset.hpp"
#include "sim/gnss_sim.hpp"
#include "sim/imu_errors.hpp"
#include "sim/motion_profile.hpp"
#include "sim/thermal_model.hpp"

namespace dkf::sim {

struct SimConfig {
  std::string name = "simulated";
  MotionProfile profile;
  double duration_s = 0.0;  ///< 0: the profile's duration
  double imu_rate_hz = 100.0;
  ImuSample::Kind imu_kind = ImuSample::Kind::kIncrement;
  ImuErrorSpec imu;
  ThermalSpec thermal;
  GnssSpec gnss;
  std::uint64_t seed = 1;
};

struct SimResult {
  Dataset data;
  std::vector<ImuErrorTrace> trace;  ///< one per data.imu record: the true biases and temperature
};

/// Increment data start with a zero record at t = 0 that only starts the clock (the project's
/// IncrementBuilder integrates nothing for the first record); each later record closes (t - dt, t].
/// The reference holds the truth at every IMU epoch from t = 0.
SimResult simulate(const SimConfig& config);
/// The same with the truth of the trajectory already generated (Monte Carlo over seeds on one
/// trajectory); it must come from config's profile, duration and IMU rate.
SimResult simulate(const SimConfig& config, const TruthRun& truth);

TruthRun simulate_truth(const SimConfig& config);

}  // namespace dkf::sim
