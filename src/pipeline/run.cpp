#include "pipeline/run.hpp"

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
#include "pipeline/outage_branches.hpp"

namespace dkf::pipeline {

namespace {

/// Counts the IMU records as read on their way into the preparation stage.
class CountingSource final : public io::RecordSource {
 public:
  explicit CountingSource(io::RecordSource& src) : src_(src) {}
  const io::SourceInfo& info() const override { return src_.info(); }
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
  io::RecordSource& src_;
};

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

}  // namespace

PreparationOptions preparation_options(const io::SourceInfo& info, const Options& opt) {
  PreparationOptions p = opt.prepare;
  p.max_imu_gap_s = opt.filter.max_imu_gap_s;
  if (info.initial) p.start_t_s = info.initial->t_s;
  return p;
}

SourcePlan scan_source(io::RecordSource& raw, const pipeline::Options& opt) {
  SourcePlan sp;
  CountingSource src(raw);
  RecordPreparation prep(src, preparation_options(src.info(), opt));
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

JobResult run(io::RecordSource& src, const SourcePlan& sp, const Options& opt,
              const eval::StudyPlan& plan, const EpochOutput& out, const StepFactory& make_step,
              const MotionFactory& make_motion, const GnssFixStage& gnss_stage,
              const OutageOutput& outage_out) {
  JobResult res;
  res.time_report = sp.time_report;
  const io::SourceInfo& info = src.info();
  PreparationOptions po = preparation_options(info, opt);
  po.gnss_stage = gnss_stage;
  RecordPreparation prep(src, po);

  // ReferenceTrack's default hole: 0.25 s, or 1.5 median intervals of a slower reference.
  const double ref_hole_s =
      sp.reference_states > 1 ? std::max(0.25, 1.5 * sp.reference_median_dt_s) : 0.25;
  eval::ReferenceWindow ref([&prep](NavState& s) { return prep.next_reference(s); }, ref_hole_s);
  std::optional<eval::OdometryStream> odometry;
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
  filter::FilterOptions fo = opt.filter;
  fo.ekf.initial_bias = info.initial_bias;
  if (sp.time_report.median_dt_s > 0.0) fo.gap_substep_s = sp.time_report.median_dt_s;
  filter::Filter main(initial, fo);
  if (make_step) main.set_modelling_step(make_step());
  if (make_motion) main.set_motion_source(make_motion());

  // The outage study: its own run with GNSS throughout, branched at each outage's start. Until
  // the main run hides its first fix the two are the same filter, so that run starts only then, as
  // a copy of the main one (before it, branches are copies of the main run).
  const bool study_on = plan.enabled && sp.reference_states > 0 && !opt.imu_only;
  std::vector<filter::Outage> study_windows;
  if (study_on && !plan.windows.empty()) {
    study_windows = plan.windows;
  } else if (study_on) {
    const double t_ref_end = sp.reference_last_t_s - 1.0;
    const double t_end = plan.last_end_s > 0.0 ? std::min(plan.last_end_s, t_ref_end) : t_ref_end;
    study_windows = eval::plan_outages(plan.lengths_s, plan.per_length, plan.first_start_s, t_end,
                                       sp.time_report);
  }
  std::sort(study_windows.begin(), study_windows.end(),
            [](const filter::Outage& a, const filter::Outage& b) { return a.start_s < b.start_s; });
  bool base_is_main = study_on && !study_windows.empty();
  std::size_t next_window = 0;  // the next window to branch while the study's run is the main run
  std::optional<StudyRun> study_run;
  std::optional<StudyThread> study_thread;
  if (base_is_main) {
    study_run.emplace(study_windows, outage_out);
    study_thread.emplace(*study_run);
  }

  const auto windows = opt.filter.outages.windows(sp.last_epoch_t_s);
  std::vector<eval::RunningRms> win_h(windows.size());
  std::vector<EpochError> win_last(windows.size());
  eval::RunningRms hz, d3;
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
      if (base_is_main && opt.filter.outages.in_outage(fix.t_s)) {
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
      e.pos_ned_m = eval::position_error_ned(rec.nav, *rs);
      // What the reference does not hold is not an error of zero: NaN in the reports.
      e.vel_ned_mps = info.reference_has_velocity ? Eigen::Vector3d(rec.nav.v_n - rs->v_n)
                                                  : Vector3d::Constant(kNan);
      e.att_rad = info.reference_has_attitude ? eval::attitude_error(rec.nav, *rs)
                                              : Vector3d::Constant(kNan);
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
  if (opt.filter.record_smoother_nodes) res.smoother_nodes = main.smoother_nodes();
  res.rmse_horiz_with_gnss_m = hz.value();
  res.rmse_3d_with_gnss_m = d3.value();
  for (std::size_t w = 0; w < windows.size(); ++w) {
    if (win_h[w].n == 0) continue;
    res.configured_outages.push_back({windows[w], win_last[w].pos_ned_m.head<2>().norm(),
                                      win_last[w].pos_ned_m.norm(), win_h[w].value()});
  }
  if (study_on) res.study_summary = eval::summarize_outages(res.study);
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

}  // namespace dkf::pipeline
