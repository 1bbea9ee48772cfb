// dkf train: learn the modelling step on a data set (EKF posteriors while GNSS is available) and
// save it.
#include <fmt/core.h>

#include <filesystem>

#include "app/config/deep_config.hpp"
#include "app/data/load_dataset.hpp"
#include "cli/commands.hpp"
#include "common/error.hpp"
#include "dkf/training.hpp"
#include "dkf/training_data.hpp"
#include "io/model/model_file.hpp"
#include "pipeline/job.hpp"

namespace cmd_train {
namespace {

struct Args {
  std::vector<std::string> data;
  std::string config, format, model, checkpoint, variant;
  double until_s = -1.0;
  bool resume = false, quiet = false;
  int threads = 1;
  std::vector<std::string> sets;
};

void run(const Args& a) {
  const std::vector<dkf::app::ConfigOverride> overrides = dkf::app::parse_set_options(a.sets);
  dkf::app::RunConfig cfg = dkf::app::load_run_config(a.config, overrides);
  const dkf::app::DeepConfig deep = dkf::app::load_deep_config(a.config, overrides);
  if (!a.format.empty()) cfg.data.format = a.format;
  std::vector<std::filesystem::path> paths;
  for (const auto& d : a.data) paths.emplace_back(d);
  if (paths.empty()) paths.push_back(cfg.data.path);
  const dkf::deep::Variant* v = &deep.variants.front();
  if (!a.variant.empty()) {
    v = nullptr;
    for (const auto& x : deep.variants)
      if (x.name == a.variant) v = &x;
    if (!v)
      throw dkf::InputError(
          fmt::format("--variant: '{}' is not a variant of {}", a.variant, a.config));
  }
  dkf::deep::ModelOptions mo = v->model;
  mo.trainer.threads = std::max(mo.trainer.threads, a.threads);
  // E step on each data set: the EKF with GNSS throughout (the configuration's outages are not
  // applied); the last validation_fraction of each set validates. Windows never span two sets.
  std::vector<dkf::Dataset> data;
  for (const auto& p : paths) {
    dkf::io::DataConfig dc = cfg.data;
    dc.path = p;
    data.push_back(dkf::app::load_dataset(cfg, dc));
    dkf::cli::print_notes(data.back());
  }
  std::vector<const dkf::Dataset*> sets;
  for (const auto& ds : data) sets.push_back(&ds);
  const dkf::deep::TrainingData td = dkf::deep::collect_training_data(
      sets, cfg.run, v->features, deep.split.validation_fraction, a.until_s);
  for (const auto& p : td.parts)
    fmt::print("dkf train: {}: training on {:.1f}..{:.1f} s, validating on {:.1f}..{:.1f} s\n",
               p.dataset, p.t_begin_s, p.t_split_s, p.t_split_s, p.t_end_s);
  fmt::print("dkf train: variant {}\n", v->name);

  dkf::deep::TrainHooks hooks;
  if (!a.quiet)
    hooks.on_progress = [](const dkf::learn::EpochReport& e) {
      fmt::print("  {}\n", dkf::learn::progress_line(e));
    };
  std::optional<dkf::learn::SequenceModel<float>> resume_model;
  std::optional<dkf::learn::TrainerState<float>> resume_state;
  if (!a.checkpoint.empty()) {
    hooks.on_epoch_end = [&](const dkf::learn::EpochReport&,
                             const dkf::learn::SequenceModel<float>& m,
                             const dkf::learn::TrainerState<float>& st) {
      dkf::io::write_model_file(a.checkpoint + ".model", m);
      dkf::io::write_trainer_state_file(a.checkpoint + ".state", st);
    };
    if (a.resume) {
      resume_model = dkf::io::read_model_file(a.checkpoint + ".model");
      resume_state = dkf::io::read_trainer_state_file(a.checkpoint + ".state");
      hooks.resume_model = &*resume_model;
      hooks.resume_state = &*resume_state;
      fmt::print("  resuming from {}.model/.state at epoch {}\n", a.checkpoint,
                 resume_state->next_epoch + 1);
    }
  } else if (a.resume) {
    throw dkf::InputError("--resume needs --checkpoint");
  }
  auto out = dkf::deep::train_model(td.train, td.val, v->features, mo, hooks);
  out.model->metadata["training_data"] = td.description();
  out.model->metadata["variant"] = v->name;
  dkf::io::write_model_file(a.model, *out.model);
  fmt::print("dkf train: {} windows, {:.1f} s, best validation loss {:.4g}; model written to {}\n",
             out.train_windows, out.seconds, out.history.best_val_loss, a.model);
}

dkf::cli::RegisterCommand reg("train", [](CLI::App& app) {
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "train",
      "Learn the deep Kalman filter's modelling step from the EKF's posterior error "
      "states on a data set (GNSS available throughout) and save the model.");
  cmd->add_option("-c,--config", a->config, "YAML configuration with a deep: section")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-m,--model", a->model, "model file to write")->required();
  cmd->add_option("--variant", a->variant, "which deep.variants entry (default: the first)");
  cmd->add_option("-d,--data", a->data,
                  "data path(s), override data.path; repeat to train on several drives");
  cmd->add_option("--format", a->format, "kitti_oxts | kitti_csv | dkf_csv");
  cmd->add_option("--until", a->until_s, "train only on t < this (s); the rest stays unseen");
  cmd->add_option("--checkpoint", a->checkpoint,
                  "write PATH.model and PATH.state after every epoch");
  cmd->add_flag("--resume", a->resume, "continue an interrupted training from --checkpoint");
  cmd->add_option("--threads", a->threads, "training threads");
  cmd->add_flag("-q,--quiet", a->quiet, "no per-epoch progress");
  dkf::cli::add_set_option(cmd, a->sets);
  cmd->callback([a]() { run(*a); });
});

}  // namespace
}  // namespace cmd_train
