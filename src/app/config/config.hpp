#pragma once
// The YAML configuration of a filter run (docs/configuration.md lists every key, its unit and
// default). Unknown keys and values of the wrong type are errors that name the file, the line and
// the key.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/formats/data_set.hpp"
#include "motion/adaptive_source.hpp"
#include "motion/learned_source.hpp"
#include "pipeline/job.hpp"
#include "pipeline/options.hpp"
#include "pipeline/prepare/gnss_faults.hpp"
#include "pipeline/prepare/whole_dataset.hpp"

namespace dkf::app {

/// The motion: section: learned vehicle-motion measurements replacing the fixed constraint.
struct MotionConfig {
  std::filesystem::path model;  ///< relative paths: to the current directory, as data.path
  motion::MotionUse use;
};

/// The experimental: section's settings that are not options of the library's filter (the others
/// are set in RunConfig::run directly).
struct ExperimentalConfig {
  /// experimental.nhc_frame: apply the fixed constraint (filter.nhc_sigma_mps) in the vehicle frame
  /// stored in this motion model file; empty: not used.
  std::filesystem::path nhc_frame;
  /// dkf motion train's research settings (docs/motion.md measured each and left it off):
  /// experimental.train_augment_* (AI-IMU's input augmentation, sigmas; 0 off), the constrained
  /// point estimated from the turns (train_estimate_lever), the targets' attitude lead
  /// (train_estimate_attitude_lead).
  double train_augment_gyro_bias_radps = 0.0;
  double train_augment_acc_bias_mps2 = 0.0;
  double train_augment_gyro_noise_radps = 0.0;
  double train_augment_acc_noise_mps2 = 0.0;
  bool train_estimate_lever = false;
  bool train_estimate_attitude_lead = false;
  /// dkf motion tune's search (docs/motion.md, "Tuning through the filter"): what it tunes
  /// (tune_mode), the fixed sigmas' start, the bound of the network rows' deltas, the search's
  /// budget and first step (0: the mode's default, 60 and 0.5; network 400 and 0.1), and what it
  /// minimises over the training drives (the mean IMU-only t_rel, or the geometric mean of the
  /// outage study's medians of these lengths).
  enum class TuneMode { kLearned, kFixed, kFilterNoise, kNetwork };
  TuneMode tune_mode = TuneMode::kLearned;
  double tune_fixed_start_mps = 0.3;
  double tune_network_bound = 1.0;
  int tune_evaluations = 0;
  double tune_step = 0.0;
  enum class TuneObjective { kTRel, kOutages };
  TuneObjective tune_objective = TuneObjective::kTRel;
  std::vector<double> tune_objective_lengths_s{30.0, 60.0};
};

struct RunConfig {
  std::filesystem::path source;  ///< the YAML file (empty: defaults)
  io::DataConfig data;
  /// The align: section: mounting, IMU time offset and alignment, applied after reading
  /// (app/data/load_dataset.hpp).
  pipeline::PrepareOptions align;
  /// The gnss_faults: section (and --gnss-fault): faults injected into the fixes after reading.
  std::vector<pipeline::GnssFault> gnss_faults;
  pipeline::Options run;
  eval::StudyPlan study;
  std::optional<MotionConfig> motion;
  /// The motion_adapt: section (motion/adaptive_source.hpp); off by default.
  motion::AdaptOptions motion_adapt;
  ExperimentalConfig experimental;
  std::filesystem::path output_dir = "results/ekf";
  /// output.kfgins: also write NavResult.nav and ImuErr.txt in KF-GINS's layout.
  bool output_kfgins = false;
};

/// The defaults: those of the library's option structs (filter::EkfOptions, FilterOptions, ...).
RunConfig default_run_config();

/// A configuration key set on the command line: `--set section.key=value` (the value is YAML: a
/// scalar or a flow sequence/map, e.g. `filter.lever_arm_m=[0,0.1,0]`), or an option that stands
/// for one (`--motion-model FILE`: motion.model). It is applied to the YAML tree before it is
/// parsed, so it passes the same checks as the file; its errors name `option`.
struct ConfigOverride {
  std::string option;    ///< as typed, for messages: "--set filter.innovation_gate_chi2=abc"
  std::string key;       ///< dotted path: "filter.innovation_gate_chi2"
  std::string value;     ///< YAML text, or with `literal` the string itself
  bool literal = false;  ///< a path: "a: b.dkfm" must not be read as a YAML mapping
};

/// "section.key=value" (the argument of --set) -> its override; throws InputError naming it.
ConfigOverride parse_set_option(const std::string& text);
std::vector<ConfigOverride> parse_set_options(const std::vector<std::string>& texts);

/// Loads a YAML file over the defaults. data.path, when relative, is taken relative to the current
/// directory (the --data option's rule); the paths in data.imu / data.gnss / data.reference
/// (data.format files) relative to the YAML file's folder, so a configuration and its files can
/// move together.
RunConfig load_run_config(const std::filesystem::path& file,
                          const std::vector<ConfigOverride>& overrides = {});
RunConfig parse_run_config(const std::string& yaml_text, const std::string& source_name,
                           const std::vector<ConfigOverride>& overrides = {});
/// The file (empty path: the defaults alone) with the overrides: what the commands read.
RunConfig load_run_config_or_defaults(const std::filesystem::path& file,
                                      const std::vector<ConfigOverride>& overrides);

/// "100:30,250:30" (start_s:length_s, comma-separated) -> outages; throws InputError naming the
/// option.
std::vector<filter::Outage> parse_outage_list(const std::string& text,
                                              const std::string& option_name);

}  // namespace dkf::app
