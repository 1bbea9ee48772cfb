#pragma once
// dkf.Filter's state: the pipeline's live run (pipeline/live_run.hpp) with what the Python calls
// check before they push (the kind of IMU record, time order, a motion model's rate), and the list
// the epochs a call closes are collected into. The bindings are in filter_push.cpp.
#include <fmt/core.h>

#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "arrays.hpp"
#include "common/error.hpp"
#include "filter/filter.hpp"
#include "motion/learned_source.hpp"
#include "pipeline/live_run.hpp"

namespace dkf::python {

/// A motion model file's learned measurements, as dkf ekf and dkf stream use them.
struct MotionPlugin {
  std::shared_ptr<const motion::MotionModel> model;
  motion::MotionUse use;
  std::string path;
};

// LiveRun hands each closed epoch to its output; the wrapper's output writes to the list of the
// call in progress, named here rather than captured, so that a copy of the run (a branch) needs no
// rebinding: whichever copy is fed writes to its own call's list.
inline thread_local std::vector<filter::EpochRecord>* t_closed = nullptr;

inline void collect_closed(const filter::EpochRecord& rec) {
  if (t_closed) t_closed->push_back(rec);
}

class ClosedInto {
 public:
  explicit ClosedInto(std::vector<filter::EpochRecord>& out) : prev_(t_closed) { t_closed = &out; }
  ~ClosedInto() { t_closed = prev_; }
  ClosedInto(const ClosedInto&) = delete;
  ClosedInto& operator=(const ClosedInto&) = delete;

 private:
  std::vector<filter::EpochRecord>* prev_;
};

/// The run, its refusals of the configuration (an align: setting a stream cannot follow) named as
/// the constructor's.
inline pipeline::LiveRun live_run(const pipeline::Options& opt,
                                  const pipeline::PrepareOptions& align, double fix_history_s,
                                  pipeline::MotionFactory make_motion) {
  pipeline::LiveOptions live;
  live.replay.history_s = fix_history_s;
  try {
    return pipeline::LiveRun(opt, align, live, &collect_closed, std::move(make_motion));
  } catch (const InputError& e) {
    throw InputError(fmt::format("Filter: config: {}", e.what()));
  }
}

/// dkf.Filter: pipeline::LiveRun (what dkf stream runs) plus the checks that name the Python
/// argument.
class PushFilter {
 public:
  PushFilter(const pipeline::Options& opt, const pipeline::PrepareOptions& align,
             double fix_history_s, pipeline::MotionFactory make_motion, std::string source,
             const std::optional<MotionPlugin>& unchecked_model)
      : run_(live_run(opt, align, fix_history_s, std::move(make_motion))),
        source_(std::move(source)),
        fix_history_s_(fix_history_s),
        imu_offset_s_(align.imu_time_offset_s),
        unchecked_model_(unchecked_model) {}

  void start_at(const NavState& initial, const ImuBias& bias) { run_.start_at(initial, bias); }

  /// One record through the preparation; the epochs it closes are appended to closed.
  void feed_imu(const ImuSample& s, const char* where, std::vector<filter::EpochRecord>& closed) {
    check_imu_time(s.t_s, where, "t_s");
    precheck_kind(s.kind, where);
    kind_ = s.kind;
    if (unchecked_model_) check_model_rate(s.t_s);
    ClosedInto into(closed);
    run_.push_imu(s);
    last_imu_t_ = s.t_s;
  }

  void feed_gnss(const GnssFix& fix, const char* where, const char* arg) {
    check_gnss_time(fix.t_s, where, arg);
    run_.push_gnss(fix);
    last_fix_t_ = fix.t_s;
  }

  std::vector<filter::EpochRecord> finish() {
    check_open("Filter.finish");
    finished_ = true;
    std::vector<filter::EpochRecord> closed;
    ClosedInto into(closed);
    try {
      run_.finish();
    } catch (const InputError& e) {
      throw InputError(fmt::format("Filter.finish: {}", e.what()));
    }
    return closed;
  }

  void check_open(const char* where) const {
    if (finished_)
      throw InputError(fmt::format(
          "{}: this filter was finished (finish() was called): copy it before finishing to go on",
          where));
  }

  /// The preparation drops backward and duplicate time tags as dkf stream and run_ekf do; refused
  /// here is only what no screening can place.
  void check_imu_time(double t_s, const char* where, const std::string& arg) const {
    check_open(where);
    check_finite(t_s, where, arg.c_str());
    if (start_t_s_ && t_s < *start_t_s_ - 1e-9)
      throw InputError(fmt::format(
          "{}: {}: {} s is before the data set's alignment at {} s, where the filter starts "
          "(Filter.start_t_s; run_ekf drops the records before it too)",
          where, arg, t_s, *start_t_s_));
  }
  void check_gnss_time(double t_s, const char* where, const std::string& arg) const {
    check_open(where);
    check_finite(t_s, where, arg.c_str());
    if (last_fix_t_ && t_s < *last_fix_t_)
      throw InputError(
          fmt::format("{}: {}: {} s is before the previous fix's {} s (fixes must be in time "
                      "order; one may come late, after IMU records past its time: fix_history_s)",
                      where, arg, t_s, *last_fix_t_));
  }

  /// The check feed_imu will make, made on records about to be fed (so that a whole array is
  /// refused before any of it is fed).
  void precheck_model_rate(const std::vector<ImuSample>& next) const {
    if (!unchecked_model_) return;
    std::vector<double> d = dts_;
    std::optional<double> last = last_imu_t_;
    for (const ImuSample& s : next) {
      if (d.size() >= 50) break;
      if (last) d.push_back(s.t_s - *last);
      last = s.t_s;
    }
    if (d.size() >= 50) check_rate_of(d);
  }
  void precheck_kind(ImuSample::Kind k, const char* where) const {
    if (kind_ && *kind_ != k)
      throw InputError(fmt::format(
          "{}: this filter was fed {} records so far (feed_imu takes rates, feed_imu_increment "
          "increments; kind= of feed_imu_array): one filter takes one kind",
          where, *kind_ == ImuSample::Kind::kRate ? "rate" : "increment"));
  }

  void set_start(double t_s) { start_t_s_ = t_s; }
  std::optional<double> start_t_s() const { return start_t_s_; }
  std::optional<double> last_imu_t_s() const { return last_imu_t_; }
  const pipeline::LiveRun& run() const { return run_; }
  /// The filter, once started; else an InputError naming `what`.
  const filter::Filter& started_filter(const char* what) const {
    if (!run_.started())
      throw InputError(fmt::format(
          "{}: the filter has not started yet (Filter.started is False: it waits for the GNSS "
          "track to move fast enough for the alignment, align.min_speed_mps)",
          what));
    return run_.filter();
  }
  const std::string& source() const { return source_; }
  double fix_history_s() const { return fix_history_s_; }
  double imu_offset_s() const { return imu_offset_s_; }

 private:
  /// The model's rate is checked once the records have shown theirs (the median of the first 50
  /// intervals), as dkf stream checks it; a wrong rate refuses this record and every later one.
  void check_model_rate(double t_s) {
    if (last_imu_t_ && dts_.size() < 50) dts_.push_back(t_s - *last_imu_t_);
    if (dts_.size() < 50) return;
    check_rate_of(dts_);
    unchecked_model_.reset();
    dts_.clear();
  }
  void check_rate_of(std::vector<double> d) const {
    std::nth_element(d.begin(), d.begin() + 25, d.end());
    unchecked_model_->model->check_rate(1.0 / d[25], unchecked_model_->path, "the IMU input");
  }

  pipeline::LiveRun run_;
  std::string source_;
  double fix_history_s_;
  double imu_offset_s_;               ///< align.imu_time_offset_s, which LiveRun adds to IMU times
  std::optional<double> last_imu_t_;  ///< the last record as given (before the clock offset)
  std::optional<double> last_fix_t_;
  std::optional<double> start_t_s_;  ///< an aligned data set's start (from_dataset)
  std::optional<ImuSample::Kind> kind_;
  std::optional<MotionPlugin> unchecked_model_;
  std::vector<double> dts_;
  bool finished_ = false;
};

}  // namespace dkf::python
