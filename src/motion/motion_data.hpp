#pragma once
// What the motion network learns from: the raw IMU as channels, and the vehicle's motion from the
// reference solution at every IMU epoch (body-frame velocity v_b = C_bn^T v_n, turned into the
// vehicle frame, and whether the vehicle stands still).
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
};

/// screened_imu: the records the filter is fed (eval::prepare_imu). The reference must have
/// velocity and attitude (InputError naming the data set otherwise).
MotionData build_motion_data(const Dataset& ds, const std::vector<ImuSample>& screened_imu,
                             const filter::VehicleFrame& vf, const MotionDataOptions& opt);

/// The rotation from the IMU's axes to the vehicle's, estimated as the one that turns the mean
/// direction of the reference body-frame velocity (records faster than min_speed_mps) onto the
/// forward axis, by the smallest rotation (roll about the forward axis is not observable from
/// velocity and is left at zero). Throws InputError when no record is fast enough.
Eigen::Matrix3d estimate_C_bv(const std::vector<const Dataset*>& sets, double min_speed_mps = 5.0);

}  // namespace dkf::motion
