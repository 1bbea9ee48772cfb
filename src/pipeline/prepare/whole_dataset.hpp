#pragma once
// Preparing a data set whose IMU is not the vehicle's frame, whose clock is offset, or whose
// reference has no attitude (an RTK track): the steps of ins/alignment.hpp applied in order, with
// what each found recorded in Dataset::notes and in the report. The part of the preparation stage
// that needs every record (an estimate, or the IMU re-timed before the stream starts); the
// streamed part is preparation.hpp.
#include <optional>

#include "common/dataset.hpp"
#include "ins/alignment.hpp"

namespace dkf::pipeline {

struct PrepareOptions {
  enum class Mounting { kNone, kGiven, kEstimate };
  Mounting mounting = Mounting::kNone;
  Vector3d mounting_rpy_rad =
      Vector3d::Zero();  ///< kGiven: the IMU's roll, pitch, yaw in the vehicle
  bool estimate_time_offset = false;
  double imu_time_offset_s = 0.0;  ///< added to the IMU's tags when not estimated
  double max_time_offset_s = 0.5;
  /// Align on the GNSS track (ins::align_on_track): "auto" does it when the reference has no
  /// attitude.
  enum class Align { kAuto, kReference, kTrack };
  Align align = Align::kAuto;
  double min_speed_mps = 3.0;
  Vector3d lever_arm_b_m = Vector3d::Zero();  ///< for the alignment's position (filter.lever_arm_m)
};

struct PrepareReport {
  std::optional<ins::MountingEstimate> mounting;
  std::optional<ins::TimeOffsetEstimate> time_offset;
  std::optional<ins::Alignment> alignment;
  double applied_time_offset_s = 0.0;
};

/// Returns the prepared data set; nothing is done with the default options and a reference
/// with attitude.
Dataset prepare_dataset(Dataset ds, const PrepareOptions& opt, PrepareReport* report = nullptr);

/// Whether opt needs the data set whole before the run (a mounting, a clock offset, an alignment on
/// the track): the records cannot then be streamed from the files.
bool needs_whole_dataset(const PrepareOptions& opt);

}  // namespace dkf::pipeline
