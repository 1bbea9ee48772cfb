#include "sim/thermal_model.hpp"

#include <array>
#include <cmath>

#include "common/units.hpp"
#include "sim/rng.hpp"

namespace dkf::sim {

ThermalSpec industrial_mems_thermal() {
  ThermalSpec s;
  s.enabled = true;
  // Over a 25 K warm-up these give gyro biases of 10-40 deg/h and accelerometer biases of 1-3 mg, a
  // few times the unit's Gauss-Markov sigma, shaped unlike any first-order Markov process.
  s.gyro_c1_degph = Vector3d(0.8, -0.6, 1.0);
  s.gyro_c2_degph = Vector3d(0.03, 0.02, -0.04);
  s.gyro_c3_degph = Vector3d(-0.001, 0.0008, 0.0012);
  s.gyro_grad_degph_per_K_per_min = Vector3d(4.0, -3.0, 5.0);
  s.acc_c1_mg = Vector3d(0.06, -0.05, 0.08);
  s.acc_c2_mg = Vector3d(0.002, 0.003, -0.002);
  s.acc_c3_mg = Vector3d(-5e-5, 4e-5, 6e-5);
  s.acc_grad_mg_per_K_per_min = Vector3d(0.2, 0.15, -0.25);
  return s;
}

ExtraBias thermal_bias(const ThermalSpec& spec, const std::vector<double>& t_s,
                       std::uint64_t seed) {
  ExtraBias out;
  if (!spec.enabled) return out;
  Rng rng(seed, Stream::kThermal);
  struct Wave {
    double amp, omega, phase;
  };
  std::array<Wave, 3> waves{};
  const double lmin = std::log(spec.drift_period_min_s), lmax = std::log(spec.drift_period_max_s);
  for (Wave& w : waves) {
    w.amp = spec.drift_amplitude_K / 3.0;
    w.omega = 2.0 * M_PI / std::exp(lmin + (lmax - lmin) * rng.uniform());
    w.phase = 2.0 * M_PI * rng.uniform();
  }
  auto temperature = [&](double t, double& dT_dt) {
    const double e = std::exp(-(t + spec.time_since_power_on_s) / spec.warmup_tau_s);
    double T = spec.ambient_C + spec.warmup_rise_K * (1.0 - e);
    dT_dt = spec.warmup_rise_K * e / spec.warmup_tau_s;
    for (const Wave& w : waves) {
      T += w.amp * std::sin(w.omega * t + w.phase);
      dT_dt += w.amp * w.omega * std::cos(w.omega * t + w.phase);
    }
    return T;
  };
  const double half_w = 0.5 * spec.hysteresis_K;
  double dummy = 0.0;
  // The play operator starts at the power-on temperature, as if the unit had been at rest before.
  double play = t_s.empty() ? 0.0 : temperature(t_s.front(), dummy);
  out.gyro_radps.reserve(t_s.size());
  out.acc_mps2.reserve(t_s.size());
  out.temperature_C.reserve(t_s.size());
  const double degph = units::deg_per_h(1.0), mg = 1e-3 * units::kStandardGravity;
  for (double t : t_s) {
    double dT_dt = 0.0;
    const double T = temperature(t, dT_dt);
    play = std::clamp(play, T - half_w, T + half_w);
    const double x = play - spec.reference_C;
    const double grad_K_per_min = 60.0 * dT_dt;
    const Vector3d bg = spec.gyro_c1_degph * x + spec.gyro_c2_degph * (x * x) +
                        spec.gyro_c3_degph * (x * x * x) +
                        spec.gyro_grad_degph_per_K_per_min * grad_K_per_min;
    const Vector3d ba = spec.acc_c1_mg * x + spec.acc_c2_mg * (x * x) +
                        spec.acc_c3_mg * (x * x * x) +
                        spec.acc_grad_mg_per_K_per_min * grad_K_per_min;
    out.gyro_radps.push_back(bg * degph);
    out.acc_mps2.push_back(ba * mg);
    out.temperature_C.push_back(T);
  }
  return out;
}

}  // namespace dkf::sim
