#pragma once
// Alignment on the GNSS track as the records stream in (ins::align_on_track, the step `dkf ekf`
// runs over the whole data set in pipeline::prepare_dataset): the IMU records (already in the
// vehicle frame) and the fixes are kept until the track has moved fast enough to give a heading;
// the alignment is tried once the IMU covers the newest fix, and accepted only when the fix it
// starts from has the two fixes after it that its velocity and acceleration need, so that it is the
// alignment the whole data set would have given. Memory: at most buffer_s of records (a rest
// longer than that is averaged over its last buffer_s for the gyro bias).
#include <optional>
#include <vector>

#include "common/imu_sample.hpp"
#include "ins/alignment.hpp"

namespace dkf::pipeline {

class TrackAligner {
 public:
  TrackAligner(const Eigen::Vector3d& lever_arm_b_m, double min_speed_mps, double buffer_s);
  void add_imu(const ImuSample& s_v);
  void add_gnss(const GnssFix& fix);
  /// The alignment, once the data allow it (then the same on every later call).
  std::optional<ins::Alignment> try_align();
  /// Everything kept (for the message when the data end before an alignment).
  double span_s() const;

 private:
  void trim();

  Eigen::Vector3d lever_arm_b_m_;
  double min_speed_mps_, buffer_s_;
  std::vector<ImuSample> imu_;
  std::vector<GnssFix> gnss_;
  std::size_t fixes_at_last_try_ = 0;
  std::optional<ins::Alignment> result_;
};

}  // namespace dkf::pipeline
