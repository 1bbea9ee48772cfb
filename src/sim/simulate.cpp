#include "sim/simulate.hpp"

#include <stdexcept>

namespace dkf::sim {

TruthRun simulate_truth(const SimConfig& config) {
  if (!(config.imu_rate_hz > 0.0))
    throw std::invalid_argument("simulate: IMU rate must be positive");
  return generate_profile_truth(config.profile, config.imu_rate_hz, config.duration_s);
}

SimResult simulate(const SimConfig& config) {
  return simulate(config, simulate_truth(config));
}

SimResult simulate(const SimConfig& config, const TruthRun& truth) {
  SimResult r;
  r.data.name = config.name;
  std::vector<ImuSample> clean;
  if (config.imu_kind == ImuSample::Kind::kIncrement) {
    clean.reserve(truth.increments.size() + 1);
    clean.push_back({0.0, ImuSample::Kind::kIncrement, Vector3d::Zero(), Vector3d::Zero()});
    clean.insert(clean.end(), truth.increments.begin(), truth.increments.end());
  } else {
    clean = truth.rates;
  }
  std::vector<double> t;
  t.reserve(clean.size());
  for (const ImuSample& s : clean) t.push_back(s.t_s);
  // Increment k covers (t_k - dt, t_k]: its thermal bias is taken at the start of the interval,
  // like the other processes' values.
  if (config.imu_kind == ImuSample::Kind::kIncrement)
    for (std::size_t k = 1; k < t.size(); ++k) t[k] -= 1.0 / config.imu_rate_hz;
  const ExtraBias extra = thermal_bias(config.thermal, t, config.seed);
  CorruptedImu imu =
      apply_imu_errors(clean, 1.0 / config.imu_rate_hz, config.imu, config.seed, extra);
  r.data.imu = std::move(imu.samples);
  r.trace = std::move(imu.trace);
  r.data.gnss = simulate_gnss(truth.truth, config.gnss, config.seed);
  r.data.reference = truth.truth;
  return r;
}

}  // namespace dkf::sim
