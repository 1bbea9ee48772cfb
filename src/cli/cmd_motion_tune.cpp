// dkf motion tune: set a motion model's sigma calibration (motion/sigma_calibration.hpp) through
// the filter, on the training drives' IMU-only dead-reckoning error (studies/motion_tuning.hpp).
// The research settings of the search are configuration keys (experimental.tune_*, docs/motion.md
// measured each): tune_mode fixed tunes the fixed constraint's two sigmas in the model's vehicle
// frame the same way, the baseline that isolates what the network's sigmas add; filter_noise the
// IMU error model's four factors; network the head's lateral and vertical sigma rows themselves
// (motion/sigma_rows.hpp), trained through the filter by BOBYQA. tune_objective outages: on the
// training drives' outage study with GNSS instead (the regime the outage goal names: an outage
// starts from a GNSS-aided state, which IMU-only dead reckoning never sees).
#include <fmt/core.h>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>

#include "app/config/config.hpp"
#include "cli/commands.hpp"
#include "cli/motion_drives.hpp"
#include "common/error.hpp"
#include "io/common/atomic_file.hpp"
#include "io/model/motion_model_file.hpp"
#include "motion/learned_source.hpp"
#include "motion/sigma_rows.hpp"
#include "pipeline/job.hpp"
#include "studies/motion_tuning.hpp"

namespace cmd_motion_tune {
namespace {

struct Args {
  std::string config, model, out, report, reference_solution;
  std::vector<std::string> train, val;
  std::vector<std::string> sets;
};

struct Loaded {
  dkf::Dataset ds;
  dkf::studies::TuningDrive drive;
};

std::vector<std::unique_ptr<Loaded>> load(const dkf::app::RunConfig& cfg,
                                          const std::vector<std::string>& paths,
                                          const dkf::motion::MotionModel& model,
                                          const std::string& model_name,
                                          const std::string& reference_solution,
                                          const std::string& option) {
  std::vector<std::unique_ptr<Loaded>> out;
  for (const std::string& p : paths) {
    auto l = std::make_unique<Loaded>();
    l->ds = dkf::cli::load_motion_drive(cfg, p, reference_solution, option).ds;
    model.check_rate(dkf::pipeline::imu_rate_hz(l->ds), model_name, l->ds.name);
    l->drive = dkf::studies::make_tuning_drive(l->ds, cfg.run);
    out.push_back(std::move(l));
  }
  return out;
}

/// The model with calibration x: (log_scale_lat, exponent_lat, log_scale_up, exponent_up), or
/// with --fixed (log_sigma_lat, log_sigma_up) and both exponents 0.
dkf::motion::SigmaCalibration calibration(const std::vector<double>& x, bool fixed) {
  dkf::motion::SigmaCalibration c;
  if (fixed) {
    c.log_scale = Eigen::Vector2d(x[0], x[1]);
    c.exponent = Eigen::Vector2d::Zero();
  } else {
    c.log_scale = Eigen::Vector2d(x[0], x[2]);
    c.exponent = Eigen::Vector2d(x[1], x[3]);
  }
  return c;
}

nlohmann::json calibration_json(const dkf::motion::SigmaCalibration& c) {
  return {{"log_scale_lat", c.log_scale(0)},
          {"exponent_lat", c.exponent(0)},
          {"log_scale_up", c.log_scale(1)},
          {"exponent_up", c.exponent(1)}};
}

/// JSON has no NaN: a drive without a score is null.
nlohmann::json finite_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
}
nlohmann::json finite_or_null(const std::vector<double>& v) {
  nlohmann::json j = nlohmann::json::array();
  for (double x : v) j.push_back(finite_or_null(x));
  return j;
}

double norm(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v * v;
  return std::sqrt(s);
}

nlohmann::json noise_json(const dkf::motion::FilterNoiseCalibration& c) {
  const Eigen::Vector4d f = c.factors();
  return {{"arw", f(0)}, {"vrw", f(1)}, {"gyro_bias", f(2)}, {"acc_bias", f(3)}};
}

void run(const Args& a) {
  const dkf::app::RunConfig cfg =
      dkf::app::load_run_config(a.config, dkf::app::parse_set_options(a.sets));
  // The search's settings (experimental.tune_*), checked by the configuration reader.
  using Mode = dkf::app::ExperimentalConfig::TuneMode;
  const dkf::app::ExperimentalConfig& ex = cfg.experimental;
  const bool fixed = ex.tune_mode == Mode::kFixed;
  const bool tune_filter_noise = ex.tune_mode == Mode::kFilterNoise;
  const bool network = ex.tune_mode == Mode::kNetwork;
  const std::vector<double>& objective_lengths_s = ex.tune_objective_lengths_s;
  if (a.train.empty()) throw dkf::InputError("dkf motion tune: give at least one --train drive");
  dkf::motion::MotionModel base = dkf::io::read_motion_model(a.model);
  const auto tr = load(cfg, a.train, base, a.model, a.reference_solution, "--train");
  const auto va = load(cfg, a.val, base, a.model, a.reference_solution, "--val");

  dkf::motion::MotionUse use;
  use.nhc = true;
  use.speed = use.stops = false;  // only the constraint's sigmas are tuned
  use.max_gap_s = cfg.run.filter.max_imu_gap_s;
  if (cfg.motion) use.lever_b_m = cfg.motion->use.lever_b_m;

  // A candidate: the constraint's calibration and the IMU error model's factors (the model's own
  // unless they are what is tuned).
  struct Candidate {
    dkf::motion::SigmaCalibration nhc;
    dkf::motion::FilterNoiseCalibration noise;
    std::vector<double> head;  ///< --network: added to the sigma rows; empty otherwise
  };
  const std::vector<Eigen::Index> rows = dkf::motion::sigma_row_parameters(base.net);
  const bool outages = ex.tune_objective == dkf::app::ExperimentalConfig::TuneObjective::kOutages;
  if (outages && cfg.run.imu_only)
    throw dkf::InputError(
        a.config +
        ": experimental.tune_objective outages needs GNSS, and the configuration sets imu_only");
  // Per drive: its IMU-only t_rel (%), or its outage score (m, studies::outage_score_m; NaN for a
  // drive too short for the study's outages of those lengths).
  const auto scores_of = [&](const std::vector<std::unique_ptr<Loaded>>& drives,
                             const Candidate& c) {
    dkf::motion::MotionModel m = base;
    m.nhc_calibration = c.nhc;
    m.filter_noise = c.noise;
    if (!c.head.empty()) m.net = dkf::motion::with_deltas(base.net, rows, c.head);
    const dkf::pipeline::MotionFactory make = [&m, &use]() {
      return std::make_unique<dkf::motion::LearnedMotion>(m, use);
    };
    dkf::pipeline::Options opt = cfg.run;
    c.noise.apply(opt.filter);
    std::vector<double> t;
    for (const auto& d : drives)
      t.push_back(outages ? dkf::studies::outage_score_m(
                                dkf::studies::outage_study_summary(d->drive, opt, cfg.study, make),
                                objective_lengths_s)
                          : dkf::studies::imu_only_odometry(d->drive, opt, make).t_rel_pct);
    return t;
  };
  const auto candidate = [&](const std::vector<double>& p) {
    Candidate c{base.nhc_calibration, base.filter_noise, {}};
    if (network)
      c.head = p;
    else if (tune_filter_noise)
      c.noise.log_scale = Eigen::Vector4d(p[0], p[1], p[2], p[3]);
    else
      c.nhc = calibration(p, fixed);
    return c;
  };
  // t_rel: the mean over the drives; outages: the geometric mean over the drives that have a score.
  const auto mean = [outages](const std::vector<double>& v) {
    double s = 0.0;
    int n = 0;
    for (double x : v) {
      if (outages && !std::isfinite(x)) continue;
      s += outages ? std::log(x) : x;
      ++n;
    }
    if (n == 0) return std::nan("");
    return outages ? std::exp(s / n) : s / n;
  };

  std::vector<double> x0, lo, hi;
  using SC = dkf::motion::SigmaCalibration;
  if (network) {
    // Deltas from the trained values, each within +-bound.
    x0.assign(rows.size(), 0.0);
    lo.assign(rows.size(), -ex.tune_network_bound);
    hi.assign(rows.size(), ex.tune_network_bound);
  } else if (tune_filter_noise) {
    // The model's calibration (learned, or fixed sigmas written by --fixed) is kept.
    constexpr double kBound = 3.0;  // factors within e^±3 (1/20 to 20)
    for (int i = 0; i < 4; ++i) {
      x0.push_back(std::clamp(base.filter_noise.log_scale(i), -kBound, kBound));
      lo.push_back(-kBound);
      hi.push_back(kBound);
    }
  } else if (fixed) {
    const double l = std::log(ex.tune_fixed_start_mps);
    x0 = {l, l};
    lo = {std::log(1e-3), std::log(1e-3)};
    hi = {std::log(10.0), std::log(10.0)};
  } else {
    const SC& c = base.nhc_calibration;
    x0 = {c.log_scale(0), c.exponent(0), c.log_scale(1), c.exponent(1)};
    lo = {-6.0, 0.0, -6.0, 0.0};
    hi = {6.0, 2.0, 6.0, 2.0};
    for (std::size_t i = 0; i < 4; ++i) x0[i] = std::clamp(x0[i], lo[i], hi[i]);
  }
  const auto t0 = std::chrono::steady_clock::now();
  int n = 0;
  const char* what = outages ? "outage score" : "mean t_rel";
  const char* unit = outages ? "m" : "%";
  const auto objective = [&](const std::vector<double>& p) {
    const double f = mean(scores_of(tr, candidate(p)));
    fmt::print("  evaluation {:3d}: {} {:.4f} {} at", ++n, what, f, unit);
    if (network)  // tens of parameters: their distance from the trained values
      fmt::print(" |delta| {:.4f}", norm(p));
    else
      for (double v : p) fmt::print(" {:.4f}", v);
    fmt::print("\n");
    std::fflush(stdout);
    return f;
  };
  dkf::studies::SearchOptions so;
  so.max_evaluations = ex.tune_evaluations > 0 ? ex.tune_evaluations : network ? 400 : 60;
  so.initial_step = ex.tune_step > 0.0 ? ex.tune_step : network ? 0.1 : 0.5;
  if (network) {
    so.method = dkf::studies::SearchMethod::bobyqa;
    const int least = int(2 * x0.size() + 2);
    if (so.max_evaluations < least)
      throw dkf::InputError(
          fmt::format("experimental.tune_evaluations {}: tune_mode network searches {} parameters "
                      "and needs at least {} evaluations",
                      so.max_evaluations, x0.size(), least));
    if (so.initial_step >= ex.tune_network_bound)
      throw dkf::InputError(fmt::format(
          "experimental.tune_step {} must be smaller than experimental.tune_network_bound {}",
          so.initial_step, ex.tune_network_bound));
  }
  if (outages && !std::isfinite(mean(scores_of(tr, candidate(x0)))))
    throw dkf::InputError(fmt::format(
        "experimental.tune_objective outages: no training drive has outages of the lengths asked "
        "for ({} s; the study: section of {} plans them)",
        fmt::join(objective_lengths_s, ", "), a.config));
  const dkf::studies::SearchResult r = dkf::studies::minimise(objective, x0, lo, hi, so);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const Candidate start = candidate(r.start.x), best = candidate(r.best.x);
  const std::vector<double> tr_start = scores_of(tr, start), tr_best = scores_of(tr, best);
  const std::vector<double> va_start = scores_of(va, start), va_best = scores_of(va, best);
  fmt::print("dkf motion tune: {} evaluations, {:.1f} s; training {} {:.3f} {} -> {:.3f} {}",
             r.trace.size(), seconds, what, mean(tr_start), unit, mean(tr_best), unit);
  if (!va.empty())
    fmt::print("; validation {:.3f} {} -> {:.3f} {}", mean(va_start), unit, mean(va_best), unit);
  fmt::print("\n");
  dkf::motion::MotionModel m = base;
  m.nhc_calibration = best.nhc;
  m.filter_noise = best.noise;
  if (!best.head.empty()) m.net = dkf::motion::with_deltas(base.net, rows, best.head);
  m.net.metadata[network             ? "motion.network_tuned_on"
                 : tune_filter_noise ? "motion.filter_noise_tuned_on"
                                     : "motion.tuned_on"] =
      outages ? fmt::format("{} drives, outage study medians ({} s)", a.train.size(),
                            fmt::join(objective_lengths_s, ", "))
              : fmt::format("{} drives, mean IMU-only t_rel", a.train.size());
  dkf::io::write_motion_model(a.out, m);
  fmt::print("dkf motion tune: model written to {}\n", a.out);
  if (!a.report.empty()) {
    nlohmann::json trace = nlohmann::json::array();
    // The t_rel keys keep their names (scripts read them); the outage objective has its own.
    const std::string k = outages ? "outage_score_m" : "t_rel_pct";
    for (const auto& p : r.trace)
      trace.push_back(network
                          ? nlohmann::json{{"delta_norm", norm(p.x)}, {"mean_" + k, p.objective}}
                          : nlohmann::json{{"x", p.x}, {"mean_" + k, p.objective}});
    nlohmann::json j = {{"mode", network             ? "network"
                                 : tune_filter_noise ? "filter_noise"
                                 : fixed             ? "fixed"
                                                     : "learned"},
                        {"train", a.train},
                        {"val", a.val},
                        {"evaluations", r.trace.size()},
                        {"seconds", seconds},
                        {"start", calibration_json(start.nhc)},
                        {"best", calibration_json(best.nhc)},
                        {"filter_noise_factors_start", noise_json(start.noise)},
                        {"filter_noise_factors_best", noise_json(best.noise)},
                        {"objective", outages ? "outages" : "t_rel"},
                        {"train_" + k + "_start", finite_or_null(tr_start)},
                        {"train_" + k + "_best", finite_or_null(tr_best)},
                        {"train_mean_" + k + "_start", mean(tr_start)},
                        {"train_mean_" + k + "_best", mean(tr_best)},
                        {"val_" + k + "_start", finite_or_null(va_start)},
                        {"val_" + k + "_best", finite_or_null(va_best)},
                        {"val_mean_" + k + "_start", finite_or_null(mean(va_start))},
                        {"val_mean_" + k + "_best", finite_or_null(mean(va_best))},
                        {"trace", trace}};
    if (outages) j["objective_lengths_s"] = objective_lengths_s;
    if (network) {
      j["network_parameters"] = rows.size();
      j["network_bound"] = ex.tune_network_bound;
      j["head_delta_best"] = best.head;
    }
    if (fixed)
      j["fixed_sigma_mps"] = {std::exp(best.nhc.log_scale(0)), std::exp(best.nhc.log_scale(1))};
    dkf::io::write_file_atomic(a.report, j.dump(2) + "\n");
  }
}

}  // namespace
}  // namespace cmd_motion_tune

namespace dkf::cli {

void add_motion_tune(CLI::App* motion) {
  auto args = std::make_shared<cmd_motion_tune::Args>();
  CLI::App* cmd = motion->add_subcommand(
      "tune",
      "Fit a motion model's lateral/vertical sigma calibration through the filter (mean IMU-only "
      "t_rel over the training drives). The search's research settings are configuration keys "
      "(--set, docs/configuration.md), with their defaults: experimental.tune_mode=learned "
      "(fixed: the fixed constraint's two sigmas; filter_noise: the IMU error model's four "
      "factors; network: the network's own sigma rows), tune_fixed_start_mps=0.3, "
      "tune_network_bound=1, tune_evaluations=60 (network: 400), tune_step=0.5 (network: 0.1), "
      "tune_objective=t_rel (or outages: the outage study's medians), "
      "tune_objective_lengths_s=[30,60]");
  cmd->add_option("-c,--config", args->config, "run configuration (data format, filter options)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--model", args->model, "motion model to calibrate (dkf motion train)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--train", args->train,
                  "drive to tune on: data path, PATH@T0:T1 or @T0:T1 (as dkf motion train); repeat")
      ->required();
  cmd->add_option("--val", args->val, "drive only reported (as --train); repeat");
  cmd->add_option("--reference-solution", args->reference_solution,
                  "a solution.csv over the same data taken as every drive's reference (as dkf "
                  "motion train)")
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--out", args->out, "motion model file to write, with the calibration")
      ->required();
  cmd->add_option("--report", args->report, "also write the search as JSON");
  dkf::cli::add_set_option(cmd, args->sets);
  cmd->callback([args]() { cmd_motion_tune::run(*args); });
}

}  // namespace dkf::cli
