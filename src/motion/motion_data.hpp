#pragma once
// What the motion network learns from: the raw IMU as channels, and the vehicle's motion from the
// reference solution at every IMU epoch (body-frame velocity v_b = C_bn^T v_n moved to the
// vehicle frame's constrained point and turned into its axes, and whether the vehicle stands
// still).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/dataset.hpp"
#include "filter/motion_source.hpp"
#include "motion/motion_head.hpp"

namespace dkf::motion {

inline constexpr int kChannels = 6;  ///< gyro x, y, z (rad/s), specific force x, y, z (m/s^2)
using Channels = Eigen::Matrix<double, kChannels, 1>;

/// The channels of a record: rates as they are, increments divided by their interval dt_s.
Channels imu_channels(const ImuSample& s, double dt_s);

/// A stretch of records without a data gap: channels (kChannels x N) and targets per record.
struct MotionSegment {
  Eigen::MatrixXf X;
  std::vector<HeadTarget> y;
  std::vector<char> valid;  ///< a reference (with velocity and attitude) exists at the record
};

struct MotionData {
  std::string name;
  std::vector<MotionSegment> segments;
  double median_dt_s = 0.0;
  std::size_t records() const;
  std::size_t valid_records() const;
};

struct MotionDataOptions {
  double stationary_speed_mps = 0.1;  ///< a reference speed below this is a stop
  double max_gap_s = 0.25;            ///< a longer step between records starts a new segment
  /// The reference's attitude is taken this long before its velocity (s): for a reference whose
  /// velocity lags its own attitude (KITTI's OXTS, by about 0.1 s: docs/motion.md), so that the
  /// targets do not carry the lag's false lateral velocity (speed x yaw rate x lag).
  double attitude_lead_s = 0.0;
};

/// screened_imu: the records the filter is fed (pipeline::prepare_imu). The targets are the
/// velocity of vf's point, v_v = C_bv (v_b + omega_b x lever_b), omega_b the record's gyro rate:
/// what the filter's vehicle-velocity measurement (filter/vehicle_measurement.hpp) compares with
/// zero. The reference must have velocity and attitude (InputError naming the data set otherwise).
MotionData build_motion_data(const Dataset& ds, const std::vector<ImuSample>& screened_imu,
                             const filter::VehicleFrame& vf, const MotionDataOptions& opt);

/// The rotation from the IMU's axes to the vehicle's, estimated as the one that turns the mean
/// direction of the reference body-frame velocity (records faster than min_speed_mps) onto the
/// forward axis, by the smallest rotation (roll about the forward axis is not observable from
/// velocity and is left at zero). Throws InputError when no record is fast enough.
Eigen::Matrix3d estimate_C_bv(const std::vector<const Dataset*>& sets, double min_speed_mps = 5.0);

/// A training drive for estimate_forward_lever_m: its reference and the records the filter is fed.
struct LeverDrive {
  const Dataset* ds = nullptr;
  const std::vector<ImuSample>* imu = nullptr;
};

/// The distance d (m) along the vehicle's forward axis from the IMU to the point whose lateral and
/// vertical velocity is zero (on a car, near the rear axle's centre). A car turning at yaw rate
/// omega_z moves an IMU d behind that point sideways at -omega_z d; with omega_v = C_bv omega_b the
/// point's velocity is v_v + omega_v x (d, 0, 0), so its lateral and vertical rows are
/// v_y + omega_z d = 0 and v_z - omega_y d = 0, solved for d by least squares over the records
/// moving forward faster than min_speed_mps (the reference's velocity, the record's gyro rate).
/// Only the forward offset: the lateral and vertical offsets act through the roll rate, which a
/// car barely has, and cannot be told from noise. Throws InputError when no record turns.
double estimate_forward_lever_m(const std::vector<LeverDrive>& drives, const Eigen::Matrix3d& C_bv,
                                double min_speed_mps = 2.0);

/// How long the reference's velocity lags its attitude: the shift (a multiple of step_s within
/// +-max_s) that makes the reference's lateral velocity in the vehicle frame, C_bv C_bn(t - lead)^T
/// v_n(t), smallest in the mean square over the reference epochs faster than min_speed_mps. A
/// consistent reference gives 0; the lag shows in turns, as speed x yaw rate x lag. Throws
/// InputError when no epoch is fast enough.
double estimate_attitude_lead_s(const std::vector<const Dataset*>& sets,
                                const Eigen::Matrix3d& C_bv, double max_s = 0.2,
                                double step_s = 0.01, double min_speed_mps = 2.0);

}  // namespace dkf::motion
