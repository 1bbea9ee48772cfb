#pragma once
// The pipeline driven by pushes, for a live system (`dkf stream`, Python's push API): records in as
// they arrive, each closed epoch out at once. The same stages as pipeline::run: the IMU records in
// the vehicle frame (a given mounting and clock offset), the preparation stage (time screening,
// gyro lag, interpolated records), the start from an initial state or from an alignment on the GNSS
// track, the filter with its plug-ins, and late fixes applied at their own time (ReplayFilter).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/options.hpp"
#include "pipeline/prepare/track_aligner.hpp"
#include "pipeline/prepare/whole_dataset.hpp"
#include "pipeline/replay_filter.hpp"

namespace dkf::pipeline {

struct LiveOptions {
  /// Late fixes (pipeline/replay_filter.hpp).
  ReplayOptions replay;
  /// While waiting for the track to move: at most this much of the records kept for the
  /// alignment, s.
  double align_buffer_s = 600.0;
};

class LiveRun {
 public:
  using Output = std::function<void(const filter::EpochRecord&)>;
  /// align: the configuration's align: section; a mounting or clock offset to be estimated needs
  /// the whole data set and is refused (InputError naming the key).
  LiveRun(const Options& opt, const pipeline::PrepareOptions& align, const LiveOptions& live,
          Output out, MotionFactory make_motion = {}, StepFactory make_step = {});

  /// Starts the filter at this state (an init record) instead of aligning on the track; only
  /// before the first IMU record. bias: the initial bias estimates (Python's push API takes them).
  void start_at(const NavState& initial, const ImuBias& bias = {});
  void push_imu(const ImuSample& raw);
  void push_gnss(const GnssFix& fix);
  /// The end of the input: the records the preparation still holds are processed. Throws
  /// InputError when the filter never started (no init record and no alignment).
  void finish();

  bool started() const { return filter_.has_value(); }
  /// Valid once started.
  const filter::Filter& filter() const { return filter_->filter(); }
  const ReplayFilter& replay() const { return *filter_; }
  /// What the start was (an init record, or the alignment found), for the user.
  const std::string& start_note() const { return start_note_; }
  const filter::TimeReport& time_report() const { return prep_.report(); }

 private:
  void drain();
  void start(const NavState& initial, const ImuBias& bias, double t_first_s);
  void feed_epoch(const ImuSample& s);

  Options opt_;
  LiveOptions live_;
  Output out_;
  MotionFactory make_motion_;
  StepFactory make_step_;
  Eigen::Matrix3d C_bv_ = Eigen::Matrix3d::Identity();
  double imu_offset_s_ = 0.0;
  ImuPreparation prep_;
  std::optional<TrackAligner> aligner_;
  std::optional<ReplayFilter> filter_;
  /// Before the start: the prepared records and the fixes, waiting.
  std::vector<ImuSample> waiting_imu_;
  std::vector<GnssFix> waiting_fixes_;
  bool any_imu_ = false;
  std::string start_note_;
};

}  // namespace dkf::pipeline
