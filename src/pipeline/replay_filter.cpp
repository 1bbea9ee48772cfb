#include "pipeline/replay_filter.hpp"

#include <algorithm>

#include "filter/outages.hpp"

namespace dkf::pipeline {

ReplayFilter::ReplayFilter(filter::Filter f, const ReplayOptions& opt)
    : filter_(std::move(f)), opt_(opt) {}

void ReplayFilter::feed(const GnssFix& fix) {
  const std::optional<double> last = filter_.last_imu_time();
  // On time: no IMU record at or after the fix's time has been fed (the pipeline's rule: a fix is
  // fed before the first record with t >= t_fix - slack).
  if (!last || *last < fix.t_s - filter::kFixTimeSlack_s || opt_.history_s <= 0.0) {
    filter_.feed(fix);
    if (opt_.history_s > 0.0) log_.push_back({false, {}, fix});
    return;
  }
  // Where it would have been fed: before the first logged IMU record at or after its time, and
  // after the fixes logged there that are not newer than it.
  std::size_t pos = log_.size();
  // An IMU record before the fix's time is still in the log (or the log holds the whole run).
  bool older_logged = false;
  for (std::size_t i = log_.size(); i-- > 0;) {
    if (!log_[i].imu) continue;
    if (log_[i].s.t_s < fix.t_s - filter::kFixTimeSlack_s) {
      older_logged = true;
      break;
    }
    pos = i;
  }
  while (pos > 0 && !log_[pos - 1].imu && log_[pos - 1].fix.t_s > fix.t_s) --pos;
  const std::size_t abs_pos = log_base_ + pos;
  // The latest copy taken at or before that point.
  auto snap = snaps_.end();
  for (auto it = snaps_.begin(); it != snaps_.end(); ++it)
    if (it->log_index <= abs_pos) snap = it;
  if (snap == snaps_.end() || (!older_logged && log_base_ > 0)) {
    // Older than the history: the records it belongs between were trimmed.
    ++late_dropped_;
    return;
  }
  log_.insert(log_.begin() + static_cast<std::ptrdiff_t>(pos), Entry{false, {}, fix});
  filter_ = snap->filter;
  const std::size_t from = snap->log_index;
  snaps_.erase(std::next(snap), snaps_.end());
  double last_snap_t = snap->t_s;
  for (std::size_t i = from - log_base_; i < log_.size(); ++i) {
    const Entry& e = log_[i];
    if (!e.imu) {
      filter_.feed(e.fix);
      continue;
    }
    if (e.s.t_s - last_snap_t >= opt_.snapshot_interval_s) {
      snaps_.push_back({filter_, log_base_ + i, e.s.t_s});
      last_snap_t = e.s.t_s;
    }
    filter_.feed(e.s);
  }
  ++late_applied_;
}

const filter::EpochRecord& ReplayFilter::feed(const ImuSample& s) {
  if (opt_.history_s > 0.0) {
    if (snaps_.empty() || s.t_s - snaps_.back().t_s >= opt_.snapshot_interval_s)
      snaps_.push_back({filter_, log_base_ + log_.size(), s.t_s});
    log_.push_back({true, s, {}});
    trim();
  }
  return filter_.feed(s);
}

void ReplayFilter::trim() {
  const double t_now = log_.back().s.t_s;
  // Keep the newest copy at least history_s old: a fix that late still has one to start from.
  while (snaps_.size() > 1 && snaps_[1].t_s <= t_now - opt_.history_s) snaps_.pop_front();
  while (!log_.empty() && log_base_ < snaps_.front().log_index) {
    log_.pop_front();
    ++log_base_;
  }
}

}  // namespace dkf::pipeline
