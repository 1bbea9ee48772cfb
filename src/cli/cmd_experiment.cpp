// dkf experiment: the deep Kalman filter against the EKF on one drive (train on its first part,
// test on the rest): the paper's one-step-ahead protocol and true GNSS outages. Writes a report
// folder.
#include <fmt/core.h>

#include "app/config/deep_config.hpp"
#include "app/data/load_dataset.hpp"
#include "cli/commands.hpp"
#include "io/results/deep_report.hpp"

namespace cmd_experiment {
namespace {

struct Args {
  std::string config;
  std::string data;
  std::string format;
  std::string out;
  int threads = 1;
  bool quiet = false;
  std::vector<std::string> sets;
};

void run(const Args& a) {
  const std::vector<dkf::app::ConfigOverride> sets = dkf::app::parse_set_options(a.sets);
  dkf::app::RunConfig cfg = dkf::app::load_run_config(a.config, sets);
  const dkf::app::DeepConfig deep = dkf::app::load_deep_config(a.config, sets);
  if (!a.data.empty()) cfg.data.path = a.data;
  if (!a.format.empty()) cfg.data.format = a.format;
  if (!a.out.empty()) cfg.output_dir = a.out;
  std::vector<dkf::deep::Variant> variants = deep.variants;
  for (auto& v : variants) v.model.trainer.threads = std::max(v.model.trainer.threads, a.threads);
  const dkf::Dataset ds = dkf::app::load_dataset(cfg);
  dkf::cli::print_notes(ds);
  fmt::print("dkf experiment: {} ({} IMU records), {} variant(s)\n", ds.name, ds.imu.size(),
             variants.size());
  const auto progress = [&](const std::string& name, const dkf::learn::EpochReport& e) {
    if (!a.quiet) fmt::print("  [{}] {}\n", name, dkf::learn::progress_line(e));
  };
  const auto res = dkf::deep::run_deep_job(ds, cfg.run, deep.split, variants, progress);
  dkf::io::write_deep_report(cfg.output_dir, res, ds.name, a.config, dkf::cli::command_line());
  fmt::print("\n{}\n", dkf::io::deep_summary_text(res, ds.name));
  fmt::print(
      "Report in {}/ (summary.md, summary.json, outages.csv, one_step_windows.csv, "
      "training_history.csv, "
      "models/)\nPlots: /usr/bin/python3 tools/plot_experiment.py {}\n",
      cfg.output_dir.string(), cfg.output_dir.string());
}

dkf::cli::RegisterCommand reg("experiment", [](CLI::App& app) {
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("experiment",
                                     "Deep EKF against EKF on one drive: train the modelling step "
                                     "on the first part's EKF posteriors, test on the "
                                     "rest (one step ahead as in the paper, and in true GNSS "
                                     "outages). Configuration: the keys of 'dkf ekf' plus "
                                     "a deep: section (docs/dkf.md).");
  cmd->add_option("-c,--config", a->config, "YAML configuration (config/experiments/)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-d,--data", a->data, "data path, overrides data.path");
  cmd->add_option("--format", a->format, "kitti_oxts | kitti_csv | dkf_csv");
  cmd->add_option("-o,--out", a->out, "report folder, overrides output.dir");
  cmd->add_option("--threads", a->threads,
                  "training threads (results are reproducible for a given count)");
  cmd->add_flag("-q,--quiet", a->quiet, "no per-epoch progress");
  dkf::cli::add_set_option(cmd, a->sets);
  cmd->callback([a]() { run(*a); });
});

}  // namespace
}  // namespace cmd_experiment
