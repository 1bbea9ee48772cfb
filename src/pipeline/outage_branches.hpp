#pragma once
// The outage study's engine: one run with GNSS throughout (a copy of the main run, taken where the
// main run first hides a fix), branched at the start of every outage; each branch is fed the same
// records without GNSS to its outage's end and compared with the reference there. Each outage is
// thereby evaluated exactly as in a run that has only that outage, at the cost of one run plus the
// outage spans. The branches run on a second thread beside the main run (StudyThread).
#include <list>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "eval/outage_study.hpp"
#include "eval/reference_track.hpp"
#include "eval/statistics.hpp"
#include "filter/filter.hpp"
#include "pipeline/batch_thread.hpp"
#include "pipeline/run.hpp"

namespace dkf::pipeline {

/// One outage of the study: a copy of the GNSS-throughout run taken at the outage's start, fed the
/// same records to its end.
struct Branch {
  filter::Filter filter;
  std::size_t slot = 0;
  eval::OutageResult result;
  std::optional<NavState> last_ref;
  NavState last_est;
};

inline std::optional<eval::OutageResult> close_branch(Branch& b) {
  if (!b.last_ref) return std::nullopt;
  const Eigen::Vector3d e = eval::position_error_ned(b.last_est, *b.last_ref);
  b.result.horiz_end_m = e.head<2>().norm();
  b.result.err3d_end_m = e.norm();
  b.result.rmse_horiz_m = eval::rms(b.result.horiz_m);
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
  /// on_close (may be empty): sees each outage as its branch closes (pipeline::OutageOutput);
  /// its curve is then dropped from the results.
  explicit StudyRun(std::vector<filter::Outage> windows, OutageOutput on_close = {})
      : windows_(std::move(windows)), results_(windows_.size()), on_close_(std::move(on_close)) {}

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
      close(*it);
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
        const Eigen::Vector3d pe = eval::position_error_ned(br.nav, *e.ref);
        b.result.t_since_start_s.push_back(br.t_s - b.result.window.start_s);
        b.result.horiz_m.push_back(pe.head<2>().norm());
        b.last_ref = e.ref;
        b.last_est = br.nav;
      }
    }
  }

  /// The results in the windows' order (those with a reference epoch).
  std::vector<eval::OutageResult> finish() {
    for (Branch& b : branches_) close(b);
    branches_.clear();
    std::vector<eval::OutageResult> out;
    for (auto& r : results_)
      if (r) out.push_back(std::move(*r));
    return out;
  }

 private:
  void close(Branch& b) {
    std::optional<eval::OutageResult>& r = results_[b.slot];
    r = close_branch(b);
    if (!on_close_) return;
    on_close_(b.slot, r ? &*r : nullptr);
    if (r) {
      std::vector<double>().swap(r->t_since_start_s);
      std::vector<double>().swap(r->horiz_m);
    }
  }

  void start_branch(filter::Filter f, std::size_t slot) {
    filter::OutageSchedule sched;
    sched.list = {windows_[slot]};
    f.set_outages(sched);
    // A branch is scored on its position only and closes before GNSS returns.
    f.navigate_without_covariance();
    Branch b{std::move(f), slot, {}, std::nullopt, {}};
    b.result.window = windows_[slot];
    branches_.push_back(std::move(b));
    next_ = slot + 1;
  }

  std::vector<filter::Outage> windows_;
  std::vector<std::optional<eval::OutageResult>> results_;
  std::optional<filter::Filter> base_;
  std::list<Branch> branches_;  // no moves of a filter once branched
  std::size_t next_ = 0;
  OutageOutput on_close_;
};

/// The study on a second thread: the main run hands it its epochs in batches through a bounded
/// queue (memory: kMaxBatches + 2 batches of kBatch epochs at most, about 240 bytes each), so on
/// two cores the study's filters run beside the main run, reading and writing instead of after
/// them. The results do not depend on the thread: each filter sees the same records in the same
/// order.
class StudyThread {
 public:
  explicit StudyThread(StudyRun& run)
      : thread_([&run](StudyEpoch& e) { run.epoch(e); }, kBatch, kMaxBatches) {}
  void push(StudyEpoch&& e) { thread_.push(std::move(e)); }
  /// Waits for the study's last epoch; rethrows what the study threw.
  void finish() { thread_.finish(); }

 private:
  // The study's work comes in bursts (inside an outage window several branches run per epoch,
  // between windows none), and a full queue holds the main run back. Measured on drive 0034 at
  // 100 Hz (kitti_0034_100hz.yaml, 15 interleaved runs, load about 1): 16 or 64 batches instead of
  // 4 gained 0.01-0.02 s of the 0.28 s run, and raised the peak RSS from 10.6-11.1 MB to
  // 11.8-18.5 MB (16) and 11.4-19.3 MB (64): the epochs queued while the main run runs ahead, and
  // what each thread's malloc arena keeps. Not worth it against the 20 MB bound. Batches of 64
  // instead of 256 (issue 23's 6 MB goal): the queue's 0.44 MB down to 0.11 MB
  // (docs/results/memory.md).
  static constexpr std::size_t kBatch = 64, kMaxBatches = 4;
  BatchThread<StudyEpoch> thread_;
};

}  // namespace dkf::pipeline
