// dkf run: the deep EKF as a streaming filter on new data, with a trained model bridging GNSS
// outages.
#include <fmt/core.h>

#include "cli/commands.hpp"
#include "cli/motion_plugin.hpp"
#include "dkf/learned_step.hpp"
#include "dkf/training.hpp"
#include "eval/ekf_job.hpp"
#include "io/config/config.hpp"
#include "io/model/model_file.hpp"
#include "io/results/results_writer.hpp"

namespace {

struct Args {
  std::string config, data, format, model, out, outages, motion_model;
  bool no_study = false;
};

void run(const Args& a) {
  dkf::io::RunConfig cfg = dkf::io::load_run_config(a.config);
  if (!a.data.empty()) cfg.data.path = a.data;
  if (!a.format.empty()) cfg.data.format = a.format;
  if (!a.out.empty()) cfg.output_dir = a.out;
  if (!a.outages.empty()) cfg.run.outages.list = dkf::io::parse_outage_list(a.outages, "--outages");
  if (a.no_study) cfg.study.enabled = false;
  auto model =
      std::make_shared<const dkf::learn::SequenceModel<float>>(dkf::io::read_model_file(a.model));
  int T = 0;
  const dkf::deep::FeatureOptions f = dkf::deep::features_from_metadata(*model, T);
  const dkf::Dataset ds = dkf::io::load_dataset(cfg.data);
  dkf::cli::print_notes(ds);
  fmt::print("dkf run: {} with model {} ({}, T = {}, trained on: {})\n", ds.name, a.model,
             dkf::learn::to_string(model->spec().cell), T,
             model->metadata.count("training_data") ? model->metadata.at("training_data") : "?");
  const dkf::eval::StudyPlan& plan = cfg.study;
  // The learned motion measurements beside the modelling step (motion: section or option).
  dkf::cli::set_motion_model(cfg, a.motion_model);
  const dkf::cli::MotionFactory make_motion = dkf::cli::learned_motion(cfg, ds);
  const auto res = dkf::eval::run_ekf_job(
      ds, cfg.run, plan, [&]() { return std::make_unique<dkf::deep::LearnedStep>(model, f, T); },
      make_motion);
  dkf::io::RunDescription desc;
  desc.dataset = ds.name;
  desc.kfgins = cfg.output_kfgins;
  desc.notes = ds.notes;
  desc.gps_origin_s = dkf::io::gps_time_origin(cfg.data, ds);
  desc.config_file = a.config;
  desc.command_line = dkf::cli::command_line();
  desc.outage_windows = cfg.run.outages.windows(res.records.empty() ? 0.0 : res.records.back().t_s);
  desc.filter_name = "deep EKF";
  desc.motion_csv = cfg.motion || cfg.run.nhc_sigma_mps > 0.0;
  if (cfg.motion)
    desc.motion_source = "learned " + cfg.motion->model.string();
  else if (cfg.run.nhc_sigma_mps > 0.0)
    desc.motion_source = fmt::format("fixed NHC sigma {} m/s", cfg.run.nhc_sigma_mps);
  dkf::io::write_results(cfg.output_dir, res, desc);
  fmt::print("\n{}\nResults in {}/\n", dkf::io::summary_text(res, desc), cfg.output_dir.string());
}

dkf::cli::RegisterCommand reg([](CLI::App& app) {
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
      ->check(CLI::ExistingFile);
  cmd->add_flag("--no-study", a->no_study, "skip the outage study");
  cmd->callback([a]() { run(*a); });
});

}  // namespace
