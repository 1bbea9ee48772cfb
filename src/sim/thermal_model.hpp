#pragma once
// The hidden variable: the IMU's temperature over a drive, and the biases it drives.
//
// Temperature (deg C) after power-on at t_on (the drive starts t_on seconds after it):
//   T(t) = T_amb + dT_warm (1 - exp(-(t + t_on) / tau_warm)) + sum_i A_i sin(2 pi t / P_i + phi_i)
// a first-order warm-up (self-heating of the sensor and its enclosure) followed by slow changes
// (sun, air conditioning, engine bay), whose periods and phases are drawn from the seed.
//
// The bias follows the temperature through a non-linear curve with hysteresis (Titterton & Weston
// 2004, section 8.3.1: MEMS bias versus temperature curves are non-linear and differ between
// heating and cooling):
//   x(t) = play_w(T)(t) - T_ref      (backlash/play operator of width w: x follows T only once T
//   has moved
//                                      w/2 past it, so rising and falling temperatures give
//                                      different bias)
//   b(t) = c1 x + c2 x^2 + c3 x^3 + k_grad dT/dt     (per axis; the last term models thermal
//   gradients)
// No filter that models its biases as Gauss-Markov processes sees T, so this error is the one the
// learned model has to capture.
#include <cstdint>
#include <vector>

#include "sim/imu_errors.hpp"

namespace dkf::sim {

struct ThermalSpec {
  bool enabled = false;
  double ambient_C = 20.0;
  double warmup_rise_K = 20.0;
  double warmup_tau_s = 900.0;
  double time_since_power_on_s = 0.0;
  double drift_amplitude_K = 3.0;  ///< total amplitude of the slow changes (split over 3 sinusoids)
  double drift_period_min_s = 900.0;
  double drift_period_max_s = 3600.0;
  double hysteresis_K = 3.0;  ///< width w of the play operator
  double reference_C = 30.0;
  // Per-axis coefficients, field units: gyro deg/h per K^n, accelerometer mg per K^n; gradient
  // terms per K/min.
  Vector3d gyro_c1_degph = Vector3d::Zero();
  Vector3d gyro_c2_degph = Vector3d::Zero();
  Vector3d gyro_c3_degph = Vector3d::Zero();
  Vector3d gyro_grad_degph_per_K_per_min = Vector3d::Zero();
  Vector3d acc_c1_mg = Vector3d::Zero();
  Vector3d acc_c2_mg = Vector3d::Zero();
  Vector3d acc_c3_mg = Vector3d::Zero();
  Vector3d acc_grad_mg_per_K_per_min = Vector3d::Zero();
};

/// A representative thermal sensitivity for an industrial MEMS unit (docs/simulator.md), with no
/// temperature profile choices made (enabled = true, the profile fields at their defaults).
ThermalSpec industrial_mems_thermal();

/// Temperature and thermally driven biases at the given times (in order), as extra bias for
/// apply_imu_errors. Deterministic in seed.
ExtraBias thermal_bias(const ThermalSpec& spec, const std::vector<double>& t_s, std::uint64_t seed);

}  // namespace dkf::sim
