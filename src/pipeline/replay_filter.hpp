#pragma once
// Late GNSS fixes applied at their own time. A receiver's fix reaches the computer 50-200 ms after
// its time of validity, when the filter has already processed the IMU records up to its arrival;
// the filter alone would count it stale and drop it. ReplayFilter keeps copies of the filter taken
// every snapshot_interval_s over the last history_s and the records fed since the oldest copy; a
// late fix is inserted where it would have been fed on time, and the filter is re-run from the
// copy before that point over the logged records. The state after the replay is what the filter
// would have had with the fix on time (the Filter is a value: a copy continues exactly as the
// original). The epochs already handed out are not revised; the next one carries the fix.
// Memory: history_s / snapshot_interval_s filter copies and the records of history_s.
#include <cstddef>
#include <deque>

#include "filter/filter.hpp"

namespace dkf::pipeline {

struct ReplayOptions {
  /// Fixes up to this much older than the newest IMU record fed are applied at their time; older
  /// ones are counted (late_dropped) and not used. 0: no history (every late fix is stale).
  double history_s = 1.0;
  /// How often a copy of the filter is kept: a late fix re-runs at most this much more than its
  /// delay.
  double snapshot_interval_s = 0.1;
};

class ReplayFilter {
 public:
  ReplayFilter(filter::Filter f, const ReplayOptions& opt);

  /// A fix in time order, or late (at or before an IMU record already fed).
  void feed(const GnssFix& fix);
  const filter::EpochRecord& feed(const ImuSample& s);

  const filter::Filter& filter() const { return filter_; }
  filter::Filter& filter() { return filter_; }
  std::size_t late_applied() const { return late_applied_; }
  /// Late fixes older than the history: not used.
  std::size_t late_dropped() const { return late_dropped_; }

 private:
  struct Entry {
    bool imu = false;
    ImuSample s;
    GnssFix fix;
  };
  struct Snapshot {
    filter::Filter filter;
    std::size_t log_index;  ///< absolute index of the first entry fed after the copy
    double t_s;             ///< time of that entry (an IMU record)
  };
  void trim();

  filter::Filter filter_;
  ReplayOptions opt_;
  std::deque<Entry> log_;
  std::size_t log_base_ = 0;  ///< absolute index of log_.front()
  std::deque<Snapshot> snaps_;
  std::size_t late_applied_ = 0, late_dropped_ = 0;
};

}  // namespace dkf::pipeline
