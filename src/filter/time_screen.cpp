#include "filter/time_screen.hpp"

#include <algorithm>

namespace dkf::filter {

namespace {

// Is record i's value on the straight line through its neighbours (in time), on all six channels?
bool on_line(const ImuSample& a, const ImuSample& b, const ImuSample& c) {
  const double w = (b.t_s - a.t_s) / (c.t_s - a.t_s);
  Eigen::Matrix<double, 6, 1> va, vb, vc;
  va << a.gyro_b, a.accel_b;
  vb << b.gyro_b, b.accel_b;
  vc << c.gyro_b, c.accel_b;
  for (int k = 0; k < 6; ++k) {
    const double lin = va(k) + w * (vc(k) - va(k));
    const double scale = std::max({std::abs(va(k)), std::abs(vb(k)), std::abs(vc(k)), 1e-3});
    // Rounding of the values (1e-9 relative) and of the time tags (1 ns in 0.1 s, i.e. 1e-8 of the
    // change).
    if (std::abs(vb(k) - lin) > 1e-9 * scale + 1e-6 * std::abs(vc(k) - va(k))) return false;
  }
  return true;
}

}  // namespace

// A run starts at record i and extends while record j is on the line through its neighbours
// (cond(j) below); records i..j-1 of a run of at least min_run are synthetic (its two ends are real
// samples that the resampler interpolated between, so they are kept), and the next run starts at
// j + 1. Streamed: cond(j) is tested as soon as record j + 1 arrives.
TimeScreener::TimeScreener(double max_gap_s, int min_synthetic_run)
    : max_gap_s_(max_gap_s), min_run_(min_synthetic_run) {}

void TimeScreener::push(const ImuSample& s) {
  ++report_.input_records;
  raw_.push_back(s);
  ++n_;
  if (min_run_ <= 0) {
    decide_until(n_, false);
  } else {
    if (decided_ == 0) decide_until(1, false);  // the first record is never inside a run
    advance_runs();
  }
  // Context the runs still need: record run_j_ - 1 and everything undecided.
  const std::size_t keep_from = min_run_ <= 0 ? decided_ : std::min(decided_, run_j_ - 1);
  while (raw_base_ < keep_from) {
    raw_.pop_front();
    ++raw_base_;
  }
}

void TimeScreener::advance_runs() {
  while (run_j_ + 1 < n_) {
    const std::size_t j = run_j_;
    const bool cond = raw(j + 1).t_s > raw(j).t_s && raw(j).t_s > raw(j - 1).t_s &&
                      on_line(raw(j - 1), raw(j), raw(j + 1));
    if (cond) {
      ++run_j_;
      // Long enough already: the records up to the run's current end are synthetic for sure.
      if (static_cast<int>(run_j_ - run_i_) >= min_run_) decide_until(run_j_, true);
      continue;
    }
    // The run closes at j: i..j-1 synthetic when long enough, j itself real.
    if (static_cast<int>(j - run_i_) >= min_run_) decide_until(j, true);
    decide_until(j + 1, false);
    run_i_ = run_j_ = j + 1;
  }
}

void TimeScreener::finish() {
  if (min_run_ > 0 && run_i_ < n_ && static_cast<int>(run_j_ - run_i_) >= min_run_)
    decide_until(run_j_, true);
  decide_until(n_, false);
  raw_.clear();
  raw_base_ = n_;
  report_.median_dt_s = dt_.size() > 0 ? dt_.value() : 0.0;
}

void TimeScreener::decide_until(std::size_t end, bool synthetic) {
  for (; decided_ < end; ++decided_) screen(raw(decided_), decided_, synthetic);
}

void TimeScreener::screen(const ImuSample& s, std::size_t i, bool synthetic) {
  TimeReport& report = report_;
  if (synthetic) {
    ++report.synthetic;
    report.events.push_back(
        {TimeEvent::Kind::kSynthetic, i, s.t_s, last_kept_ ? s.t_s - last_kept_->t_s : 0.0});
    return;
  }
  if (last_kept_) {
    const double dt = s.t_s - last_kept_->t_s;
    if (dt < 0.0) {
      ++report.backward;
      report.events.push_back({TimeEvent::Kind::kBackward, i, s.t_s, dt});
      return;
    }
    if (dt == 0.0) {
      ++report.duplicate;
      report.events.push_back({TimeEvent::Kind::kDuplicate, i, s.t_s, dt});
      return;
    }
    if (dt > max_gap_s_) {
      ++report.gaps;
      report.longest_gap_s = std::max(report.longest_gap_s, dt);
      report.events.push_back({TimeEvent::Kind::kGap, i, s.t_s, dt});
    }
    dt_.add(dt);
  }
  last_kept_ = s;
  ++report.kept_records;
  kept_.push_back(s);
}

bool TimeScreener::pop(ImuSample& out) {
  if (kept_.empty()) return false;
  out = kept_.front();
  kept_.pop_front();
  return true;
}

std::vector<ImuSample> screen_imu_times(const std::vector<ImuSample>& in, double max_gap_s,
                                        TimeReport& report, int min_synthetic_run) {
  TimeScreener screener(max_gap_s, min_synthetic_run);
  std::vector<ImuSample> out;
  out.reserve(in.size());
  ImuSample s;
  for (const auto& r : in) {
    screener.push(r);
    while (screener.pop(s)) out.push_back(s);
  }
  screener.finish();
  while (screener.pop(s)) out.push_back(s);
  report = screener.report();
  return out;
}

}  // namespace dkf::filter
