// dkf motion train: learn vehicle-motion pseudo-measurements (zero lateral/vertical velocity with
// learned sigmas, forward speed, stops) from raw IMU windows over several drives, supervised by
// their reference solutions; saves a motion model for the motion: section of a run.
#include <fmt/core.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "app/config/config.hpp"
#include "cli/commands.hpp"
#include "cli/motion_drives.hpp"
#include "common/error.hpp"
#include "io/common/atomic_file.hpp"
#include "io/model/motion_model_file.hpp"
#include "io/results/solution_reader.hpp"
#include "motion/motion_training.hpp"
#include "pipeline/job.hpp"

namespace cmd_motion {
namespace {

struct Args {
  std::string config, model, report, reference_solution;
  std::vector<std::string> train_targets, val_targets;
  std::vector<std::string> train, val;
  std::string layers = "32:5:1,32:5:3";
  int epochs = 30, patience = 6, chunk = 500, batch = 16;
  double lr = 1e-3, dropout = 0.0;
  std::uint64_t seed = 1;
  bool estimate_frame = true;
  std::vector<std::string> sets;
};

std::vector<dkf::learn::ConvLayerSpec> parse_layers(const std::string& text) {
  std::vector<dkf::learn::ConvLayerSpec> out;
  std::size_t p = 0;
  while (p <= text.size()) {
    const std::size_t q = std::min(text.find(',', p), text.size());
    const std::string item = text.substr(p, q - p);
    dkf::learn::ConvLayerSpec l;
    char c1 = 0, c2 = 0;
    int used = 0;
    if (std::sscanf(item.c_str(), "%d%c%d%c%d%n", &l.channels, &c1, &l.kernel, &c2, &l.dilation,
                    &used) != 5 ||
        c1 != ':' || c2 != ':' || used != static_cast<int>(item.size()))
      throw dkf::InputError(
          fmt::format("--layers: '{}' is not channels:kernel:dilation (e.g. 32:5:1,32:5:3)", item));
    out.push_back(l);
    p = q + 1;
  }
  return out;
}

struct Drive {
  dkf::Dataset ds;
  std::vector<dkf::ImuSample> imu;
  double rate_hz = 0.0;
};

Drive load_drive(const dkf::app::RunConfig& cfg, const std::string& spec,
                 const std::string& reference_solution, const std::string& option) {
  Drive d;
  d.ds = dkf::cli::load_motion_drive(cfg, spec, reference_solution, option).ds;
  dkf::filter::TimeReport rep;
  d.imu = dkf::pipeline::prepare_imu(d.ds, cfg.run, rep);
  d.rate_hz = rep.median_dt_s > 0.0 ? 1.0 / rep.median_dt_s : 0.0;
  return d;
}

void run(const Args& a) {
  const dkf::app::RunConfig cfg =
      dkf::app::load_run_config(a.config, dkf::app::parse_set_options(a.sets));
  if (a.train.empty()) throw dkf::InputError("dkf motion train: give at least one --train drive");
  std::vector<Drive> tr, va;
  for (const auto& p : a.train) tr.push_back(load_drive(cfg, p, a.reference_solution, "--train"));
  for (const auto& p : a.val) va.push_back(load_drive(cfg, p, a.reference_solution, "--val"));
  // Targets from another solution of each drive (e.g. the GNSS-aided filter's own): what the
  // network then learns is the constraint's misfit in that solution, not in the reference.
  const auto retarget = [](std::vector<Drive>& drives, const std::vector<std::string>& files,
                           const char* option, const char* drive_option) {
    if (files.empty()) return;
    if (files.size() != drives.size())
      throw dkf::InputError(fmt::format("{}: give one per {} drive, in their order ({} for {})",
                                        option, drive_option, files.size(), drives.size()));
    for (std::size_t i = 0; i < drives.size(); ++i) {
      drives[i].ds.reference = dkf::io::read_solution_csv(files[i]);
      drives[i].ds.reference_has_attitude = drives[i].ds.reference_has_velocity = true;
    }
  };
  retarget(tr, a.train_targets, "--train-target", "--train");
  retarget(va, a.val_targets, "--val-target", "--val");
  const double rate = tr.front().rate_hz;
  for (const auto* set : {&tr, &va})
    for (const Drive& d : *set)
      if (std::abs(d.rate_hz - rate) > 0.1 * rate)
        throw dkf::InputError(fmt::format(
            "dkf motion train: {} is {:.4g} Hz but {} is {:.4g} Hz: a motion model is trained "
            "for one IMU rate",
            d.ds.name, d.rate_hz, tr.front().ds.name, rate));

  // The vehicle frame from the training drives' reference only.
  std::vector<const dkf::Dataset*> sets;
  for (const Drive& d : tr) sets.push_back(&d.ds);
  dkf::filter::VehicleFrame vf;
  if (a.estimate_frame) vf.C_bv = dkf::motion::estimate_C_bv(sets);
  const Eigen::Vector3d rpy = dkf::euler_from_dcm(vf.C_bv.transpose()) * 180.0 / M_PI;
  fmt::print(
      "dkf motion train: vehicle frame from the training drives: IMU roll {:.3f}, pitch "
      "{:.3f}, yaw {:.3f} deg in the vehicle\n",
      rpy.x(), rpy.y(), rpy.z());
  // The constrained point: the configuration's motion.lever_arm_m when it gives one, else (asked
  // for) the forward offset the training drives' turns show (motion/motion_data.hpp), else the IMU.
  if (cfg.motion && cfg.motion->use.lever_b_m) {
    vf.lever_b_m = *cfg.motion->use.lever_b_m;
    fmt::print("dkf motion train: constrained point from motion.lever_arm_m\n");
  } else if (cfg.experimental.train_estimate_lever) {
    std::vector<dkf::motion::LeverDrive> ld;
    for (const Drive& d : tr) ld.push_back({&d.ds, &d.imu});
    const double d_m = dkf::motion::estimate_forward_lever_m(ld, vf.C_bv);
    vf.lever_b_m = vf.C_bv.transpose() * Eigen::Vector3d(d_m, 0.0, 0.0);
    fmt::print(
        "dkf motion train: constrained point {:.3f} m ahead of the IMU (the training drives' "
        "turns)\n",
        d_m);
  }

  dkf::motion::MotionDataOptions mdo;
  mdo.max_gap_s = cfg.run.filter.max_imu_gap_s;
  if (cfg.experimental.train_estimate_attitude_lead) {
    mdo.attitude_lead_s = dkf::motion::estimate_attitude_lead_s(sets, vf.C_bv);
    fmt::print(
        "dkf motion train: the reference's attitude leads its velocity by {:.0f} ms (the training "
        "drives); the targets take the attitude that much earlier\n",
        mdo.attitude_lead_s * 1000.0);
  }
  std::vector<dkf::motion::MotionData> mtr, mva;
  for (const Drive& d : tr) mtr.push_back(dkf::motion::build_motion_data(d.ds, d.imu, vf, mdo));
  for (const Drive& d : va) mva.push_back(dkf::motion::build_motion_data(d.ds, d.imu, vf, mdo));

  dkf::motion::MotionTrainOptions o;
  o.net.layers = parse_layers(a.layers);
  o.net.dropout = a.dropout;
  o.augment.gyro_bias_radps = cfg.experimental.train_augment_gyro_bias_radps;
  o.augment.acc_bias_mps2 = cfg.experimental.train_augment_acc_bias_mps2;
  o.augment.gyro_noise_radps = cfg.experimental.train_augment_gyro_noise_radps;
  o.augment.acc_noise_mps2 = cfg.experimental.train_augment_acc_noise_mps2;
  o.epochs = a.epochs;
  o.patience = a.patience;
  o.chunk_outputs = a.chunk;
  o.batch = a.batch;
  o.learning_rate = a.lr;
  o.seed = a.seed;
  dkf::motion::MotionTrainReport rep;
  dkf::motion::MotionModel m = dkf::motion::train_motion_model(mtr, mva, vf, rate, o, &rep);
  std::string names;
  for (const Drive& d : tr) names += (names.empty() ? "" : ",") + d.ds.name;
  for (char& c : names)
    if (c == ' ') c = '_';
  m.net.metadata["training_data"] = names;
  dkf::io::write_motion_model(a.model, m);
  for (std::size_t e = 0; e < rep.train_loss.size(); ++e)
    fmt::print(
        "  epoch {:2d}: training loss {:.4f}, validation loss {:.4f} (lateral {:.3f}, vertical "
        "{:.3f}, speed {:.3f}, stops {:.3f}){}\n",
        e + 1, rep.train_loss[e], rep.val_loss[e], rep.val_parts[e][0], rep.val_parts[e][1],
        rep.val_parts[e][2], rep.val_parts[e][3],
        static_cast<int>(e) == rep.best_epoch ? "  (kept)" : "");
  fmt::print(
      "dkf motion train: {} parameters, receptive field {} records, {} training and {} "
      "validation records, {:.1f} s; model written to {}\n",
      rep.parameters, m.net.receptive_field(), rep.train_records, rep.val_records, rep.seconds,
      a.model);
  if (!a.report.empty()) {
    nlohmann::json j = {{"train", a.train},
                        {"val", a.val},
                        {"imu_rate_hz", rate},
                        {"lever_b_m", {vf.lever_b_m.x(), vf.lever_b_m.y(), vf.lever_b_m.z()}},
                        {"attitude_lead_s", mdo.attitude_lead_s},
                        {"augment",
                         {{"gyro_bias_radps", o.augment.gyro_bias_radps},
                          {"acc_bias_mps2", o.augment.acc_bias_mps2},
                          {"gyro_noise_radps", o.augment.gyro_noise_radps},
                          {"acc_noise_mps2", o.augment.acc_noise_mps2}}},
                        {"layers", a.layers},
                        {"parameters", rep.parameters},
                        {"receptive_field", m.net.receptive_field()},
                        {"train_loss", rep.train_loss},
                        {"val_loss", rep.val_loss},
                        {"best_epoch", rep.best_epoch + 1},
                        {"best_val_loss", rep.best_val_loss},
                        {"train_records", rep.train_records},
                        {"val_records", rep.val_records},
                        {"seconds", rep.seconds},
                        {"vehicle_frame_rpy_deg", {rpy.x(), rpy.y(), rpy.z()}}};
    dkf::io::write_file_atomic(a.report, j.dump(2) + "\n");
  }
}

dkf::cli::RegisterCommand reg("motion", [](CLI::App& app) {
  CLI::App* motion = app.add_subcommand("motion",
                                        "Learned vehicle-motion measurements (docs/motion.md): "
                                        "train a model, tune it through the filter");
  motion->require_subcommand(1);
  auto args = std::make_shared<Args>();
  CLI::App* cmd = motion->add_subcommand(
      "train",
      "Train a motion model on several drives (supervised by their reference solutions); "
      "validation drives choose the epoch");
  cmd->add_option("-c,--config", args->config,
                  "run configuration giving the data format and filter options of the drives")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--train", args->train,
                  "training drive: data path, PATH@T0:T1 (a time window, s) or @T0:T1 (a window of "
                  "the configuration's data); repeat for several")
      ->required();
  cmd->add_option("--val", args->val, "validation drive for early stopping (as --train); repeat");
  cmd->add_option("--reference-solution", args->reference_solution,
                  "a solution.csv over the same data and configuration (e.g. dkf ekf with GNSS "
                  "throughout) taken as the reference of every drive: for data whose reference "
                  "has no attitude")
      ->check(CLI::ExistingFile);
  cmd->add_option(
         "--train-target", args->train_targets,
         "a solution.csv of the --train drive in the same place (repeat, in order) whose "
         "velocity and attitude give that drive's targets instead of its reference (e.g. "
         "dkf ekf with GNSS throughout: the network then learns the constraint's misfit in "
         "the filter)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--val-target", args->val_targets, "as --train-target, for the --val drives")
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--model", args->model, "motion model file to write")->required();
  cmd->add_option("--report", args->report, "also write the training log as JSON");
  cmd->add_option("--layers", args->layers,
                  "convolutions as channels:kernel:dilation[,...] (AI-IMU's: 32:5:1,32:5:3)");
  cmd->add_option("--epochs", args->epochs, "training epochs at most")->check(dkf::cli::kPositive);
  cmd->add_option("--patience", args->patience, "epochs without a better validation loss")
      ->check(dkf::cli::kPositive);
  cmd->add_option("--chunk", args->chunk, "records scored per training sequence")
      ->check(dkf::cli::kPositive);
  cmd->add_option("--batch", args->batch, "sequences per step")->check(dkf::cli::kPositive);
  cmd->add_option("--lr", args->lr, "Adam learning rate")->check(dkf::cli::kPositive);
  cmd->add_option("--dropout", args->dropout, "dropout after each convolution (training only)")
      ->check(CLI::Range(0.0, 0.9));
  cmd->add_option("--seed", args->seed, "initialisation and shuffling seed");
  cmd->add_flag("!--no-vehicle-frame", args->estimate_frame,
                "take the IMU's axes as the vehicle's instead of estimating the rotation");
  dkf::cli::add_set_option(cmd, args->sets);
  cmd->callback([args]() { run(*args); });
  dkf::cli::add_motion_tune(motion);
});

}  // namespace
}  // namespace cmd_motion
