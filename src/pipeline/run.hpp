#pragma once
// The pipeline's one engine, a streaming pass that every consumer runs (`dkf ekf`, `dkf run`, the
// deep filter's training and study, `dkf motion tune`, pipeline::run_in_memory, Python): the
// records pulled from an io::RecordSource through the preparation stage
// (pipeline/prepare/preparation.hpp) into the filter; each epoch's error against the reference
// computed as it closes and handed, with the epoch, to an output (the results writer) and then
// forgotten; the summary statistics kept as running sums; the outage study's branches copies of the
// filter taken at each outage's start and fed the same records alongside the main run until their
// window ends. Memory: the filters (the main run, the study's GNSS-throughout run and the branches
// whose windows are open), the few records around the current time, the study's error curves (with
// an OutageOutput, only the open branches') and the odometry metric's open segments
// (eval/odometry_stream.hpp) -- none of it grows with the drive's length (docs/results/memory.md).
//
// What the run must know before its first epoch (the screening's median interval for the gap
// substep, the data gaps and the reference's span for the study plan, the epoch count for the GIS
// track's thinning) comes from a planning pass over the time tags alone (scan_source).
#include <functional>

#include "io/formats/record_source.hpp"
#include "pipeline/job.hpp"
#include "pipeline/options.hpp"
#include "pipeline/prepare/preparation.hpp"

namespace dkf::pipeline {

/// What the planning pass finds.
struct SourcePlan {
  filter::TimeReport time_report;                  ///< the screening of the whole IMU stream
  std::size_t imu_records = 0;                     ///< as read
  double first_imu_t_s = 0.0, last_imu_t_s = 0.0;  ///< the first and last as read
  std::size_t gnss_fixes = 0;                      ///< as read (before the per-fix stage)
  std::size_t epochs = 0;                          ///< the prepared records (filter epochs)
  double first_epoch_t_s = 0.0, last_epoch_t_s = 0.0;
  double median_epoch_dt_s = 0.0;
  std::size_t reference_states = 0;
  double reference_first_t_s = 0.0, reference_last_t_s = 0.0;
  double reference_median_dt_s = 0.0;
};

/// The planning pass: reads src to its end (a times-only source is enough).
SourcePlan scan_source(io::RecordSource& src, const Options& opt);

/// The preparation stage's options for a run of src: opt.prepare, with the filter's gap limit and
/// the alignment's start (info.initial).
PreparationOptions preparation_options(const io::SourceInfo& info, const Options& opt);

/// Each closed epoch of the main run with its error against the reference (err.valid false where
/// the reference does not cover it); both are valid only during the call.
using EpochOutput = std::function<void(const filter::EpochRecord&, const EpochError&)>;

/// Each outage of the study as its branch closes: its index in the study's windows (ordered by
/// start; the branches close in the order of their ends), and its result (null: no epoch of the
/// window had a reference). Called on the study's thread, one call at a time, and for the branches
/// still open at the end of the data on the caller's, after the study's thread has finished.
using OutageOutput = std::function<void(std::size_t window, const eval::OutageResult* result)>;

/// The run: src (opened afresh, not the planning pass's) is read once. The JobResult holds the
/// totals; its records and errors stay empty (out sees each epoch). gnss_stage: applied to every
/// fix before the filter (pipeline/prepare/preparation.hpp), e.g. simulated GNSS faults.
/// outage_out: sees each studied outage's error curve as it closes, and JobResult::study then keeps
/// only each outage's end errors and RMS (its curves empty), so that the curves of all outages are
/// never held at once.
JobResult run(io::RecordSource& src, const SourcePlan& sp, const Options& opt,
              const eval::StudyPlan& plan, const EpochOutput& out,
              const StepFactory& make_step = {}, const MotionFactory& make_motion = {},
              const GnssFixStage& gnss_stage = {}, const OutageOutput& outage_out = {});

}  // namespace dkf::pipeline
