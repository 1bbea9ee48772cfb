#pragma once
// IMU error models for the simulator. Per triad (gyroscope, accelerometer), after Groves (2013),
// Principles of GNSS, Inertial, and Multisensor Integrated Navigation Systems, 2nd ed.,
// Eqs. 4.16-4.17:
//
//   y~ = (I + M) y + b_c + b_gm(t) + b_rrw(t) + b_bi(t) + b_T(t) + w(t)
//
//   M      scale factors (diagonal) and axis misalignments (off-diagonal), drawn once per run
//   b_c    constant (turn-on) bias, drawn once per run
//   b_gm   first-order Gauss-Markov bias: steady-state sigma, correlation time tau, discretised
//          exactly (b_k+1 = e^(-dt/tau) b_k + sigma sqrt(1 - e^(-2 dt/tau)) n_k; Groves Eq. 14.84,
//          Gelb 1974 Table 3.8-1), so its statistics do not depend on the sample rate
//   b_rrw  rate random walk (accelerometer: acceleration random walk), db/dt = white noise of
//          density K
//   b_bi   bias instability (flicker, 1/f; IEEE Std 952-1997 Annex C). A 1/f spectrum has no
//          finite-state generator: it is approximated by a bank of Gauss-Markov processes with
//          correlation times spaced evenly in log between tau_min and tau_max, scaled so the Allan
//          deviation's flat part is 0.664 B (IEEE 952 Table C.2: sigma(tau) = sqrt(2 ln 2 / pi) B)
//   b_T    temperature-driven bias (thermal_model.hpp), the hidden variable
//   w      white noise of density N (angle / velocity random walk): per increment over dt its
//          standard deviation is N sqrt(dt); per sampled rate N / sqrt(dt)
//
// The error-state filter models exactly b_gm + w (filter/imu_error_model.hpp), so a simulation with
// only those two terms on is one the filter's model matches (eval::matching_filter_model).
#include <cstdint>
#include <string>
#include <vector>

#include "common/imu_sample.hpp"

namespace dkf::sim {

using Eigen::Vector3d;

/// One triad's error parameters in SI units (gyro: rad/s based; accelerometer: m/s^2 based).
struct TriadErrors {
  double bias_sigma = 0.0;              ///< turn-on bias sigma, rad/s | m/s^2
  double scale_factor_sigma = 0.0;      ///< dimensionless (ppm * 1e-6)
  double misalignment_sigma_rad = 0.0;  ///< each off-diagonal element of M
  double white_density = 0.0;           ///< N: rad/sqrt(s) | m/s/sqrt(s)
  double gm_sigma = 0.0;                ///< steady-state sigma of b_gm, rad/s | m/s^2
  double gm_tau_s = 3600.0;
  double rate_random_walk_density = 0.0;  ///< K: rad/s/sqrt(s) | m/s^2/sqrt(s)
  double bias_instability = 0.0;          ///< B: rad/s | m/s^2
  double bi_tau_min_s = 1.0;  ///< averaging times over which b_bi's Allan deviation is flat
  double bi_tau_max_s = 1000.0;
};

struct ImuErrorSpec {
  TriadErrors gyro;
  TriadErrors accel;
};

/// The same parameters in the units data sheets use (docs/simulator.md has the table); the field
/// names say the unit. Aggregate order: bias, scale factor, misalignment, white noise, GM sigma, GM
/// tau, rate random walk, bias instability, bias-instability band.
struct GyroDatasheet {
  double bias_deg_h = 0.0;
  double scale_factor_ppm = 0.0;
  double misalignment_mrad = 0.0;
  double arw_deg_sqrt_h = 0.0;  ///< angle random walk
  double gm_sigma_deg_h = 0.0;
  double gm_tau_s = 3600.0;
  double rrw_deg_h_sqrt_h = 0.0;  ///< rate random walk
  double bias_instability_deg_h = 0.0;
  double bi_tau_min_s = 1.0;
  double bi_tau_max_s = 1000.0;
};
struct AccelDatasheet {
  double bias_mg = 0.0;
  double scale_factor_ppm = 0.0;
  double misalignment_mrad = 0.0;
  double vrw_mps_sqrt_h = 0.0;  ///< velocity random walk
  double gm_sigma_mg = 0.0;
  double gm_tau_s = 3600.0;
  double rw_mps_h_sqrt_h = 0.0;  ///< acceleration random walk
  double bias_instability_mg = 0.0;
  double bi_tau_min_s = 1.0;
  double bi_tau_max_s = 1000.0;
};
TriadErrors gyro_from_datasheet(const GyroDatasheet& d);
TriadErrors accel_from_datasheet(const AccelDatasheet& d);
GyroDatasheet gyro_to_datasheet(const TriadErrors& e);
AccelDatasheet accel_to_datasheet(const TriadErrors& e);

/// Grade presets (values and sources in docs/simulator.md). Returns false for an unknown name.
bool imu_grade_preset(const std::string& name, ImuErrorSpec& out);
const std::vector<std::string>& imu_grade_names();

/// Bank of Gauss-Markov processes whose Allan deviation is 0.664 B (within 3 %) for tau in
/// [tau_min, tau_max].
struct FlickerBank {
  std::vector<double> tau_s;
  double sigma_each = 0.0;  ///< steady-state sigma of every member
};
FlickerBank make_flicker_bank(double bias_instability, double tau_min_s, double tau_max_s);
/// Analytic Allan variance of a first-order Gauss-Markov process of variance sigma^2 and
/// correlation time T at averaging time tau: sigma^2 / x^2 (2x - 3 + 4 e^-x - e^-2x), x = tau / T.
double gauss_markov_allan_variance(double sigma, double T_s, double tau_s);

/// The per-sample truth of the error processes (what a real data set never tells).
struct ImuErrorTrace {
  double t_s = 0.0;
  Vector3d b_gyro_b =
      Vector3d::Zero();  ///< total additive bias in the interval (or at the sample), rad/s
  Vector3d b_acc_b = Vector3d::Zero();  ///< m/s^2
  double temperature_C = 0.0;           ///< NaN when no thermal model is on
};

/// Additive, externally computed bias per sample (the thermal model); empty means none.
struct ExtraBias {
  std::vector<Vector3d> gyro_radps;
  std::vector<Vector3d> acc_mps2;
  std::vector<double> temperature_C;
};

/// Applies the errors to error-free IMU records (all of one kind, uniformly spaced at dt_s).
/// Increment records get each process's value at the start of their interval times dt (the filter's
/// discrete model); rate records the value at their instant. The first increment record, if it is
/// the zero record at t = 0 that only starts the clock, stays zero.
struct CorruptedImu {
  std::vector<ImuSample> samples;
  std::vector<ImuErrorTrace> trace;
  Eigen::Matrix3d M_gyro = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d M_acc = Eigen::Matrix3d::Zero();
};
CorruptedImu apply_imu_errors(const std::vector<ImuSample>& truth, double dt_s,
                              const ImuErrorSpec& spec, std::uint64_t seed,
                              const ExtraBias& extra = {});

}  // namespace dkf::sim
