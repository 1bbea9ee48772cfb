#pragma once
// Getting a low-cost IMU ready for the filter when the data set has no reference attitude (an RTK
// track gives positions and velocities only): the IMU's mounting in the vehicle, the offset of its
// clock against GNSS time, and the initial attitude and gyro bias. All of it from the data:
//  * the GNSS track gives the vehicle's kinematics: velocity (the fixes' own, or central
//    differences of positions), acceleration, course and track pitch;
//  * in the vehicle frame (x forward along the track, z down, no side slip: a road vehicle) the
//    specific force is f_v = C_nv (a_n - g_n) and the turn rate is about the local vertical; the
//    IMU measures the same vectors in its own axes, so the mounting rotation C_bv (IMU to vehicle)
//    is the solution of Wahba's problem over the drive (Markley 1988: SVD of the attitude profile
//    matrix);
//  * the IMU's time offset is where its vertical rate best matches the GNSS course rate;
//  * at rest the accelerometers level the IMU (roll, pitch) and the gyro mean is its bias (a MEMS
//    gyro's bias, ~0.1-1 deg/s, dwarfs the earth rate of 0.004 deg/s, which is neglected here);
//  * heading comes from the GNSS course once the vehicle moves (Groves 2013, section 14.2.1).
#include <optional>
#include <vector>

#include "common/imu_sample.hpp"
#include "common/nav_state.hpp"

namespace dkf::ins {

/// The vehicle's motion from the GNSS fixes, at the fix epochs.
struct GnssKinematics {
  std::vector<double> t_s;
  std::vector<Vector3d> v_n;  ///< m/s, NED
  std::vector<Vector3d> a_n;  ///< m/s^2, NED (central differences of v_n)
  std::vector<bool> valid;    ///< both neighbours within max_step_s
};

/// Velocity from the fixes' own when every fix has one, else from central differences of the
/// positions; acceleration from central differences of the velocity.
GnssKinematics gnss_kinematics(const std::vector<GnssFix>& gnss, double max_step_s = 1.0);

/// Means of the IMU's angular rate and specific force over time intervals, from running integrals
/// (so that thousands of intervals cost one pass). Rate and increment records alike.
class ImuIntegral {
 public:
  explicit ImuIntegral(const std::vector<ImuSample>& imu);
  /// Mean rate (rad/s) and specific force (m/s^2) over [a, b] of the IMU's clock; nothing outside
  /// the data or for an empty interval.
  bool mean(double a_s, double b_s, Vector3d& omega_b, Vector3d& f_b) const;

 private:
  void at(double t, Vector3d& w, Vector3d& f) const;
  std::vector<double> t_;
  std::vector<Vector3d> iw_, if_;  ///< running integrals at t_
};

struct StaticInterval {
  double t_begin_s = 0.0, t_end_s = 0.0;
  Vector3d mean_omega_b = Vector3d::Zero();  ///< rad/s
  Vector3d mean_f_b = Vector3d::Zero();      ///< m/s^2
};

/// The interval from the start of the data during which the GNSS speed stays below max_speed_mps
/// (ending margin_s before the vehicle moves), if it lasts at least min_length_s.
std::optional<StaticInterval> initial_static_interval(const std::vector<ImuSample>& imu,
                                                      const GnssKinematics& kin,
                                                      double max_speed_mps = 0.2,
                                                      double min_length_s = 2.0,
                                                      double margin_s = 0.5);

/// Roll and pitch (rad) of a body at rest from its mean specific force, f_b = -C_nb g_n.
Eigen::Vector2d level_from_specific_force(const Vector3d& f_b);

struct MountingOptions {
  double min_speed_mps = 3.0;    ///< epochs slower than this are not used (course undefined)
  double sigma_f_mps2 = 0.5;     ///< weight of the specific-force pairs
  double sigma_w_radps = 0.02;   ///< weight of the turn-rate pairs
  double imu_time_offset_s = 0;  ///< added to the IMU's time tags before comparing
  Vector3d gyro_bias_b = Vector3d::Zero();  ///< removed from the IMU's rates first
};

struct MountingEstimate {
  /// IMU body axes -> vehicle axes (FRD): the IMU's attitude in the vehicle, as C_bn is the body's
  /// in the navigation frame.
  Matrix3d C_bv = Matrix3d::Identity();
  Vector3d rpy_rad = Vector3d::Zero();  ///< roll, pitch, yaw of C_bv
  std::size_t epochs = 0;
  double rms_f_mps2 = 0.0, rms_w_radps = 0.0;  ///< residuals of the fit
};

/// Wahba's problem over the GNSS epochs of the drive; throws InputError if fewer than 20 epochs
/// move faster than min_speed_mps.
MountingEstimate estimate_mounting(const std::vector<ImuSample>& imu, const GnssKinematics& kin,
                                   const MountingOptions& opt = {});

struct TimeOffsetEstimate {
  double offset_s = 0.0;  ///< to add to the IMU's time tags
  double rms_at_zero_radps = 0.0, rms_at_best_radps = 0.0;
  std::size_t epochs = 0;
};

/// Grid search over [-max_s, max_s]: the IMU's vertical rate (in the vehicle frame, C_bv applied)
/// against the GNSS course rate, at epochs faster than min_speed_mps.
TimeOffsetEstimate estimate_imu_time_offset(const std::vector<ImuSample>& imu,
                                            const GnssKinematics& kin, const Matrix3d& C_bv,
                                            double max_s = 0.5, double step_s = 0.005,
                                            double min_speed_mps = 3.0);

/// The IMU records in the vehicle frame (C_bv applied to both triads) with offset_s added to
/// their time tags.
std::vector<ImuSample> to_vehicle_frame(const std::vector<ImuSample>& imu, const Matrix3d& C_bv,
                                        double offset_s);

struct Alignment {
  NavState state;  ///< of the IMU, at the first fix faster than min_speed_mps
  ImuBias bias;    ///< gyro bias from the static interval at the start (zero without one)
  std::optional<StaticInterval> rest;
};

/// Initial state for a road vehicle whose IMU is in the vehicle frame: position from the fix
/// (minus the lever arm), velocity from the track, yaw = course, pitch = track pitch, roll 0.
/// Throws InputError if the vehicle never moves faster than min_speed_mps.
Alignment align_on_track(const std::vector<ImuSample>& imu_v, const std::vector<GnssFix>& gnss,
                         const GnssKinematics& kin, const Vector3d& lever_arm_b_m,
                         double min_speed_mps = 3.0);

}  // namespace dkf::ins
