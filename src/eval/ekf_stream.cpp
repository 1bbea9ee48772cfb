#include "eval/ekf_stream.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <limits>
#include <list>
#include <memory>
#include <mutex>
#include <thread>

#include "common/error.hpp"
#include "common/exact_median.hpp"
#include "eval/odometry_stream.hpp"
#include "eval/reference_window.hpp"
#include "eval/statistics.hpp"

namespace dkf::eval {

namespace {

/// Counts the IMU records as read on their way into the preparation stage.
class CountingSource final : public RecordSource {
 public:
  explicit CountingSource(RecordSource& src) : src_(src) {}
  const SourceInfo& info() const override { return src_.info(); }
  bool next_imu(ImuSample& out) override {
    if (!src_.next_imu(out)) return false;
    if (n_ == 0) first_t_ = out.t_s;
    last_t_ = out.t_s;
    ++n_;
    return true;
  }
  bool next_gnss(GnssFix& out) override { return src_.next_gnss(out); }
  bool next_reference(NavState& out) override { return src_.next_reference(out); }
  std::size_t n_ = 0;
  double first_t_ = 0.0, last_t_ = 0.0;

 private:
  RecordSource& src_;
};

PreparationOptions preparation(const SourceInfo& info, const filter::RunOptions& opt) {
  PreparationOptions p;
  p.max_imu_gap_s = opt.max_imu_gap_s;
  p.drop_interpolated_imu = opt.drop_interpolated_imu;
  p.gyro_lag_s = opt.gyro_lag_s;
  if (info.initial) p.start_t_s = info.initial->t_s;
  return p;
}

/// The GNSS fixes in time order, read as far as the filter needs them.
class FixQueue {
 public:
  explicit FixQueue(RecordPreparation& prep) : prep_(prep) {}
  /// The next fix at or before t_s (+1e-9, the runner's rule), if any; consumed.
  bool next_due(double t_s, GnssFix& out) {
    if (!peeked_ && !done_) {
      if (prep_.next_gnss(next_))
        peeked_ = true;
      else
        done_ = true;
    }
    if (!peeked_ || next_.t_s > t_s + filter::kFixTimeSlack_s) return false;
    out = next_;
    peeked_ = false;
    return true;
  }

 private:
  RecordPreparation& prep_;
  GnssFix next_;
  bool peeked_ = false, done_ = false;
};

/// One outage of the study: a copy of the GNSS-throughout run taken at the outage's start, fed the
/// same records to its end.
struct Branch {
  filter::Filter filter;
  std::size_t slot = 0;
  OutageResult result;
  std::optional<NavState> last_ref;
  NavState last_est;
};

std::optional<OutageResult> close_branch(Branch& b) {
  if (!b.last_ref) return std::nullopt;
  const Eigen::Vector3d e = position_error_ned(b.last_est, *b.last_ref);
  b.result.horiz_end_m = e.head<2>().norm();
  b.result.err3d_end_m = e.norm();
  b.result.rmse_horiz_m = rms(b.result.horiz_m);
  return std::move(b.result);
}

/// What the study needs of one epoch of the main run: the record, the fixes fed before it, its
/// reference state, and the copies of the main run taken there (the branches that start while the
/// study's run is still the main run; the study's run itself where the main run hides its first
/// fix, taken after base_after_fixes of the epoch's fixes).
struct StudyEpoch {
  ImuSample s;
  std::vector<GnssFix> fixes;
  std::optional<NavState> ref;
  std::vector<std::pair<std::size_t, std::unique_ptr<filter::Filter>>> branches_from_main;
  std::unique_ptr<filter::Filter> base_start;
  std::size_t base_after_fixes = 0;
};

/// The study's run with GNSS throughout and its branches, epoch by epoch, in the order the single
/// loop of the main run used to feed them.
class StudyRun {
 public:
  explicit StudyRun(std::vector<filter::Outage> windows)
      : windows_(std::move(windows)), results_(windows_.size()) {}

  void epoch(StudyEpoch& e) {
    for (auto& [slot, f] : e.branches_from_main) start_branch(std::move(*f), slot);
    // Branches start before the record at or after their outage's start, and end before the
    // first record the returning fix could be applied at (filter::Outage::scores_epoch).
    while (base_ && next_ < windows_.size() && e.s.t_s >= windows_[next_].start_s)
      start_branch(filter::Filter(*base_), next_);
    if (next_ >= windows_.size()) base_.reset();  // every branch taken
    for (auto it = branches_.begin(); it != branches_.end();) {
      if (e.s.t_s < it->result.window.end_s() - filter::kFixTimeSlack_s) {
        ++it;
        continue;
      }
      results_[it->slot] = close_branch(*it);
      it = branches_.erase(it);
    }
    for (std::size_t k = 0; k < e.fixes.size(); ++k) {
      if (e.base_start && k == e.base_after_fixes) {
        base_.emplace(std::move(*e.base_start));
        base_->set_outages(filter::OutageSchedule{});
      }
      if (base_) base_->feed(e.fixes[k]);
      for (Branch& b : branches_) b.filter.feed(e.fixes[k]);
    }
    if (base_) base_->feed(e.s);
    for (Branch& b : branches_) {
      const filter::EpochRecord& br = b.filter.feed(e.s);
      // The same epoch as the main run's: its reference state.
      if (e.ref) {
        const Eigen::Vector3d pe = position_error_ned(br.nav, *e.ref);
        b.result.t_since_start_s.push_back(br.t_s - b.result.window.start_s);
        b.result.horiz_m.push_back(pe.head<2>().norm());
        b.last_ref = e.ref;
        b.last_est = br.nav;
      }
    }
  }

  /// The results in the windows' order (those with a reference epoch).
  std::vector<OutageResult> finish() {
    for (Branch& b : branches_) results_[b.slot] = close_branch(b);
    branches_.clear();
    std::vector<OutageResult> out;
    for (auto& r : results_)
      if (r) out.push_back(std::move(*r));
    return out;
  }

 private:
  void start_branch(filter::Filter f, std::size_t slot) {
    filter::OutageSchedule sched;
    sched.list = {windows_[slot]};
    f.set_outages(sched);
    Branch b{std::move(f), slot, {}, std::nullopt, {}};
    b.result.window = windows_[slot];
    branches_.push_back(std::move(b));
    next_ = slot + 1;
  }

  std::vector<filter::Outage> windows_;
  std::vector<std::optional<OutageResult>> results_;
  std::optional<filter::Filter> base_;
  std::list<Branch> branches_;  // no moves of a filter once branched
  std::size_t next_ = 0;
};

/// The study on a second thread: the main run hands it its epochs in batches through a bounded
/// queue (memory: kMaxBatches + 2 batches of kBatch epochs at most, about 240 bytes each), so on
/// two cores the study's filters run beside the main run, reading and writing instead of after
/// them. The results do not depend on the thread: each filter sees the same records in the same
/// order.
class StudyThread {
 public:
  explicit StudyThread(StudyRun& run) : run_(run), thread_([this] { loop(); }) {
    batch_.reserve(kBatch);
  }
  StudyThread(const StudyThread&) = delete;
  StudyThread& operator=(const StudyThread&) = delete;
  /// Without finish() (the main run threw): stops the thread, dropping what it had not done.
  ~StudyThread() {
    if (!thread_.joinable()) return;
    {
      std::lock_guard<std::mutex> l(m_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }

  void push(StudyEpoch&& e) {
    batch_.push_back(std::move(e));
    if (batch_.size() >= kBatch) flush();
  }
  /// Waits for the study's last epoch; rethrows what the study threw.
  void finish() {
    flush();
    {
      std::lock_guard<std::mutex> l(m_);
      done_ = true;
    }
    cv_.notify_all();
    thread_.join();
    if (error_) std::rethrow_exception(error_);
  }

 private:
  // The study's work comes in bursts (inside an outage window several branches run per epoch,
  // between windows none), and a full queue holds the main run back. Measured on drive 0034 at
  // 100 Hz (kitti_0034_100hz.yaml, 15 interleaved runs, load about 1): 16 or 64 batches instead of
  // 4 gained 0.01-0.02 s of the 0.28 s run, and raised the peak RSS from 10.6-11.1 MB to
  // 11.8-18.5 MB (16) and 11.4-19.3 MB (64): the epochs queued while the main run runs ahead, and
  // what each thread's malloc arena keeps. Not worth it against the 20 MB bound.
  static constexpr std::size_t kBatch = 256, kMaxBatches = 4;

  void flush() {
    if (batch_.empty()) return;
    std::unique_lock<std::mutex> l(m_);
    cv_.wait(l, [&] { return queue_.size() < kMaxBatches || failed_; });
    if (failed_) {
      l.unlock();
      thread_.join();
      std::rethrow_exception(error_);
    }
    queue_.push_back(std::move(batch_));
    l.unlock();
    cv_.notify_all();
    batch_ = std::vector<StudyEpoch>();
    batch_.reserve(kBatch);
  }

  void loop() {
    try {
      for (;;) {
        std::vector<StudyEpoch> b;
        {
          std::unique_lock<std::mutex> l(m_);
          cv_.wait(l, [&] { return !queue_.empty() || done_ || stop_; });
          if (stop_ || queue_.empty()) return;
          b = std::move(queue_.front());
          queue_.pop_front();
        }
        cv_.notify_all();
        for (StudyEpoch& e : b) run_.epoch(e);
      }
    } catch (...) {
      {
        std::lock_guard<std::mutex> l(m_);
        error_ = std::current_exception();
        failed_ = true;
      }
      cv_.notify_all();
    }
  }

  StudyRun& run_;
  std::vector<StudyEpoch> batch_;
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<std::vector<StudyEpoch>> queue_;
  bool done_ = false, stop_ = false, failed_ = false;
  std::exception_ptr error_;
  std::thread thread_;  // last: started after everything it uses
};

}  // namespace

SourcePlan scan_source(RecordSource& raw, const filter::RunOptions& opt) {
  SourcePlan sp;
  CountingSource src(raw);
  RecordPreparation prep(src, preparation(src.info(), opt));
  ExactMedian epoch_dt, ref_dt;
  std::optional<double> last_ref_t;
  // The three streams in time order, so that a source demultiplexing one file holds few records.
  GnssFix fix;
  NavState ref;
  bool fix_pending = false, ref_pending = false, fixes_done = false, refs_done = false;
  auto take_fixes = [&](double t_s) {
    while (!fixes_done) {
      if (!fix_pending) {
        if (!raw.next_gnss(fix)) {
          fixes_done = true;
          break;
        }
        fix_pending = true;
      }
      if (fix.t_s > t_s) break;
      ++sp.gnss_fixes;
      fix_pending = false;
    }
  };
  auto take_refs = [&](double t_s) {
    while (!refs_done) {
      if (!ref_pending) {
        if (!prep.next_reference(ref)) {
          refs_done = true;
          break;
        }
        ref_pending = true;
      }
      if (ref.t_s > t_s) break;
      if (last_ref_t) ref_dt.add(ref.t_s - *last_ref_t);
      if (sp.reference_states == 0) sp.reference_first_t_s = ref.t_s;
      sp.reference_last_t_s = ref.t_s;
      last_ref_t = ref.t_s;
      ++sp.reference_states;
      ref_pending = false;
    }
  };
  ImuSample s;
  while (prep.next_imu(s)) {
    if (sp.epochs == 0)
      sp.first_epoch_t_s = s.t_s;
    else
      epoch_dt.add(s.t_s - sp.last_epoch_t_s);
    sp.last_epoch_t_s = s.t_s;
    ++sp.epochs;
    take_fixes(src.last_t_);
    take_refs(src.last_t_);
  }
  constexpr double kEnd = std::numeric_limits<double>::infinity();
  take_fixes(kEnd);
  take_refs(kEnd);
  sp.time_report = prep.report();
  sp.imu_records = src.n_;
  sp.first_imu_t_s = src.first_t_;
  sp.last_imu_t_s = src.last_t_;
  sp.median_epoch_dt_s = epoch_dt.value();
  sp.reference_median_dt_s = ref_dt.value();
  return sp;
}

JobResult run_ekf_stream(RecordSource& src, const SourcePlan& sp, const filter::RunOptions& opt,
                         const StudyPlan& plan, const EpochOutput& out,
                         const std::function<std::unique_ptr<filter::ModellingStep>()>& make_step,
                         const std::function<std::unique_ptr<filter::MotionSource>()>& make_motion,
                         const GnssFixStage& gnss_stage) {
  JobResult res;
  res.time_report = sp.time_report;
  const SourceInfo& info = src.info();
  PreparationOptions po = preparation(info, opt);
  po.gnss_stage = gnss_stage;
  RecordPreparation prep(src, po);

  // ReferenceTrack's default hole: 0.25 s, or 1.5 median intervals of a slower reference.
  const double ref_hole_s =
      sp.reference_states > 1 ? std::max(0.25, 1.5 * sp.reference_median_dt_s) : 0.25;
  ReferenceWindow ref([&prep](NavState& s) { return prep.next_reference(s); }, ref_hole_s);
  std::optional<OdometryStream> odometry;
  if (info.reference_has_attitude && sp.reference_states > 1) {
    odometry.emplace(sp.reference_median_dt_s, sp.reference_states,
                     std::max(0.25, 1.5 * sp.median_epoch_dt_s));
    ref.set_observer([&odometry](const NavState& s) { odometry->add_reference(s); });
  }

  ImuSample s;
  if (!prep.next_imu(s)) throw InputError("the data set has fewer than two IMU records");
  NavState initial;
  if (info.initial) {
    initial = *info.initial;
  } else {
    if (!info.reference_has_attitude)
      throw InputError(info.name +
                       ": the reference has no attitude to start the filter from: align on the "
                       "GNSS track (align.mode: track)");
    if (sp.reference_states == 0)
      throw InputError(info.name + ": no reference solution to initialise the filter from");
    const auto r0 = ref.at(s.t_s);
    if (!r0) throw InputError(info.name + ": the reference does not cover the first IMU record");
    initial = *r0;
  }
  if (sp.epochs < 2) throw InputError("the data set has fewer than two IMU records");
  filter::RunOptions o = opt;
  o.ekf.initial_bias = info.initial_bias;
  if (sp.time_report.median_dt_s > 0.0) o.gap_substep_s = sp.time_report.median_dt_s;
  filter::Filter main(initial, o);
  if (make_step) main.set_modelling_step(make_step());
  if (make_motion) main.set_motion_source(make_motion());

  // The outage study: its own run with GNSS throughout, branched at each outage's start. Until
  // the main run hides its first fix the two are the same filter, so that run starts only then, as
  // a copy of the main one (before it, branches are copies of the main run).
  const bool study_on = plan.enabled && sp.reference_states > 0 && !opt.imu_only;
  std::vector<filter::Outage> study_windows;
  if (study_on) {
    const double t_ref_end = sp.reference_last_t_s - 1.0;
    const double t_end = plan.last_end_s > 0.0 ? std::min(plan.last_end_s, t_ref_end) : t_ref_end;
    study_windows =
        plan_outages(plan.lengths_s, plan.per_length, plan.first_start_s, t_end, sp.time_report);
    std::sort(
        study_windows.begin(), study_windows.end(),
        [](const filter::Outage& a, const filter::Outage& b) { return a.start_s < b.start_s; });
  }
  bool base_is_main = study_on && !study_windows.empty();
  std::size_t next_window = 0;  // the next window to branch while the study's run is the main run
  std::optional<StudyRun> study_run;
  std::optional<StudyThread> study_thread;
  if (base_is_main) {
    study_run.emplace(study_windows);
    study_thread.emplace(*study_run);
  }

  const auto windows = opt.outages.windows(sp.last_epoch_t_s);
  std::vector<RunningRms> win_h(windows.size());
  std::vector<EpochError> win_last(windows.size());
  RunningRms hz, d3;
  FixQueue fixes(prep);
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  std::chrono::steady_clock::duration filter_time{};

  do {
    StudyEpoch se;
    if (study_thread) {
      se.s = s;
      while (base_is_main && next_window < study_windows.size() &&
             s.t_s >= study_windows[next_window].start_s) {
        se.branches_from_main.emplace_back(next_window, std::make_unique<filter::Filter>(main));
        ++next_window;
      }
      if (next_window >= study_windows.size()) base_is_main = false;  // every branch taken
    }

    GnssFix fix;
    while (fixes.next_due(s.t_s, fix)) {
      if (opt.imu_only) continue;  // read (the streams advance together) but not used
      if (base_is_main && opt.outages.in_outage(fix.t_s)) {
        // The main run hides this fix (when its epoch comes): the runs part here.
        se.base_start = std::make_unique<filter::Filter>(main);
        se.base_after_fixes = se.fixes.size();
        base_is_main = false;
      }
      main.feed(fix);
      if (study_thread) se.fixes.push_back(fix);
    }

    const auto t0 = std::chrono::steady_clock::now();
    const filter::EpochRecord& rec = main.feed(s);
    filter_time += std::chrono::steady_clock::now() - t0;

    EpochError e;
    const std::optional<NavState> rs = ref.at(rec.t_s);
    if (rs) {
      e.valid = true;
      e.pos_ned_m = position_error_ned(rec.nav, *rs);
      // What the reference does not hold is not an error of zero: NaN in the reports.
      e.vel_ned_mps = info.reference_has_velocity ? Eigen::Vector3d(rec.nav.v_n - rs->v_n)
                                                  : Vector3d::Constant(kNan);
      e.att_rad =
          info.reference_has_attitude ? attitude_error(rec.nav, *rs) : Vector3d::Constant(kNan);
      bool in_window = false;
      for (std::size_t w = 0; w < windows.size(); ++w) {
        if (windows[w].scores_epoch(rec.t_s)) {
          in_window = true;
          win_h[w].add(e.pos_ned_m.head<2>().norm());
          win_last[w] = e;
        }
      }
      if (!in_window) {
        hz.add(e.pos_ned_m.head<2>().norm());
        d3.add(e.pos_ned_m.norm());
      }
    }
    if (out) out(rec, e);
    if (odometry) odometry->add_estimate(rec.nav);

    if (study_thread) {
      se.ref = rs;
      study_thread->push(std::move(se));
    }
  } while (prep.next_imu(s));

  if (study_thread) {
    study_thread->finish();
    res.study = study_run->finish();
  }
  res.run_seconds = std::chrono::duration<double>(filter_time).count();
  res.stats = main.stats();
  res.rmse_horiz_with_gnss_m = hz.value();
  res.rmse_3d_with_gnss_m = d3.value();
  for (std::size_t w = 0; w < windows.size(); ++w) {
    if (win_h[w].n == 0) continue;
    res.configured_outages.push_back({windows[w], win_last[w].pos_ned_m.head<2>().norm(),
                                      win_last[w].pos_ned_m.norm(), win_h[w].value()});
  }
  if (study_on) res.study_summary = summarize_outages(res.study);
  if (odometry) {
    ref.drain();
    try {
      res.odometry = odometry->finish();
    } catch (const std::exception&) {
      // A track too short or too sparse for the metric: the summary leaves it out.
    }
  }
  return res;
}

}  // namespace dkf::eval
