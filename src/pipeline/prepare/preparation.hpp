#pragma once
// The one preparation stage between the records as read and Filter::feed, streamed: the IMU
// records time-screened (backward and duplicate tags dropped, gaps reported, optionally the
// interpolated runs of a resampler dropped: filter/time_screen.hpp), the gyro re-timed by its lag
// (pipeline/prepare/time_alignment.hpp), the records before an alignment's start trimmed; the GNSS
// fixes through the per-fix stage (where simulated GNSS faults are applied). Memory: the screener's
// few held records and the records within one gyro lag.
#include <deque>
#include <functional>
#include <optional>

#include "filter/time_screen.hpp"
#include "io/formats/record_source.hpp"

namespace dkf::pipeline {

/// Applied to every GNSS fix in time order before the filter sees it; false drops the fix. A pure
/// per-fix function (fault injection, quality screening).
using GnssFixStage = std::function<bool(GnssFix&)>;

struct PreparationOptions {
  double max_imu_gap_s = 0.25;
  /// Drop runs of collinear records (pipeline::Options::drop_interpolated_imu): 4 or more.
  bool drop_interpolated_imu = false;
  double gyro_lag_s = 0.0;
  /// Records before this time are not used (an alignment's start).
  std::optional<double> start_t_s;
  GnssFixStage gnss_stage;
};

/// The IMU half of the stage, driven by pushes (what a live stream needs): records in as they come,
/// prepared records out as soon as they are decided (the screener holds a few; the gyro lag holds
/// the records within one lag).
class ImuPreparation {
 public:
  explicit ImuPreparation(const PreparationOptions& opt);
  void push(const ImuSample& raw);
  /// No more records: the ones still held are decided.
  void finish();
  /// The next prepared record (strictly increasing in time); false when none is decided yet (or,
  /// after finish(), none is left).
  bool pop(ImuSample& out);
  /// The screening's report: complete after finish() and the last pop.
  const filter::TimeReport& report() const { return screener_.report(); }

 private:
  bool pop_lagged(ImuSample& out);

  PreparationOptions opt_;
  filter::TimeScreener screener_;
  bool finished_ = false, trimmed_ = false;
  // Gyro lag: the screened records from the last one before the current target time on.
  std::deque<ImuSample> win_;
  std::size_t out_pos_ = 0;
  std::optional<double> first_t_;
};

/// The stage pulling from a source (a file reader or an in-memory data set).
class RecordPreparation {
 public:
  /// src must outlive this.
  RecordPreparation(io::RecordSource& src, const PreparationOptions& opt);
  /// The next prepared IMU record (strictly increasing in time); false after the last.
  bool next_imu(ImuSample& out);
  /// The next GNSS fix that passes the per-fix stage; false after the last.
  bool next_gnss(GnssFix& out);
  bool next_reference(NavState& out) { return src_.next_reference(out); }
  /// The screening's report: complete once next_imu has returned false.
  const filter::TimeReport& report() const { return imu_.report(); }

 private:
  io::RecordSource& src_;
  GnssFixStage gnss_stage_;
  ImuPreparation imu_;
  bool src_done_ = false;
};

}  // namespace dkf::pipeline
