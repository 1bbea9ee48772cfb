#pragma once
// Screening of IMU time tags before integration. Real logs repeat records, step backwards and drop
// out (KITTI 2011_10_03_drive_0034's 100 Hz stream has all three:
// data/kitti/extract_100hz/README.md).
#include <vector>

#include "common/imu_sample.hpp"

namespace dkf::filter {

struct TimeEvent {
  enum class Kind { kBackward, kDuplicate, kGap, kSynthetic };
  Kind kind;
  std::size_t index;  ///< index of the offending record in the input
  double t_s;         ///< its time tag
  double dt_s;        ///< its step from the last kept record
};

struct TimeReport {
  std::size_t input_records = 0;
  std::size_t kept_records = 0;
  std::size_t backward = 0;   ///< records dropped because their time is before the last kept one
  std::size_t duplicate = 0;  ///< records dropped because their time equals the last kept one
  std::size_t gaps = 0;       ///< steps longer than max_gap_s (kept; the filter bridges them)
  std::size_t synthetic = 0;  ///< records dropped as synthetic (see screen_imu_times)
  double longest_gap_s = 0.0;
  double median_dt_s = 0.0;
  std::vector<TimeEvent> events;
};

/// Returns the records that strictly increase in time (the first of any non-increasing run is kept)
/// and a report of every dropped record and every gap longer than max_gap_s. Runs of records whose
/// six IMU values lie exactly on straight lines in time (second differences zero to rounding,
/// min_synthetic_run records or more) are not measurements: a resampler filled a dropout with
/// interpolated values (KITTI's sync frames 3156..3169 of 2011_10_03_drive_0034, for instance).
/// They are dropped, which turns them back into the data gap they are; 0 disables the check.
std::vector<ImuSample> screen_imu_times(const std::vector<ImuSample>& in, double max_gap_s,
                                        TimeReport& report, int min_synthetic_run = 4);

}  // namespace dkf::filter
