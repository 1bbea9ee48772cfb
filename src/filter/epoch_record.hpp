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
  NavState nav;                 ///< after feedback
  ImuBias bias;                 ///< after feedback
  Vec15 sigma = Vec15::Zero();  ///< square root of the covariance diagonal
  bool gnss_due = false;        ///< a GNSS fix belongs to this epoch (whether or not it was used)
  bool gnss_used = false;       ///< ... and it was accepted by the update
  bool gnss_rejected = false;   ///< ... and the innovation gate rejected it
  bool in_outage = false;       ///< a simulated outage hid it
  bool model_prior = false;     ///< the modelling step replaced the prior at this epoch
  Vec15 dx_posterior = Vec15::Zero();  ///< x+ before feedback (zero without an update)
  double nis = 0.0;
  Eigen::Vector3d f_b = Eigen::Vector3d::Zero();      ///< bias-corrected specific force, m/s^2
  Eigen::Vector3d omega_b = Eigen::Vector3d::Zero();  ///< bias-corrected angular rate, rad/s
  MotionDiag motion;
};

}  // namespace dkf::filter
