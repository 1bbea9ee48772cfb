// dkf simulate: a simulated drive with exact truth, in the project's data-set format.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "app/config/profile_reader.hpp"
#include "cli/commands.hpp"
#include "common/error.hpp"
#include "eval/filter_check.hpp"
#include "io/formats/dkf_csv.hpp"
#include "io/formats/sim_writer.hpp"
#include "sim/simulate.hpp"

namespace cmd_simulate {
namespace {

struct Options {
  std::string config;
  std::string out;
  long long seed = -1;
  double duration_s = 0.0;
  std::string outage_eval;  // "10,30,60"
  double outage_first_s = 180.0;
  double outage_every_s = 120.0;
};

std::vector<double> parse_lengths(const std::string& text) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || !(x > 0.0))
      throw dkf::InputError(
          fmt::format("--outage-eval: '{}' is not a positive length in seconds", item));
    v.push_back(x);
  }
  if (v.empty()) throw dkf::InputError("--outage-eval: expected lengths in seconds, e.g. 10,30,60");
  return v;
}

struct Row {
  double len_s;
  std::size_t n;
  double rms_h_m, max_h_m;
  Eigen::Vector2d mean_ne_m;
  double predicted_rms_h_m;  ///< from the filter's covariance: sqrt(mean(P_nn + P_ee))
  double mean_nees_h;        ///< horizontal NEES, 2 for a consistent filter
};

/// The EKF (with the filter model that matches the simulator's white noise and Gauss-Markov terms)
/// over the drive with GNSS withheld for len seconds every outage_every_s: horizontal error at each
/// outage's end.
Row outage_row(const dkf::sim::SimConfig& cfg, const dkf::sim::SimResult& r, double len,
               const Options& o) {
  dkf::filter::EkfOptions ekf = dkf::eval::every_fix_ekf();
  ekf.imu = dkf::eval::matching_filter_model(cfg.imu);
  ekf.lever_arm_b_m = cfg.gnss.lever_arm_b_m;
  std::vector<dkf::sim::Outage> outages;
  const double end = r.data.reference.back().t_s;
  for (double t = o.outage_first_s; t + len < end; t += std::max(o.outage_every_s, len + 60.0))
    outages.push_back({t, len});
  Row row{len, outages.size(), 0.0, 0.0, Eigen::Vector2d::Zero(), 0.0, 0.0};
  if (outages.empty()) return row;
  const auto res = dkf::eval::run_outage_check(r.data, r.data.reference.front(), ekf, outages);
  for (const auto& x : res) {
    const double h = x.dp_end_m.head<2>().norm();
    row.rms_h_m += h * h;
    row.max_h_m = std::max(row.max_h_m, h);
    row.mean_ne_m += x.dp_end_m.head<2>();
    const Eigen::Matrix2d P = x.P_pos_m2.topLeftCorner<2, 2>();
    row.predicted_rms_h_m += P.trace();
    row.mean_nees_h += x.dp_end_m.head<2>().dot(P.ldlt().solve(x.dp_end_m.head<2>()));
  }
  row.predicted_rms_h_m = std::sqrt(row.predicted_rms_h_m / res.size());
  row.mean_nees_h /= static_cast<double>(res.size());
  row.rms_h_m = std::sqrt(row.rms_h_m / res.size());
  row.mean_ne_m /= static_cast<double>(res.size());
  return row;
}

void print_outage_table(const dkf::sim::SimConfig& cfg, const dkf::sim::SimResult& r,
                        const Options& o) {
  const auto lengths = parse_lengths(o.outage_eval);
  std::vector<std::pair<std::string, dkf::sim::SimConfig>> cases{{"as configured", cfg}};
  if (cfg.thermal.enabled) {
    dkf::sim::SimConfig off = cfg;
    off.thermal.enabled = false;
    cases.emplace_back("thermal error off (control)", off);
  }
  fmt::print(
      "\nEKF outage errors on '{}' (seed {}): filter model = the simulator's white noise + "
      "Gauss-Markov terms; outages from {:.0f} s every {:.0f} s (at least length + 60 s apart)\n",
      cfg.name, cfg.seed, o.outage_first_s, o.outage_every_s);
  fmt::print(
      "| case | outage s | n | RMS horizontal m | max horizontal m | mean north m | mean east m | "
      "EKF's own RMS m | horizontal NEES (2 if consistent) |\n");
  fmt::print("|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& [label, c] : cases) {
    const dkf::sim::SimResult rr = (&c == &cases.front().second) ? r : dkf::sim::simulate(c);
    for (double len : lengths) {
      const Row row = outage_row(c, rr, len, o);
      fmt::print("| {} | {:.0f} | {} | {:.2f} | {:.2f} | {:+.2f} | {:+.2f} | {:.2f} | {:.1f} |\n",
                 label, len, row.n, row.rms_h_m, row.max_h_m, row.mean_ne_m.x(), row.mean_ne_m.y(),
                 row.predicted_rms_h_m, row.mean_nees_h);
    }
  }
}

dkf::cli::RegisterCommand reg("simulate", [](CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Simulate a drive (motion profile, IMU errors, temperature, GNSS) with exact truth and write "
      "it as a dkf data set: imu.csv, gnss.csv, truth.csv, and hidden.csv (the true biases and "
      "temperature). "
      "See docs/simulator.md.");
  cmd->add_option("-c,--config", o->config, "simulation configuration (YAML, config/sim/*.yaml)")
      ->required();
  cmd->add_option("-o,--out", o->out, "output folder (created)");
  cmd->add_option("--seed", o->seed, "overrides the configuration's seed");
  cmd->add_option("--duration", o->duration_s, "overrides the configuration's duration, s");
  cmd->add_option("--outage-eval", o->outage_eval,
                  "also run the EKF with GNSS outages of these lengths (s, comma-separated) and "
                  "print the errors at "
                  "their ends (with the thermal error switched off as a control, if it is on)");
  cmd->add_option("--outage-first", o->outage_first_s, "first outage start, s")
      ->capture_default_str();
  cmd->add_option("--outage-every", o->outage_every_s, "outage spacing, s")->capture_default_str();
  cmd->callback([o]() {
    if (o->out.empty() && o->outage_eval.empty())
      throw dkf::InputError("simulate: give --out and/or --outage-eval");
    dkf::sim::SimConfig cfg = dkf::app::load_sim_config(o->config);
    if (o->seed >= 0) cfg.seed = static_cast<std::uint64_t>(o->seed);
    if (o->seed < -1) throw dkf::InputError("--seed: must not be negative");
    if (o->duration_s < 0.0) throw dkf::InputError("--duration: must be positive");
    if (o->duration_s > 0.0) cfg.duration_s = o->duration_s;
    const dkf::sim::SimResult r = dkf::sim::simulate(cfg);
    if (!o->out.empty()) {
      dkf::io::write_dataset_csv(r.data, o->out);
      dkf::io::write_hidden_csv(r.trace, std::filesystem::path(o->out) / "hidden.csv");
    }
    double tmin = 1e9, tmax = -1e9;
    for (const auto& t : r.trace)
      if (!std::isnan(t.temperature_C))
        tmin = std::min(tmin, t.temperature_C), tmax = std::max(tmax, t.temperature_C);
    fmt::print("{}: {:.1f} s, {} IMU records at {:g} Hz, {} GNSS fixes, seed {}{}{}\n", cfg.name,
               r.data.reference.back().t_s, r.data.imu.size(), cfg.imu_rate_hz, r.data.gnss.size(),
               cfg.seed,
               tmax >= tmin ? fmt::format(", temperature {:.1f} .. {:.1f} C", tmin, tmax) : "",
               o->out.empty() ? "" : fmt::format("; written to {}", o->out));
    if (!o->outage_eval.empty()) print_outage_table(cfg, r, *o);
  });
});

}  // namespace
}  // namespace cmd_simulate
