#pragma once
// A data set as three record streams read on demand: the IMU records in file order (they may step
// back, repeat or pause: the preparation stage screens them), the GNSS fixes and the reference
// states in time order. The pipeline (pipeline/run.hpp) pulls from each as far as it needs, so a
// source that reads files in chunks keeps the run's memory independent of the drive's length.
//
// The interface lives with the formats, below the engine: the readers of this folder implement it
// (stream_sources.hpp; an in-memory Dataset: dataset_source.hpp) and the format registry hands
// out its openers (data_set.hpp), while the pipeline only consumes it. It needs nothing but the
// record types of common/, so the engine includes it without depending on any reader.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/imu_sample.hpp"
#include "common/nav_state.hpp"

namespace dkf::io {

/// What is known of a data set before its records are read (Dataset without the vectors).
struct SourceInfo {
  std::string name;
  bool reference_has_velocity = true;
  bool reference_has_attitude = true;
  /// Where the filter starts when the reference cannot say (an alignment); the IMU records before
  /// initial->t_s are not used.
  std::optional<NavState> initial;
  ImuBias initial_bias;
  std::vector<std::string> notes;
  double t0_source_s = 0.0;
};

class RecordSource {
 public:
  virtual ~RecordSource() = default;
  virtual const SourceInfo& info() const = 0;
  /// The next IMU record in file order; false after the last.
  virtual bool next_imu(ImuSample& out) = 0;
  /// The next GNSS fix (time order); false after the last.
  virtual bool next_gnss(GnssFix& out) = 0;
  /// The next reference state (time order); false after the last (or when there is none).
  virtual bool next_reference(NavState& out) = 0;
};

/// Opens a source; times_only: a planning pass (pipeline::scan_source) needs only the time tags,
/// and a source may leave every other field at its default to read faster.
using SourceOpener = std::function<std::unique_ptr<RecordSource>(bool times_only)>;

}  // namespace dkf::io
