// dkf eval odometry: the KITTI odometry benchmark's relative error (t_rel, r_rel;
// eval/odometry.hpp) of a solution.csv against a reference: the data set of a configuration, as dkf
// ekf loads it, or another solution-format CSV.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "common/error.hpp"
#include "common/units.hpp"
#include "eval/odometry.hpp"
#include "io/common/atomic_file.hpp"
#include "io/config/config.hpp"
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
};

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nullptr;
}

void run_odometry(const OdometryArgs& a) {
  if (a.config.empty() == a.reference.empty())
    throw dkf::InputError("dkf eval odometry: give exactly one of --config and --reference");
  if (!a.data.empty() && a.config.empty())
    throw dkf::InputError("dkf eval odometry: --data needs --config (it overrides data.path)");
  const std::vector<dkf::NavState> est = dkf::io::read_solution_csv(a.solution);
  std::vector<dkf::NavState> ref;
  std::string ref_name;
  if (!a.reference.empty()) {
    ref = dkf::io::read_solution_csv(a.reference);
    ref_name = a.reference;
  } else {
    dkf::io::RunConfig cfg = dkf::io::load_run_config(a.config);
    if (!a.data.empty()) cfg.data.path = a.data;
    const dkf::Dataset ds = dkf::io::load_dataset(cfg.data);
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
  cmd->callback([args]() { run_odometry(*args); });
});

}  // namespace
}  // namespace cmd_eval
