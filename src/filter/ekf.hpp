#pragma once
// Error-state extended Kalman filter for loosely coupled GNSS/INS integration with closed-loop
// feedback (the paper's section 3 and Appendix A): the INS integrates the bias-corrected IMU; the
// filter propagates the error covariance (Eq. 14), updates with GNSS positions (Eqs. 15-17, Joseph
// form, A3-A4) and feeds the estimated errors back into the INS, after which the error state is
// zero again.
#include <array>
#include <optional>

#include "common/imu_sample.hpp"
#include "common/nav_state.hpp"
#include "filter/consider_states.hpp"
#include "filter/error_state.hpp"
#include "filter/imu_error_model.hpp"
#include "filter/motion_source.hpp"
#include "filter/system_model.hpp"
#include "ins/strapdown.hpp"

namespace dkf::filter {

/// Initial standard deviations of the error state.
struct InitialSigmas {
  Eigen::Vector3d pos_m = Eigen::Vector3d::Constant(0.5);
  Eigen::Vector3d vel_mps = Eigen::Vector3d::Constant(0.1);
  Eigen::Vector3d att_rad = Eigen::Vector3d(0.5, 0.5, 1.0) * M_PI / 180.0;
  double acc_bias_mps2 = 0.0;    ///< 0: the model's steady-state sigma
  double gyro_bias_radps = 0.0;  ///< 0: the model's steady-state sigma
};

/// The slowly varying part of the GNSS position error (fix minus truth, NED, m) as a first-order
/// Gauss-Markov process per axis: dg/dt = -g / tau + w, steady-state sigma. KITTI's OXTS positions
/// wander over seconds (docs/gnss-integrity.md, lag-1 autocorrelation of the innovations
/// 0.93-1.00), which a white R cannot describe. The filter estimates g alongside the 15 error
/// states (state augmentation for coloured measurement noise: Brown & Hwang (2012), Introduction to
/// Random Signals and Applied Kalman Filtering, 4th ed.), so that S = H P H^T + R includes its
/// variance. The block is kept apart from the 15-state covariance (P_xg, P_gg): the 15-state
/// propagation is unchanged and costs three extra Phi-times-column products per epoch only when
/// this is on.
struct GnssCorrelatedError {
  Eigen::Vector3d sigma_gm_pos_m = Eigen::Vector3d::Zero();  ///< per NED axis; all 0: off
  Eigen::Vector3d tau_gm_s = Eigen::Vector3d::Constant(10.0);
  bool enabled() const { return (sigma_gm_pos_m.array() > 0.0).any(); }
};

/// The product defaults (what a configuration without the key gets: docs/configuration.md).
struct EkfOptions {
  /// OXTS RT3003-class data-sheet noise (data/kitti/extract_100hz/NOTES-consistency.md).
  ImuErrorModel imu = ImuErrorModel::from_datasheet(0.2, 0.05, 2.0, 50.0, 3600.0, 3600.0);
  InitialSigmas initial;
  Eigen::Vector3d lever_arm_b_m =
      Eigen::Vector3d::Zero();  ///< GNSS antenna in the body frame (FRD)
  /// Reject a fix whose normalised innovation squared exceeds this (chi-square, 3 dof); 0 disables
  /// the gate. On by default at 99.9 %, with re-acquisition and down-weighting
  /// (FilterOptions; docs/gnss-integrity.md: chosen on the validation drives
  /// 2011_10_03_drive_0027 and 2011_09_30_drive_0018).
  double innovation_gate_chi2 = 16.27;
  /// Bias estimates the filter starts from (e.g. a MEMS gyro's mean at rest).
  ImuBias initial_bias;
  /// Off by default: the GNSS errors are white with the fix's sigmas.
  GnssCorrelatedError gnss_gm;
};

struct UpdateResult {
  bool accepted = false;
  /// Predicted minus measured: m (position updates) or m/s (velocity and motion updates), rad/s
  /// (zero rate); only the first M components are set by an M-row update.
  Eigen::Vector3d innovation = Eigen::Vector3d::Zero();
  double nis = 0.0;  ///< normalised innovation squared
  /// The diagonal of the innovation covariance S = H P- H^T + R (first M components).
  Eigen::Vector3d innovation_var = Eigen::Vector3d::Zero();
};

class Ekf {
 public:
  Ekf(const NavState& initial, const EkfOptions& options);

  /// Mechanizes one raw increment (the filter removes its bias estimates) and propagates the
  /// covariance, and the error state with it (x- = Phi x+, Eq. 13; zero after a feedback).
  void predict(const ImuIncrement& raw);

  /// GNSS position update of the error state and covariance (no feedback yet).
  /// dt_since_fix_s: how long ago the fix was taken (the antenna position is moved back by v * dt).
  /// gate_chi2: the innovation gate for this update (none: EkfOptions::innovation_gate_chi2).
  UpdateResult update_position(const GnssFix& fix, double dt_since_fix_s = 0.0,
                               std::optional<double> gate_chi2 = std::nullopt);

  /// Velocity update (NED, m/s) with per-axis sigma (gate as for update_position).
  UpdateResult update_velocity(const Eigen::Vector3d& v_n_meas, const Eigen::Vector3d& sigma_mps,
                               std::optional<double> gate_chi2 = std::nullopt);

  /// Non-holonomic constraint for road vehicles: the body-frame velocity has no lateral (y) and no
  /// vertical (z) component (Shin 2001, section 4.3; the IMU axes are taken as the vehicle's).
  /// Pseudo-measurement z = [v_b_y, v_b_z] with H = rows 1-2 of [0, C_nb, -C_nb [v_n x], 0, 0].
  UpdateResult update_nonholonomic(double sigma_lateral_mps, double sigma_vertical_mps);

  /// Velocity of a point of the vehicle in the vehicle frame (filter/vehicle_measurement.hpp):
  /// the components `axes` (0 forward, 1 lateral, 2 vertical) are measured as v_meas with sigma.
  /// The non-holonomic constraint is axes {1, 2} measured as 0; a forward speed is axis 0.
  /// consider: the states it leaves uncorrected (filter/consider_states.hpp; none by default): with
  /// position, it corrects velocity, attitude and biases but not the position; with heading, not
  /// the yaw and the z gyro bias.
  template <int M>
  UpdateResult update_vehicle_velocity(const VehicleFrame& vf, const std::array<int, M>& axes,
                                       const Eigen::Matrix<double, M, 1>& v_meas_mps,
                                       const Eigen::Matrix<double, M, 1>& sigma_mps,
                                       double gate_chi2 = 0.0, ConsiderStates consider = {});

  /// Zero-velocity update (a stop): v_n = 0 with this sigma per axis.
  UpdateResult update_zero_velocity(double sigma_mps);
  /// Zero angular-rate update (a stop): the bias-corrected gyro of the last epoch measures only the
  /// earth's rate, omega_b = C_nb omega_ie_n; z = C_nb omega_ie_n - omega_b = db_g + noise.
  UpdateResult update_zero_rate(double sigma_radps);
  /// A heading (yaw) measurement with this sigma (filter/heading_measurement.hpp); the evaluation's
  /// heading oracle uses it.
  UpdateResult update_heading(double yaw_rad, double sigma_rad);

  /// Generic linear update z = H dx + noise(R), z = predicted measurement minus measured.
  /// Instantiated for M = 1, 2, 3 (fixed sizes: no allocation per epoch).
  template <int M>
  UpdateResult update(const Eigen::Matrix<double, M, kStates>& H,
                      const Eigen::Matrix<double, M, 1>& z, const Eigen::Matrix<double, M, M>& R,
                      double gate_chi2, ConsiderStates consider = {});

  /// Closed-loop feedback: corrects the INS and bias estimates with the error state, then zeroes
  /// it.
  void feedback();

  /// The GNSS correlated-error block over dt_s without an IMU transition (a gap bridged without IMU
  /// data): only its own decay.
  void propagate_gnss_error(double dt_s);

  /// Replaces the IMU error model's white-noise densities (angle random walk, rad/sqrt(s); velocity
  /// random walk, m/s/sqrt(s)) from the next IMU interval on; the bias model is kept. The filter's
  /// unaided noise (FilterOptions::unaided_imu) switches them this way.
  void set_white_noise(double arw_rad_per_sqrt_s, double vrw_mps_per_sqrt_s);

  /// Grows the covariance by a diagonal (m^2, (m/s)^2, rad^2) after a data gap.
  void inflate(const Vec15& variance_add) { P_.diagonal() += variance_add; }

  const NavState& nav() const { return ins_.state(); }
  const ImuBias& bias() const { return bias_; }
  const Vec15& error_state() const { return dx_; }
  void set_error_state(const Vec15& dx) { dx_ = dx; }
  const Mat15& covariance() const { return P_; }
  void set_covariance(const Mat15& P) { P_ = P; }
  const EkfOptions& options() const { return opt_; }
  /// The GNSS correlated-error estimate (NED, m), its covariance and its cross-covariance with the
  /// 15 error states (all zero when GnssCorrelatedError is off).
  const Eigen::Vector3d& gnss_error_n_m() const { return g_n_m_; }
  const Eigen::Matrix3d& gnss_error_covariance() const { return P_gg_; }
  const Eigen::Matrix<double, kStates, 3>& gnss_error_cross_covariance() const { return P_xg_; }
  /// Keep the product of the transition matrices since the last take_transition() (for the RTS
  /// smoother; off by default: one 15x15 product per IMU epoch).
  void set_track_transition(bool on) {
    track_transition_ = on;
    Phi_acc_.setIdentity();
  }
  /// The error-state transition since the previous call (identity when not tracking); restarts it.
  Mat15 take_transition() {
    const Mat15 Phi = Phi_acc_;
    Phi_acc_.setIdentity();
    return Phi;
  }
  /// Last bias-corrected specific force and angular rate (body, m/s^2 and rad/s).
  const Eigen::Vector3d& last_f_b() const { return f_b_; }
  const Eigen::Vector3d& last_omega_b() const { return omega_b_; }
  /// The last epoch's raw angular rate corrected with the current bias estimate (which an update
  /// since the epoch may have changed), rad/s.
  Eigen::Vector3d corrected_omega_b() const { return omega_raw_b_ - bias_.b_gyro_b; }
  void reset_ins_history() { ins_.reset_history(); }
  /// Navigation only: predict() mechanizes without forming Phi or propagating P while the error
  /// state is zero and nothing else needs Phi (no transition tracking, no GNSS error block). Where
  /// no measurement will be applied (an outage-study branch without motion measurements), the
  /// navigation solution does not depend on P, and Phi P Phi' + Q is three quarters of an epoch's
  /// arithmetic. Any update while it is on is a logic error (update() throws).
  void set_navigation_only(bool on) { navigation_only_ = on; }
  bool navigation_only() const { return navigation_only_; }
  /// Moves the INS to a new state (bridging a data gap, re-initialisation); forgets its history.
  void set_nav(const NavState& s) {
    ins_.set_state(s);
    ins_.reset_history();
  }

 private:
  EkfOptions opt_;
  ins::Strapdown ins_;
  ImuBias bias_;
  Vec15 dx_ = Vec15::Zero();
  Mat15 P_ = Mat15::Zero();
  bool track_transition_ = false;
  bool navigation_only_ = false;
  Mat15 Phi_acc_ = Mat15::Identity();
  Eigen::Vector3d f_b_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_b_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_raw_b_ = Eigen::Vector3d::Zero();
  IntervalTerms interval_;  ///< for the last interval dt (dt 0: none yet)

  /// The update with the GNSS correlated-error block: H_g is its measurement matrix (-I for a
  /// position fix, zero for every other measurement, which still changes P_xg and P_gg).
  template <int M>
  UpdateResult update_augmented(const Eigen::Matrix<double, M, kStates>& H,
                                const Eigen::Matrix<double, M, 3>& H_g,
                                const Eigen::Matrix<double, M, 1>& z,
                                const Eigen::Matrix<double, M, M>& R, double gate_chi2,
                                ConsiderStates consider = {});
  void propagate_gnss_error(const Transition* Phi, double dt_s);

  bool gm_on_ = false;
  Eigen::Vector3d g_n_m_ = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, kStates, 3> P_xg_ = Eigen::Matrix<double, kStates, 3>::Zero();
  Eigen::Matrix3d P_gg_ = Eigen::Matrix3d::Zero();
  double gm_dt_s_ = 0.0;  ///< the interval gm_decay_ and gm_q_m2_ are for
  Eigen::Vector3d gm_decay_ = Eigen::Vector3d::Ones();
  Eigen::Vector3d gm_q_m2_ = Eigen::Vector3d::Zero();
};

}  // namespace dkf::filter
