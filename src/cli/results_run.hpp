#pragma once
// One filter run over a configuration's data into its results folder, as `dkf ekf` and `dkf run`
// do it: the records streamed from the files where the format allows (otherwise the data set is
// read whole and fed from memory), a planning pass over the time tags, each epoch written to the
// results folder as it closes, and the summary printed. The commands differ only in what they plug
// into the filter (a modelling step, a motion source) and how they name it.
#include <functional>
#include <memory>
#include <string>

#include "app/config/config.hpp"
#include "cli/motion_plugin.hpp"
#include "filter/modelling_step.hpp"
#include "pipeline/job.hpp"

namespace dkf::cli {

struct FolderRun {
  std::string command;      ///< e.g. "dkf ekf": the prefix of the lines printed
  std::string config_file;  ///< recorded in summary.json; empty: none (the defaults)
  std::string filter_name;  ///< summary.json's filter; empty: io::RunDescription's default
  /// The modelling step of every filter (the deep EKF's learned step); empty: none.
  std::function<std::unique_ptr<filter::ModellingStep>()> make_step;
  /// A motion source that replaces the configuration's fixed constraint (e.g. the fixed NHC in a
  /// motion model's vehicle frame), and its description for summary.json. The caller refuses it
  /// beside cfg.motion (with the option's name).
  MotionFactory motion_override;
  std::string motion_override_source;
};

/// Runs, writes cfg.output_dir and prints the summary; InputError for bad data or models.
pipeline::JobResult run_to_results_folder(const app::RunConfig& cfg, const FolderRun& run);

}  // namespace dkf::cli
