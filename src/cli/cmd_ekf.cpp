// dkf ekf: the conventional error-state EKF (the paper's baseline) on a data set, with simulated
// outages.
#include <fmt/core.h>

#include "cli/commands.hpp"
#include "cli/motion_plugin.hpp"
#include "cli/results_run.hpp"
#include "common/error.hpp"
#include "common/units.hpp"
#include "eval/gnss_faults.hpp"
#include "filter/motion_source.hpp"
#include "io/config/config.hpp"
#include "io/model/motion_model_file.hpp"

namespace cmd_ekf {
namespace {

struct EkfArgs {
  std::string config;
  std::string data;
  std::string format;
  std::string out;
  std::string outages;
  bool no_study = false;
  double gnss_rate_hz = -1.0;
  double gate = -1.0;
  double adapt_tau = -1.0, reacquire_after = -1.0, adapt_min_fraction = -1.0, drift = -1.0;
  double adapt_vel_tau = -1.0, adapt_vel_min_fraction = -1.0, downweight_below = -1.0;
  std::vector<std::string> faults;
  std::vector<double> gm_sigma_m, gm_tau_s;
  double unaided_after_s = -1.0, unaided_arw = -1.0, unaided_vrw = -1.0;
  double nhc = -1.0;
  std::string motion_model, motion_use, nhc_frame;
  double motion_speed_scale = -1.0, motion_nhc_scale = -1.0;
  bool imu_only = false;
  bool motion_keeps_position = false;
  bool motion_keeps_heading = false;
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
  dkf::io::RunConfig cfg =
      a.config.empty() ? dkf::io::default_run_config() : dkf::io::load_run_config(a.config);
  if (!a.data.empty()) cfg.data.path = a.data;
  if (!a.format.empty()) {
    if (a.format != "kitti_oxts" && a.format != "kitti_csv" && a.format != "dkf_csv")
      throw dkf::InputError(
          fmt::format("--format: '{}' is not one of kitti_oxts, kitti_csv, dkf_csv", a.format));
    cfg.data.format = a.format;
  }
  if (!a.out.empty()) cfg.output_dir = a.out;
  if (a.outages == "none")
    cfg.run.outages = {};
  else if (!a.outages.empty())
    cfg.run.outages.list = dkf::io::parse_outage_list(a.outages, "--outages");
  if (a.no_study) cfg.study.enabled = false;
  if (a.gnss_rate_hz >= 0.0) cfg.data.kitti.gnss_rate_hz = a.gnss_rate_hz;
  if (a.gate >= 0.0) cfg.run.ekf.innovation_gate_chi2 = a.gate;
  if (a.adapt_tau >= 0.0)
    cfg.run.gnss_pos_adapt.time_constant_s = cfg.run.gnss_vel_adapt.time_constant_s = a.adapt_tau;
  if (a.reacquire_after >= 0.0) cfg.run.gnss_reacquire_after_s = a.reacquire_after;
  if (a.downweight_below >= 0.0) cfg.run.gnss_downweight_below_chi2 = a.downweight_below;
  if (a.drift >= 0.0) cfg.run.gnss_reacquire_drift_mps = a.drift;
  if (a.adapt_min_fraction > 0.0)
    cfg.run.gnss_pos_adapt.min_fraction = cfg.run.gnss_vel_adapt.min_fraction =
        a.adapt_min_fraction;
  // The velocity adapter alone, after the options for both (which override the file's keys).
  if (a.adapt_vel_tau >= 0.0) cfg.run.gnss_vel_adapt.time_constant_s = a.adapt_vel_tau;
  if (a.adapt_vel_min_fraction > 0.0)
    cfg.run.gnss_vel_adapt.min_fraction = a.adapt_vel_min_fraction;
  // One value: every axis; three: north, east, down (as the YAML keys).
  const auto per_axis = [](const std::vector<double>& v, const char* option) {
    if (v.size() != 1 && v.size() != 3)
      throw dkf::InputError(
          fmt::format("{}: give one value or three (north,east,down), got {}", option, v.size()));
    return v.size() == 1 ? Eigen::Vector3d::Constant(v[0]) : Eigen::Vector3d(v[0], v[1], v[2]);
  };
  if (!a.gm_sigma_m.empty())
    cfg.run.ekf.gnss_gm.sigma_gm_pos_m = per_axis(a.gm_sigma_m, "--gnss-gm-sigma");
  if (!a.gm_tau_s.empty()) cfg.run.ekf.gnss_gm.tau_gm_s = per_axis(a.gm_tau_s, "--gnss-gm-tau");
  if (a.unaided_arw == 0.0 || a.unaided_vrw == 0.0)
    throw dkf::InputError(fmt::format("{}: must be positive, got 0", a.unaided_arw == 0.0
                                                                         ? "--imu-unaided-arw"
                                                                         : "--imu-unaided-vrw"));
  if (a.unaided_after_s >= 0.0) cfg.run.unaided_imu.after_s = a.unaided_after_s;
  if (a.unaided_arw > 0.0)
    cfg.run.unaided_imu.arw_rad_per_sqrt_s = dkf::units::deg_per_sqrt_h(a.unaided_arw);
  if (a.unaided_vrw > 0.0)
    cfg.run.unaided_imu.vrw_mps_per_sqrt_s = dkf::units::mps_per_sqrt_h(a.unaided_vrw);
  for (const std::string& f : a.faults)
    cfg.data.gnss_faults.push_back(dkf::eval::parse_gnss_fault(f, "--gnss-fault"));
  if (a.nhc >= 0.0) cfg.run.nhc_sigma_mps = a.nhc;
  if (a.imu_only) cfg.run.imu_only = true;
  if (a.motion_keeps_position) cfg.run.motion_corrects_position = false;
  if (a.motion_keeps_heading) cfg.run.motion_corrects_heading = false;
  dkf::cli::set_motion_model(cfg, a.motion_model);
  if ((a.motion_speed_scale > 0.0 || a.motion_nhc_scale > 0.0) && !cfg.motion)
    throw dkf::InputError(
        "--motion-speed-scale / --motion-nhc-scale need a motion model (--motion-model)");
  if (a.motion_speed_scale > 0.0) cfg.motion->use.speed_sigma_scale = a.motion_speed_scale;
  if (a.motion_nhc_scale > 0.0) cfg.motion->use.nhc_sigma_scale = a.motion_nhc_scale;
  if (!a.motion_use.empty()) {
    if (!cfg.motion)
      throw dkf::InputError("--motion-use needs a motion model (--motion-model or motion.model)");
    parse_motion_use(a.motion_use, cfg.motion->use);
  }

  dkf::cli::FolderRun run;
  run.command = "dkf ekf";
  run.config_file = a.config;
  if (!a.nhc_frame.empty()) {
    // The classical constraint with a fixed sigma, but in the vehicle frame a motion model was
    // trained in: the baseline that separates the learned sigmas from the estimated mounting.
    if (cfg.motion) throw dkf::InputError("--nhc-frame and a motion model exclude each other");
    if (!(cfg.run.nhc_sigma_mps > 0.0))
      throw dkf::InputError("--nhc-frame needs the fixed constraint on (--nhc SIGMA > 0)");
    // The model's frame and constrained point (its lever arm, zero in files from before it).
    const dkf::motion::MotionModel frame_of = dkf::io::read_motion_model(a.nhc_frame);
    dkf::filter::VehicleFrame vf;
    vf.C_bv = frame_of.C_bv;
    vf.lever_b_m = frame_of.lever_b_m;
    const double s = cfg.run.nhc_sigma_mps;
    run.motion_override = [vf, s]() { return std::make_unique<dkf::filter::FixedNhc>(s, s, vf); };
    run.motion_override_source =
        fmt::format("fixed NHC sigma {} m/s in the vehicle frame of {}", s, a.nhc_frame);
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
                  "YAML configuration (see config/ and docs/configuration.md)")
      ->check(CLI::ExistingFile);
  cmd->add_option("-d,--data", args->data,
                  "data path, overrides data.path (KITTI drive/oxts folder, CSV, or folder)");
  cmd->add_option("--format", args->format,
                  "data format, overrides data.format: kitti_oxts | kitti_csv | dkf_csv");
  cmd->add_option("-o,--out", args->out, "results folder, overrides output.dir");
  cmd->add_option("--outages", args->outages,
                  "GNSS outages as start_s:length_s[,start_s:length_s...], on the data's time axis "
                  "(KITTI: seconds from the first record); replaces outages.list ('none': no "
                  "outages, also no periodic ones)");
  cmd->add_option("--gnss-rate", args->gnss_rate_hz,
                  "GNSS rate taken from a 100 Hz KITTI stream (Hz)");
  cmd->add_option("--gate", args->gate, "innovation gate, chi-square with 3 dof (0 disables)");
  cmd->add_option("--gnss-adapt-tau", args->adapt_tau,
                  "time constant (s) of the GNSS noise adapted from the innovations (0 off); "
                  "overrides filter.gnss_adapt_tau_s")
      ->check(dkf::cli::kNonNegative);
  cmd->add_option("--gnss-fault", args->faults,
                  "inject a GNSS fault: kind,start_s,duration_s,north_m,east_m,down_m with kind "
                  "jump (one fix), step or ramp; repeatable; adds to the gnss_faults: section");
  cmd->add_option("--gnss-adapt-min-fraction", args->adapt_min_fraction,
                  "the adapted GNSS sigma is at least this fraction of the fix's (0-1]; overrides "
                  "filter.gnss_adapt_min_fraction")
      ->check(CLI::Range(1e-6, 1.0));
  cmd->add_option("--gnss-adapt-velocity-tau", args->adapt_vel_tau,
                  "time constant (s) of the adapted GNSS velocity noise alone (0 off); overrides "
                  "filter.gnss_adapt_velocity_tau_s and, for the velocity, --gnss-adapt-tau")
      ->check(dkf::cli::kNonNegative);
  cmd->add_option("--gnss-adapt-velocity-min-fraction", args->adapt_vel_min_fraction,
                  "the adapted GNSS velocity sigma alone is at least this fraction of the fix's "
                  "(0-1]; overrides filter.gnss_adapt_velocity_min_fraction and, for the "
                  "velocity, --gnss-adapt-min-fraction")
      ->check(CLI::Range(1e-6, 1.0));
  cmd->add_option("--gnss-gm-sigma", args->gm_sigma_m,
                  "steady-state sigma (m) of the correlated GNSS position error, one value or "
                  "north,east,down (0 off); overrides filter.gnss_gm_sigma_m")
      ->delimiter(',')
      ->expected(1, 3)
      ->check(CLI::Range(0.0, 100.0));
  cmd->add_option("--gnss-gm-tau", args->gm_tau_s,
                  "time constant (s) of the correlated GNSS position error, one value or "
                  "north,east,down; overrides filter.gnss_gm_tau_s")
      ->delimiter(',')
      ->expected(1, 3)
      ->check(CLI::Range(1e-3, 1e5));
  cmd->add_option("--imu-unaided-after", args->unaided_after_s,
                  "use the unaided IMU white noise once the last accepted GNSS fix is older than "
                  "this, s (0 off); overrides imu.unaided_after_s")
      ->check(CLI::Range(0.0, 3600.0));
  cmd->add_option("--imu-unaided-arw", args->unaided_arw,
                  "angle random walk without GNSS, deg/sqrt(h); overrides "
                  "imu.unaided_arw_deg_sqrt_h")
      ->check(CLI::Range(0.0, 100.0));
  cmd->add_option("--imu-unaided-vrw", args->unaided_vrw,
                  "velocity random walk without GNSS, m/s/sqrt(h); overrides "
                  "imu.unaided_vrw_mps_sqrt_h")
      ->check(CLI::Range(0.0, 100.0));
  cmd->add_option("--gnss-reacquire-drift", args->drift,
                  "re-acquire a rejected fix whose innovation stayed within 1 m + this rate (m/s) "
                  "times the time since the last accepted fix of that fix's (0 off); overrides "
                  "filter.gnss_reacquire_drift_mps")
      ->check(dkf::cli::kNonNegative);
  cmd->add_option("--gnss-reacquire-after", args->reacquire_after,
                  "re-acquire GNSS after every fix was rejected this long, s (0 never); overrides "
                  "filter.gnss_reacquire_after_s")
      ->check(dkf::cli::kNonNegative);
  cmd->add_option("--gnss-downweight-below", args->downweight_below,
                  "a position fix beyond the gate but with a NIS below this is applied with its "
                  "noise scaled to bring its NIS to the gate, not rejected (0 off); overrides "
                  "filter.gnss_downweight_below_chi2")
      ->check(dkf::cli::kNonNegative);
  cmd->add_option("--nhc", args->nhc,
                  "non-holonomic constraint sigma, m/s (0 off); overrides filter.nhc_sigma_mps")
      ->check(dkf::cli::kNonNegative);
  cmd->add_flag("--no-study", args->no_study, "skip the outage study (faster)");
  cmd->add_option("--motion-model", args->motion_model,
                  "learned motion measurements (a model from 'dkf motion train'); overrides "
                  "motion.model")
      ->check(CLI::ExistingFile);
  cmd->add_option("--motion-use", args->motion_use,
                  "which learned measurements: nhc,speed,stops (comma-separated); overrides "
                  "motion.use");
  cmd->add_option("--motion-speed-scale", args->motion_speed_scale,
                  "multiplies the learned speed sigma; overrides motion.speed_sigma_scale")
      ->check(dkf::cli::kPositive);
  cmd->add_option(
         "--motion-nhc-scale", args->motion_nhc_scale,
         "multiplies the learned lateral/vertical sigmas; overrides motion.nhc_sigma_scale")
      ->check(dkf::cli::kPositive);
  cmd->add_option("--nhc-frame", args->nhc_frame,
                  "apply the fixed constraint (--nhc) in the vehicle frame stored in this motion "
                  "model file (the IMU-to-vehicle rotation and the constrained point estimated "
                  "from its training drives)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--imu-only", args->imu_only,
                "dead reckoning: use no GNSS fix (the filter starts from the reference)");
  cmd->add_flag("--motion-keeps-position", args->motion_keeps_position,
                "the motion pseudo-measurements (--nhc, --motion-model) correct velocity, attitude "
                "and biases but not the position (a consider update); sets "
                "filter.motion_corrects_position: false");
  cmd->add_flag("--motion-keeps-heading", args->motion_keeps_heading,
                "the motion pseudo-measurements do not correct the yaw and the z gyro bias (a "
                "consider update for the heading); sets filter.motion_corrects_heading: false");
  cmd->callback([args]() { run(*args); });
});

}  // namespace
}  // namespace cmd_ekf
