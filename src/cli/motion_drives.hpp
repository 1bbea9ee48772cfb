#pragma once
// The drives `dkf motion train` and `dkf motion tune` read: "PATH", "PATH@T0:T1" (the records in
// [T0, T1) s of the data's time axis) or "@T0:T1" (a window of the configuration's own data, for a
// drive split in time). A reference solution (a results folder's solution.csv, e.g. a GNSS-aided
// run over the same data and configuration) may replace the data's reference where it has no
// attitude (an RTK track): the training targets and the dead-reckoning metric need attitude.
#include <string>

#include "app/config/config.hpp"
#include "common/dataset.hpp"

namespace dkf::cli {

struct MotionDrive {
  Dataset ds;
  std::string spec;  ///< as given, for messages and reports
};

/// Loads one drive; `option` names the command-line option in messages. Throws InputError for a
/// malformed window ("--train: '...': ..."), a window outside the data, or a bad reference file.
MotionDrive load_motion_drive(const app::RunConfig& cfg, const std::string& spec,
                              const std::string& reference_solution, const std::string& option);

}  // namespace dkf::cli
