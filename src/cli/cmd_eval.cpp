// dkf eval odometry: the KITTI odometry benchmark's relative error (t_rel, r_rel;
// eval/odometry.hpp) of a solution.csv against a reference: the data set of a configuration, as dkf
// ekf loads it, or another solution-format CSV.
// dkf eval oracle: a configuration's run and outage study with motion pseudo-measurements taken
// from the reference (eval/reference_motion.hpp): the bound that no motion model can pass.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <utility>

#include "app/config/config.hpp"
#include "app/data/load_dataset.hpp"
#include "cli/commands.hpp"
#include "cli/results_run.hpp"
#include "common/error.hpp"
#include "common/units.hpp"
#include "eval/odometry.hpp"
#include "eval/reference_motion.hpp"
#include "io/common/atomic_file.hpp"
#include "io/results/solution_reader.hpp"

namespace cmd_eval {
namespace {

struct OdometryArgs {
  std::string solution;
  std::string config;
  std::string reference;
  std::string data;
  std::string json;
  double rate_hz = 10.0;
  std::size_t step = 10;
  std::vector<double> lengths_m;
  std::string frames;  ///< "A-B": only these reference frames (empty: all)
};

// "A-B" with A <= B, both frame indices; the option's name in every message.
std::pair<std::size_t, std::size_t> parse_frame_range(const std::string& text) {
  const auto bad = [&]() {
    return dkf::InputError(fmt::format(
        "dkf eval odometry: --frames '{}': expected FIRST-LAST, two frame indices with FIRST <= "
        "LAST (e.g. 1100-5170)",
        text));
  };
  const auto dash = text.find('-');
  if (dash == std::string::npos || dash == 0 || dash + 1 == text.size()) throw bad();
  const std::string a = text.substr(0, dash), b = text.substr(dash + 1);
  const auto digits = [](const std::string& v) {
    return v.size() <= 9 &&
           std::all_of(v.begin(), v.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  if (!digits(a) || !digits(b)) throw bad();
  const std::size_t first = std::stoul(a), last = std::stoul(b);
  if (first > last) throw bad();
  return {first, last};
}

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nullptr;
}

void run_odometry(const OdometryArgs& a) {
  if (a.config.empty() == a.reference.empty())
    throw dkf::InputError("dkf eval odometry: give exactly one of --config and --reference");
  if (!a.data.empty() && a.config.empty())
    throw dkf::InputError("dkf eval odometry: --data needs --config (it overrides data.path)");
  // Checked before any file is read: a wrong option costs nothing.
  std::optional<std::pair<std::size_t, std::size_t>> range;
  if (!a.frames.empty()) range = parse_frame_range(a.frames);
  const std::vector<dkf::NavState> est = dkf::io::read_solution_csv(a.solution);
  std::vector<dkf::NavState> ref;
  std::string ref_name;
  if (!a.reference.empty()) {
    ref = dkf::io::read_solution_csv(a.reference);
    ref_name = a.reference;
  } else {
    dkf::app::RunConfig cfg = dkf::app::load_run_config(a.config);
    if (!a.data.empty()) cfg.data.path = a.data;
    const dkf::Dataset ds = dkf::app::load_dataset(cfg);
    if (ds.reference.empty())
      throw dkf::InputError(
          fmt::format("{}: the data set {} has no reference solution", a.config, ds.name));
    if (!ds.reference_has_attitude)
      throw dkf::InputError(fmt::format(
          "{}: the reference of {} has no attitude; the relative pose error needs it (use "
          "--reference with a solution-format CSV that has one)",
          a.config, ds.name));
    ref = ds.reference;
    ref_name = ds.name;
  }
  if (range) {
    try {
      ref = dkf::eval::reference_frame_range(ref, a.rate_hz, range->first, range->second);
    } catch (const std::invalid_argument&) {
      throw dkf::InputError(fmt::format(
          "dkf eval odometry: --frames {}: the reference {} has no frame in that range at {:g} Hz",
          a.frames, ref_name, a.rate_hz));
    }
  }
  dkf::eval::OdometryOptions opt;
  opt.frame_step = a.step;
  if (!a.lengths_m.empty()) opt.lengths_m = a.lengths_m;
  const dkf::eval::OdometryEvaluation ev = dkf::eval::evaluate_odometry(est, ref, a.rate_hz, opt);
  const auto& r = ev.result;
  fmt::print("dkf eval odometry: {} against {}\n", a.solution, ref_name);
  fmt::print(
      "  {} reference frames at {:g} Hz, {} matched ({} outside the solution's span or in its "
      "holes), path {:.1f} m, {} segments\n",
      ev.reference_frames, a.rate_hz, r.frames, ev.unmatched_frames, r.path_length_m, r.segments);
  if (r.segments == 0)
    throw dkf::InputError(fmt::format(
        "no segments: the matched reference path is {:.1f} m long, shorter than the shortest "
        "length ({:g} m)",
        r.path_length_m, *std::min_element(opt.lengths_m.begin(), opt.lengths_m.end())));
  fmt::print("\n| length | segments | t_rel (%) | r_rel (deg/100 m) |\n|---|---|---|---|\n");
  for (const auto& l : r.per_length) {
    if (l.segments == 0) {
      fmt::print("| {:g} m | 0 | - | - |\n", l.length_m);
      continue;
    }
    fmt::print("| {:g} m | {} | {:.3f} | {:.4f} |\n", l.length_m, l.segments, l.t_rel_pct,
               l.r_rel_deg_per_100m);
  }
  fmt::print("| all | {} | {:.3f} | {:.4f} |\n", r.segments, r.t_rel_pct, r.r_rel_deg_per_100m);
  if (!a.json.empty()) {
    nlohmann::json j;
    j["solution"] = a.solution;
    j["reference"] = ref_name;
    j["frame_rate_hz"] = a.rate_hz;
    j["frame_step"] = opt.frame_step;
    if (!a.frames.empty()) j["frames"] = a.frames;
    j["interpolation"] =
        "solution interpolated linearly in time to the reference frames (slerp for attitude)";
    j["reference_frames"] = ev.reference_frames;
    j["matched_frames"] = r.frames;
    j["unmatched_frames"] = ev.unmatched_frames;
    j["path_length_m"] = r.path_length_m;
    j["segments"] = r.segments;
    j["t_rel_pct"] = number_or_null(r.t_rel_pct);
    j["r_rel_deg_per_100m"] = number_or_null(r.r_rel_deg_per_100m);
    nlohmann::json pl = nlohmann::json::array();
    for (const auto& l : r.per_length)
      pl.push_back({{"length_m", l.length_m},
                    {"segments", l.segments},
                    {"t_rel_pct", number_or_null(l.t_rel_pct)},
                    {"r_rel_deg_per_100m", number_or_null(l.r_rel_deg_per_100m)}});
    j["per_length"] = pl;
    dkf::io::write_file_atomic(a.json, j.dump(2) + "\n");
    fmt::print("\nWritten {}\n", a.json);
  }
}

struct OracleArgs {
  std::string config, data, out, oracle;
  std::vector<std::string> sets;
  double sigma_mps = 0.05;
  bool recorded_velocity = false, throughout = false;
};

void run_oracle(const OracleArgs& a) {
  dkf::app::RunConfig cfg =
      dkf::app::load_run_config(a.config, dkf::app::parse_set_options(a.sets));
  if (!a.data.empty()) cfg.data.path = a.data;
  if (cfg.motion)
    throw dkf::InputError(fmt::format(
        "{}: has a motion: section; the oracle replaces the motion measurements (remove it)",
        a.config));
  dkf::eval::OracleOptions opt;
  opt.kind = dkf::eval::parse_oracle(a.oracle, "--oracle");
  opt.sigma_mps = a.sigma_mps;
  opt.velocity_from_positions = !a.recorded_velocity;
  opt.only_in_outages = !a.throughout;
  opt.nhc_sigma_mps = cfg.run.filter.nhc_sigma_mps;
  cfg.output_dir = a.out.empty()
                       ? cfg.output_dir.string() + "_oracle_" + dkf::eval::oracle_name(opt.kind)
                       : a.out;
  // The reference on the run's own time axis (the data set read as the run reads it).
  const dkf::Dataset ds = dkf::app::load_dataset(cfg);
  if (ds.reference.empty())
    throw dkf::InputError(fmt::format("{}: the data set has no reference", a.config));
  if (a.recorded_velocity && !ds.reference_has_velocity)
    throw dkf::InputError(
        fmt::format("{}: the reference has no velocity; the oracle measures it", a.config));
  auto ref = std::make_shared<const dkf::eval::ReferenceTrack>(ds.reference);
  const bool att = ds.reference_has_attitude;
  if (!att && opt.kind != dkf::eval::Oracle::kNedVelocity)
    throw dkf::InputError(fmt::format(
        "--oracle {}: the reference of {} has no attitude (e.g. an RTK track): the body-frame "
        "oracles need its axes; ned_velocity does not",
        a.oracle, a.config));
  dkf::cli::FolderRun run;
  run.command = "dkf eval oracle";
  run.config_file = a.config;
  run.filter_name = fmt::format("EKF + oracle {}", dkf::eval::oracle_name(opt.kind));
  run.motion_override = [ref, att, opt]() {
    return std::make_unique<dkf::eval::ReferenceMotionSource>(ref, att, opt);
  };
  run.motion_override_source = fmt::format(
      "oracle {} from the reference's {} (sigma {} m/s; {})", dkf::eval::oracle_name(opt.kind),
      opt.velocity_from_positions ? "positions" : "recorded velocity", opt.sigma_mps,
      opt.only_in_outages ? fmt::format("in outages only, the fixed constraint ({} m/s) elsewhere",
                                        opt.nhc_sigma_mps)
                          : "throughout");
  dkf::cli::run_to_results_folder(cfg, run);
}

dkf::cli::RegisterCommand reg("eval", [](CLI::App& app) {
  CLI::App* eval = app.add_subcommand("eval", "Evaluate a results folder after the run.");
  eval->require_subcommand(1);
  auto args = std::make_shared<OdometryArgs>();
  CLI::App* cmd = eval->add_subcommand(
      "odometry",
      "The KITTI odometry benchmark's relative error of a solution.csv: t_rel (%) and r_rel "
      "(deg/100 m) over segments of 100-800 m along the reference, first frames every 1 s "
      "(docs/odometry.md).");
  cmd->add_option("-s,--solution", args->solution, "solution.csv of a run (results/<name>/)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-c,--config", args->config,
                  "YAML configuration whose data set holds the reference (as dkf ekf loads it)")
      ->check(CLI::ExistingFile);
  cmd->add_option("-d,--data", args->data,
                  "with --config: data path, overrides data.path (as dkf ekf --data)");
  cmd->add_option("-r,--reference", args->reference, "reference as a solution-format CSV")
      ->check(CLI::ExistingFile);
  cmd->add_option("--json", args->json, "also write the results to this JSON file");
  cmd->add_option("--rate", args->rate_hz, "frame rate the reference is taken at (Hz)")
      ->capture_default_str()
      ->check(dkf::cli::kPositive);
  cmd->add_option("--step", args->step, "frames between first frames")
      ->capture_default_str()
      ->check(dkf::cli::kPositive);
  cmd->add_option("--lengths", args->lengths_m, "segment lengths in m (default 100 200 ... 800)")
      ->check(dkf::cli::kPositive);
  cmd->add_option(
      "--frames", args->frames,
      "only the reference frames FIRST-LAST (inclusive; frame k at the reference's "
      "first epoch + k / rate), e.g. a KITTI odometry sequence's range of its raw drive");
  cmd->callback([args]() { run_odometry(*args); });

  auto oa = std::make_shared<OracleArgs>();
  CLI::App* oc = eval->add_subcommand(
      "oracle",
      "A configuration's run and outage study with motion pseudo-measurements taken from the "
      "reference instead of a model: lateral (the lateral and vertical body velocity), velocity "
      "(all of it), velocity_heading (and the heading at each outage's start), ned_velocity (the "
      "NED velocity). The bound that no "
      "motion model can pass (docs/motion.md); an evaluation, never a product setting.");
  oc->add_option("-c,--config", oa->config, "YAML configuration (as dkf ekf)")
      ->required()
      ->check(CLI::ExistingFile);
  oc->add_option("-d,--data", oa->data, "data path, overrides data.path");
  oc->add_option("--oracle", oa->oracle, "lateral | velocity | velocity_heading | ned_velocity")
      ->required();
  oc->add_option("--sigma", oa->sigma_mps, "sigma of each velocity component, m/s")
      ->capture_default_str()
      ->check(dkf::cli::kPositive);
  oc->add_flag("--recorded-velocity", oa->recorded_velocity,
               "take the reference's recorded velocity, not central differences of its positions");
  oc->add_flag("--throughout", oa->throughout,
               "apply the oracle with GNSS too (default: only while an outage hides GNSS)");
  oc->add_option("-o,--out", oa->out, "results folder (default: output.dir + _oracle_<kind>)");
  dkf::cli::add_set_option(oc, oa->sets);
  oc->callback([oa]() { run_oracle(*oa); });
});

}  // namespace
}  // namespace cmd_eval
