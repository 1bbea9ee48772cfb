#include "cli/results_run.hpp"

#include <fmt/core.h>
#include <fmt/ranges.h>

#include <optional>

#include "app/data/load_dataset.hpp"
#include "cli/commands.hpp"
#include "io/formats/dataset_source.hpp"
#include "io/formats/stream_sources.hpp"
#include "io/results/results_writer.hpp"
#include "pipeline/prepare/gnss_faults.hpp"
#include "pipeline/run.hpp"
#include "pipeline/sink_thread.hpp"

namespace dkf::cli {

pipeline::JobResult run_to_results_folder(const app::RunConfig& cfg, const FolderRun& run) {
  // Streamed from the files when the format allows and nothing needs the whole data set (an
  // align: estimate); otherwise read first.
  io::SourceOpener open = app::stream_opener(cfg);
  std::optional<Dataset> whole;
  if (!open) {
    whole = app::load_dataset(cfg);
    open = io::dataset_opener(*whole);
  }
  // The planning pass (time tags only): the screening report, the reference's span, the epochs.
  const pipeline::SourcePlan sp = pipeline::scan_source(*open(true), cfg.run);
  const std::unique_ptr<io::RecordSource> src = open(false);
  const io::SourceInfo& info = src->info();
  fmt::print("{}: {}: {} IMU records, {} GNSS fixes, {:.1f} s\n", run.command, info.name,
             sp.imu_records, sp.gnss_fixes,
             sp.imu_records == 0 ? 0.0 : sp.last_imu_t_s - sp.first_imu_t_s);
  print_notes(info);
  // The model's rate is checked against the prepared epochs' median interval: the planning pass
  // knows it, so a learned motion model needs no whole data set.
  MotionFactory make_motion = run.motion_override;
  pipeline::Options run_options = cfg.run;
  motion::FilterNoiseCalibration filter_noise;
  if (cfg.motion) {
    const double rate_hz = sp.median_epoch_dt_s > 0.0 ? 1.0 / sp.median_epoch_dt_s : 0.0;
    make_motion = learned_motion(cfg, rate_hz, info.name, &filter_noise);
    fmt::print("{}: learned motion measurements from {}\n", run.command,
               cfg.motion->model.string());
    filter_noise.apply(run_options.filter);
  }
  if (cfg.motion_adapt.enabled) {
    make_motion =
        motion::with_adaptation(make_motion, cfg.motion_adapt, cfg.run.filter.nhc_sigma_mps);
    fmt::print("{}: motion measurements adapted online while GNSS is available (motion_adapt)\n",
               run.command);
  }
  if (cfg.run.imu_only) fmt::print("{}: IMU only (no GNSS fix is used)\n", run.command);
  io::RunDescription desc;
  desc.dataset = info.name;
  if (!run.filter_name.empty()) desc.filter_name = run.filter_name;
  desc.kfgins = cfg.output_kfgins;
  desc.notes = info.notes;
  if (!filter_noise.identity()) {
    desc.notes.push_back(describe_filter_noise(filter_noise));
    fmt::print("{}: {}\n", run.command, desc.notes.back());
  }
  const bool has_motion = cfg.motion || run.motion_override || cfg.run.filter.nhc_sigma_mps > 0.0 ||
                          cfg.motion_adapt.enabled;
  if (has_motion &&
      (!cfg.run.filter.motion_corrects_position || !cfg.run.filter.motion_corrects_heading)) {
    const char* left =
        !cfg.run.filter.motion_corrects_position && !cfg.run.filter.motion_corrects_heading
            ? "the position and the heading"
        : !cfg.run.filter.motion_corrects_position ? "the position"
                                                   : "the heading";
    desc.notes.push_back(fmt::format(
        "motion pseudo-measurements applied as a consider update: they leave {} uncorrected",
        left));
    fmt::print("{}: {}\n", run.command, desc.notes.back());
  }
  if (!whole && !cfg.gnss_faults.empty()) {
    desc.notes.push_back(pipeline::describe_gnss_faults(cfg.gnss_faults));
    fmt::print("{}: {}\n", run.command, desc.notes.back());
  }
  if (whole) desc.gps_origin_s = io::gps_time_origin(cfg.data, *whole);
  desc.config_file = run.config_file;
  desc.command_line = command_line();
  desc.outage_windows = cfg.run.filter.outages.windows(sp.last_epoch_t_s);
  desc.motion_csv = has_motion;
  desc.motion_source = cfg.motion            ? "learned " + cfg.motion->model.string()
                       : run.motion_override ? run.motion_override_source
                       : cfg.run.filter.nhc_sigma_mps > 0.0
                           ? fmt::format("fixed NHC sigma {} m/s", cfg.run.filter.nhc_sigma_mps)
                           : "none";
  if (cfg.motion_adapt.enabled) desc.motion_source += ", adapted online (motion_adapt)";
  // Each epoch goes to the results folder as it closes (nothing per epoch is kept).
  io::TrackLayout layout;
  layout.point_step = sp.epochs > 20000 ? 10 : 1;  // as write_results: a viewer needs no more
  layout.outages = desc.outage_windows;
  io::ResultsWriter writer(cfg.output_dir, desc, layout);
  // Injected GNSS faults: app::load_dataset has applied them to a data set read whole; streamed
  // records get them in the preparation stage, fix by fix.
  const pipeline::GnssFixStage faults =
      whole ? pipeline::GnssFixStage{} : pipeline::gnss_fault_stage(cfg.gnss_faults);
  pipeline::SinkThread rows(
      [&writer](const filter::EpochRecord& rec, const pipeline::EpochError& err) {
        writer.append(rec, err);
      });
  const pipeline::JobResult res = pipeline::run(
      *src, sp, run_options, cfg.study,
      [&rows](const filter::EpochRecord& rec, const pipeline::EpochError& err) {
        rows.push(rec, err);
      },
      run.make_step, make_motion, faults,
      [&writer](std::size_t window, const eval::OutageResult* result) {
        writer.outage_closed(window, result);
      });
  rows.finish();
  const std::vector<std::string> files = writer.finish(res);
  fmt::print("\n{}\n", io::summary_text(res, desc));
  fmt::print("Results in {}/: {}\n", cfg.output_dir.string(), fmt::join(files, ", "));
  return res;
}

}  // namespace dkf::cli
