#pragma once
// A navigation data set as the filters consume it, whatever file format it came from.
#include <optional>
#include <string>
#include <vector>

#include "common/imu_sample.hpp"
#include "common/nav_state.hpp"

namespace dkf {

struct Dataset {
  std::string name;                 ///< e.g. "2011_10_03_drive_0034 (10 Hz sync)"
  std::vector<ImuSample> imu;       ///< in file order (may hold gaps, duplicates, backward steps)
  std::vector<GnssFix> gnss;        ///< antenna fixes, in time order
  std::vector<NavState> reference;  ///< reference solution (truth), in time order; may be empty
  /// What the reference holds: an RTK track (RTKLIB .pos) has positions and perhaps velocities but
  /// no attitude; its NavState::q_bn / v_n are then identity / zero and must not be compared.
  bool reference_has_velocity = true;
  bool reference_has_attitude = true;
  /// Where the filter starts, when the reference cannot say (no attitude): set by an alignment
  /// (pipeline/prepare/whole_dataset.hpp); the IMU records before initial->t_s are then not used.
  std::optional<NavState> initial;
  ImuBias initial_bias;  ///< the filter's starting bias estimates (e.g. the gyro mean at rest)
  /// What was done to the data after reading (estimated mounting, time offset, alignment), one
  /// line each, for the terminal and the report.
  std::vector<std::string> notes;
  /// Time of the first record in the source's own clock (e.g. seconds of day); the t_s above start
  /// at 0.
  double t0_source_s = 0.0;
};

}  // namespace dkf
