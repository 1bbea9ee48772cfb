#pragma once
#include <limits>

#include "common/nav_state.hpp"
#include "filter/error_state.hpp"

namespace dkf::filter {

/// The motion pseudo-measurement applied at an epoch (NaN where none).
struct MotionDiag {
  static constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  bool applied = false;
  bool stationary = false;
  bool speed_rejected = false;
  double sigma_lat_mps = kNone, sigma_up_mps = kNone;
  double forward_speed_mps = kNone, sigma_forward_mps = kNone;
  double p_stationary = kNone;
};

/// What the filter knows after one IMU epoch.
struct EpochRecord {
  std::size_t index = 0;  ///< epoch counter (screened IMU records)
  double t_s = 0.0;
  NavState nav;                  ///< after feedback
  ImuBias bias;                  ///< after feedback
  Vec15 sigma = Vec15::Zero();   ///< square root of the covariance diagonal
  bool gnss_due = false;         ///< a GNSS fix belongs to this epoch (whether or not it was used)
  bool gnss_used = false;        ///< ... and it was accepted by the update
  bool gnss_rejected = false;    ///< ... and the innovation gate rejected it
  bool gnss_reacquired = false;  ///< ... and was applied by re-acquisition (Filter options)
  bool gnss_downweighted = false;      ///< ... and was applied down-weighted (beyond the gate)
  bool gnss_vel_rejected = false;      ///< the fix's velocity was rejected by the gate
  bool in_outage = false;              ///< a simulated outage hid it
  bool model_prior = false;            ///< the modelling step replaced the prior at this epoch
  Vec15 dx_posterior = Vec15::Zero();  ///< x+ before feedback (zero without an update)
  double nis = 0.0;                    ///< of the GNSS position update (when one was tried)
  /// GNSS position innovation (INS minus fix, NED, m), its standard deviations (the square root of
  /// the diagonal of S = H P- H^T + R) and the gate it was tested against (0: none).
  Eigen::Vector3d gnss_innovation_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d gnss_innovation_sigma_m = Eigen::Vector3d::Zero();
  double gnss_gate_chi2 = 0.0;
  int gnss_quality = 0;  ///< GnssFix::quality of the fix
  /// The same for the fix's velocity (m/s), when one was tried (gnss_vel_tried).
  bool gnss_vel_tried = false;
  Eigen::Vector3d gnss_vel_innovation_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d gnss_vel_innovation_sigma_mps = Eigen::Vector3d::Zero();
  double gnss_vel_nis = 0.0;
  Eigen::Vector3d f_b = Eigen::Vector3d::Zero();      ///< bias-corrected specific force, m/s^2
  Eigen::Vector3d omega_b = Eigen::Vector3d::Zero();  ///< bias-corrected angular rate, rad/s
  MotionDiag motion;
};

}  // namespace dkf::filter
