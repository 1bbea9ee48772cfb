#pragma once
// Screening of IMU time tags before integration. Real logs repeat records, step backwards and drop
// out (KITTI 2011_10_03_drive_0034's 100 Hz stream has all three:
// data/kitti/extract_100hz/README.md).
#include <deque>
#include <optional>
#include <vector>

#include "common/exact_median.hpp"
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

/// screen_imu_times one record at a time (what it is a loop over): push() the records in file
/// order, take the kept ones with pop() as they are decided, finish() after the last. A record is
/// decided once the collinear run it may belong to is closed or long enough, so at most
/// min_synthetic_run + 2 records are held; memory does not grow with the stream (the median
/// interval is counted per distinct value: common/exact_median.hpp).
class TimeScreener {
 public:
  TimeScreener(double max_gap_s, int min_synthetic_run);
  void push(const ImuSample& s);
  /// No more records: decides the ones still held and sets report().median_dt_s.
  void finish();
  /// The next kept record, in order; false when none is decided yet.
  bool pop(ImuSample& out);
  /// Complete after finish() (counts and events so far before).
  const TimeReport& report() const { return report_; }

 private:
  void advance_runs();
  void decide_until(std::size_t end, bool synthetic);
  void screen(const ImuSample& s, std::size_t index, bool synthetic);
  const ImuSample& raw(std::size_t index) const { return raw_[index - raw_base_]; }

  double max_gap_s_;
  int min_run_;
  std::deque<ImuSample> raw_;  ///< input records from raw_base_ on (the undecided and the context)
  std::size_t raw_base_ = 0;
  std::size_t n_ = 0;                  ///< records pushed
  std::size_t decided_ = 0;            ///< records decided
  std::size_t run_i_ = 1, run_j_ = 1;  ///< the open collinear run (screen_imu_times's i and j)
  std::deque<ImuSample> kept_;         ///< decided and kept, not yet popped
  std::optional<ImuSample> last_kept_;
  ExactMedian dt_;
  TimeReport report_;
};

}  // namespace dkf::filter
