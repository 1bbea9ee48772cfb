#pragma once
// The plug-in point for vehicle-motion pseudo-measurements: the non-holonomic constraint of a car
// (zero lateral and vertical velocity), a forward speed, and stops (zero velocity, zero rate). A
// source sees every raw IMU record and, at the filter's motion cadence, says what it measures this
// epoch and how well; the filter turns that into updates (Ekf::update_vehicle_velocity,
// update_zero_velocity, update_zero_rate). The fixed-sigma constraint (FixedNhc) and the learned
// measurements (motion/learned_source.hpp) are two sources behind this one seam.
#include <Eigen/Core>
#include <limits>
#include <memory>
#include <optional>

#include "common/imu_sample.hpp"
#include "common/nav_state.hpp"

namespace dkf::filter {

/// Where the vehicle's constrained point and axes are relative to the IMU.
struct VehicleFrame {
  /// IMU body (FRD) to vehicle (forward, right, down): v_v = C_bv v_b.
  Eigen::Matrix3d C_bv = Eigen::Matrix3d::Identity();
  /// From the IMU to the point whose lateral and vertical velocity is zero (e.g. the rear axle's
  /// centre), in the IMU body frame, m.
  Eigen::Vector3d lever_b_m = Eigen::Vector3d::Zero();
};

/// What a source measures at one epoch; each part is optional. Sigmas are standard deviations.
struct MotionMeasurement {
  /// Lateral (y) and vertical (z) vehicle velocity with these sigmas, m/s: zero for a car (the
  /// non-holonomic constraint); a measured value only where the evaluation's oracle gives one.
  std::optional<Eigen::Vector2d> sigma_lat_up_mps;
  Eigen::Vector2d lat_up_mps = Eigen::Vector2d::Zero();
  /// Forward (x) vehicle speed, m/s, and its sigma.
  std::optional<double> forward_speed_mps;
  double sigma_forward_mps = 0.0;
  /// Reject the forward speed when its normalised innovation squared exceeds this (chi-square, 1
  /// degree of freedom); 0: never. A learned speed outside what the network saw in training can
  /// be confidently wrong; the filter's own velocity covariance then tells.
  double speed_gate_chi2 = 0.0;
  /// The vehicle stands still: zero velocity (sigma, m/s) and zero body rate besides the earth's
  /// (sigma, rad/s).
  bool stationary = false;
  double sigma_zupt_mps = 0.01;
  double sigma_zaru_radps = 1e-3;
  /// Only the evaluation's oracles (eval/reference_motion.hpp) give these: the NED velocity with
  /// this sigma per component; a heading (yaw of C_bn, rad) with its sigma.
  std::optional<Eigen::Vector3d> v_n_mps;
  double sigma_v_n_mps = 0.0;
  std::optional<double> yaw_rad;
  double sigma_yaw_rad = 0.0;
  /// Diagnostics kept in the epoch record (NaN when the source does not produce them).
  double p_stationary = std::numeric_limits<double>::quiet_NaN();
};

/// What the filter tells a source when it asks (the INS state before the update).
struct MotionContext {
  double t_s = 0.0;
  const NavState* nav = nullptr;
  const ImuBias* bias = nullptr;
  /// The filter's outage schedule hides GNSS at t_s.
  bool gnss_hidden = false;
  /// Time since the last accepted GNSS position fix, s (1e300 or more before the first): a source
  /// that learns while GNSS aids the INS tells a real outage, which no schedule announces, by it.
  double t_since_gnss_fix_s = std::numeric_limits<double>::infinity();
};

class MotionSource {
 public:
  virtual ~MotionSource() = default;
  /// Every IMU record as fed, in time order (before the filter's epoch is processed).
  virtual void observe(const ImuSample& raw) = 0;
  /// At the motion cadence: the measurement, or nothing (the source is silent this epoch, e.g.
  /// its window is not full or not finite).
  virtual std::optional<MotionMeasurement> measure(const MotionContext& ctx) = 0;
  /// The vehicle frame the measurements refer to.
  virtual const VehicleFrame& vehicle_frame() const = 0;
  virtual std::unique_ptr<MotionSource> clone() const = 0;
};

/// The classical constraint: zero lateral and vertical velocity with a fixed sigma every time
/// (Shin 2001, section 4.3), in the given vehicle frame (identity: the IMU's axes are the car's).
class FixedNhc final : public MotionSource {
 public:
  FixedNhc(double sigma_lateral_mps, double sigma_vertical_mps, const VehicleFrame& vf = {})
      : vf_(vf) {
    m_.sigma_lat_up_mps = Eigen::Vector2d(sigma_lateral_mps, sigma_vertical_mps);
  }
  void observe(const ImuSample&) override {}
  std::optional<MotionMeasurement> measure(const MotionContext&) override { return m_; }
  const VehicleFrame& vehicle_frame() const override { return vf_; }
  std::unique_ptr<MotionSource> clone() const override { return std::make_unique<FixedNhc>(*this); }

 private:
  VehicleFrame vf_;
  MotionMeasurement m_;
};

}  // namespace dkf::filter
