// dkf run: the deep EKF as a streaming filter on new data, with a trained model bridging GNSS
// outages: the same streaming pass into a results folder as dkf ekf (cli/results_run.hpp).
#include <fmt/core.h>

#include "app/config/config.hpp"
#include "cli/commands.hpp"
#include "cli/motion_plugin.hpp"
#include "cli/results_run.hpp"
#include "dkf/learned_step.hpp"
#include "dkf/training.hpp"
#include "io/model/model_file.hpp"

namespace cmd_run {
namespace {

struct Args {
  std::string config, data, format, model, out, outages, motion_model;
  bool no_study = false;
  std::vector<std::string> sets;
};

void run(const Args& a) {
  dkf::app::RunConfig cfg =
      dkf::app::load_run_config(a.config, dkf::app::parse_set_options(a.sets));
  if (!a.data.empty()) cfg.data.path = a.data;
  if (!a.format.empty()) cfg.data.format = a.format;
  if (!a.out.empty()) cfg.output_dir = a.out;
  if (!a.outages.empty())
    cfg.run.filter.outages.list = dkf::app::parse_outage_list(a.outages, "--outages");
  if (a.no_study) cfg.study.enabled = false;
  auto model =
      std::make_shared<const dkf::learn::SequenceModel<float>>(dkf::io::read_model_file(a.model));
  int T = 0;
  const dkf::deep::FeatureOptions f = dkf::deep::features_from_metadata(*model, T);
  fmt::print("dkf run: model {} ({}, T = {}, trained on: {})\n", a.model,
             dkf::learn::to_string(model->spec().cell), T,
             model->metadata.count("training_data") ? model->metadata.at("training_data") : "?");
  // The learned motion measurements beside the modelling step (motion: section or option).
  dkf::cli::set_motion_model(cfg, a.motion_model);
  dkf::cli::FolderRun run;
  run.command = "dkf run";
  run.config_file = a.config;
  run.filter_name = "deep EKF";
  run.make_step = [model, f, T]() { return std::make_unique<dkf::deep::LearnedStep>(model, f, T); };
  dkf::cli::run_to_results_folder(cfg, run);
}

dkf::cli::RegisterCommand reg("run", [](CLI::App& app) {
  auto a = std::make_shared<Args>();
  CLI::App* cmd =
      app.add_subcommand("run",
                         "Run the deep EKF on a data set as a streaming filter: the EKF, with the "
                         "trained modelling step "
                         "replacing its prior during GNSS outages. Same outputs as 'dkf ekf'.");
  cmd->add_option("-c,--config", a->config, "YAML configuration (the keys of dkf ekf)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-m,--model", a->model, "model written by dkf train")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-d,--data", a->data, "data path, overrides data.path");
  cmd->add_option("--format", a->format, "kitti_oxts | kitti_csv | dkf_csv");
  cmd->add_option("-o,--out", a->out, "results folder, overrides output.dir");
  cmd->add_option("--outages", a->outages, "GNSS outages start_s:length_s[,...]");
  cmd->add_option("--motion-model", a->motion_model,
                  "learned motion measurements beside the modelling step (dkf motion train)")
      ->check(dkf::cli::motion_model_check());
  cmd->add_flag("--no-study", a->no_study, "skip the outage study");
  dkf::cli::add_set_option(cmd, a->sets);
  cmd->callback([a]() { run(*a); });
});

}  // namespace
}  // namespace cmd_run
