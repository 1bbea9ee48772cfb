// dkf ekf: the conventional error-state EKF (the paper's baseline) on a data set, with simulated
// outages.
#include <fmt/core.h>

#include "app/config/config.hpp"
#include "cli/commands.hpp"
#include "cli/motion_plugin.hpp"
#include "cli/results_run.hpp"
#include "common/error.hpp"
#include "filter/motion_source.hpp"
#include "io/model/motion_model_file.hpp"
#include "pipeline/prepare/gnss_faults.hpp"

namespace cmd_ekf {
namespace {

struct EkfArgs {
  std::string config;
  std::string data;
  std::string format;
  std::string out;
  std::string outages;
  bool no_study = false;
  std::vector<std::string> sets;
  std::vector<std::string> faults;
  double nhc = -1.0;  // negative: not given (the configuration's filter.nhc_sigma_mps)
  std::string motion_model, motion_use;
  bool imu_only = false;
};

/// "nhc,speed,stops" -> the parts of the learned measurements to use.
void parse_motion_use(const std::string& text, dkf::motion::MotionUse& u) {
  u.nhc = u.speed = u.stops = false;
  std::size_t p = 0;
  while (p <= text.size()) {
    const std::size_t q = std::min(text.find(',', p), text.size());
    const std::string item = text.substr(p, q - p);
    if (item == "nhc")
      u.nhc = true;
    else if (item == "speed")
      u.speed = true;
    else if (item == "stops")
      u.stops = true;
    else
      throw dkf::InputError(fmt::format(
          "--motion-use: '{}' is not one of nhc, speed, stops (comma-separated)", item));
    p = q + 1;
  }
}

void run(const EkfArgs& a) {
  std::vector<dkf::app::ConfigOverride> overrides = dkf::app::parse_set_options(a.sets);
  // The motion model as a key of its own, so that --set motion.* applies to it as to the file's.
  if (!a.motion_model.empty())
    overrides.push_back({"--motion-model " + a.motion_model, "motion.model", a.motion_model, true});
  dkf::app::RunConfig cfg = dkf::app::load_run_config_or_defaults(a.config, overrides);
  if (!a.data.empty()) cfg.data.path = a.data;
  if (!a.format.empty()) {
    // The registry's formats but files, whose several files only the configuration can name.
    if (a.format == "files")
      throw dkf::InputError(
          "--format files: the files are named in the configuration's data.imu, data.gnss and "
          "data.reference");
    dkf::io::data_format(a.format, "--format");  // an unknown name is refused, the known listed
    cfg.data.format = a.format;
  }
  if (!a.out.empty()) cfg.output_dir = a.out;
  if (a.outages == "none")
    cfg.run.filter.outages = {};
  else if (!a.outages.empty())
    cfg.run.filter.outages.list = dkf::app::parse_outage_list(a.outages, "--outages");
  if (a.no_study) cfg.study.enabled = false;
  for (const std::string& f : a.faults)
    cfg.gnss_faults.push_back(dkf::pipeline::parse_gnss_fault(f, "--gnss-fault"));
  if (a.nhc >= 0.0) cfg.run.filter.nhc_sigma_mps = a.nhc;
  if (a.imu_only) cfg.run.imu_only = true;
  if (!a.motion_use.empty()) {
    if (!cfg.motion)
      throw dkf::InputError("--motion-use needs a motion model (--motion-model or motion.model)");
    parse_motion_use(a.motion_use, cfg.motion->use);
  }

  dkf::cli::FolderRun run;
  run.command = "dkf ekf";
  run.config_file = a.config;
  if (const std::filesystem::path& frame_file = cfg.experimental.nhc_frame; !frame_file.empty()) {
    // The classical constraint with a fixed sigma, but in the vehicle frame a motion model was
    // trained in: the baseline that separates the learned sigmas from the estimated mounting.
    if (cfg.motion)
      throw dkf::InputError("experimental.nhc_frame and a motion model exclude each other");
    if (!(cfg.run.filter.nhc_sigma_mps > 0.0))
      throw dkf::InputError(
          "experimental.nhc_frame needs the fixed constraint on (--nhc SIGMA > 0, or "
          "filter.nhc_sigma_mps)");
    // The model's frame and constrained point (its lever arm, zero in files from before it).
    const dkf::motion::MotionModel frame_of = dkf::io::read_motion_model(frame_file);
    dkf::filter::VehicleFrame vf;
    vf.C_bv = frame_of.C_bv;
    vf.lever_b_m = frame_of.lever_b_m;
    const double s = cfg.run.filter.nhc_sigma_mps;
    run.motion_override = [vf, s]() { return std::make_unique<dkf::filter::FixedNhc>(s, s, vf); };
    run.motion_override_source =
        fmt::format("fixed NHC sigma {} m/s in the vehicle frame of {}", s, frame_file.string());
  }
  if (cfg.run.imu_only) run.filter_name = "EKF, IMU only";
  dkf::cli::run_to_results_folder(cfg, run);
  fmt::print("Plots: dkf plot {}\n", cfg.output_dir.string());
}

dkf::cli::RegisterCommand reg("ekf", [](CLI::App& app) {
  auto args = std::make_shared<EkfArgs>();
  CLI::App* cmd = app.add_subcommand("ekf",
                                     "Run the 15-state error-state EKF (paper Appendix A) over a "
                                     "data set with GNSS outages, and evaluate it "
                                     "against the reference: RMSE with GNSS, errors at the end of "
                                     "each outage, and an outage study.");
  cmd->add_option("-c,--config", args->config,
                  "YAML configuration (see config/ and docs/configuration.md); without it the "
                  "defaults")
      ->check(CLI::ExistingFile);
  cmd->add_option("-d,--data", args->data,
                  "data path, overrides data.path (KITTI drive/oxts folder, CSV, or folder)");
  cmd->add_option("--format", args->format,
                  "data format, overrides data.format: kitti_oxts | kitti_csv | dkf_csv");
  cmd->add_option("-o,--out", args->out, "results folder, overrides output.dir")
      ->default_str("results/ekf");
  cmd->add_option("--outages", args->outages,
                  "GNSS outages as start_s:length_s[,start_s:length_s...], on the data's time axis "
                  "(KITTI: seconds from the first record); replaces outages.list ('none': no "
                  "outages, also no periodic ones)");
  cmd->add_flag("--no-study", args->no_study, "skip the outage study (faster)");
  dkf::cli::add_set_option(cmd, args->sets);
  cmd->add_option("--gnss-fault", args->faults,
                  "inject a GNSS fault: kind,start_s,duration_s,north_m,east_m,down_m with kind "
                  "jump (one fix), step or ramp; repeatable; adds to the gnss_faults: section");
  cmd->add_option("--nhc", args->nhc,
                  "non-holonomic constraint sigma, m/s (0 off); overrides filter.nhc_sigma_mps")
      ->check(dkf::cli::kNonNegative)
      ->default_str("0");
  cmd->add_option("--motion-model", args->motion_model,
                  "learned motion measurements (a model from 'dkf motion train'); overrides "
                  "motion.model")
      ->check(dkf::cli::motion_model_check());
  cmd->add_option("--motion-use", args->motion_use,
                  "which learned measurements: nhc,speed,stops (comma-separated); overrides "
                  "motion.use")
      ->default_str("nhc,stops");
  cmd->add_flag("--imu-only", args->imu_only,
                "dead reckoning: use no GNSS fix (the filter starts from the reference)");
  cmd->callback([args]() { run(*args); });
});

}  // namespace
}  // namespace cmd_ekf
