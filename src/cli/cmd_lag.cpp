// dkf lag: estimate the gyro's time lag against the reference attitude of a data set.
#include <fmt/core.h>

#include "app/config/config.hpp"
#include "app/data/load_dataset.hpp"
#include "cli/commands.hpp"
#include "filter/time_screen.hpp"
#include "pipeline/prepare/time_alignment.hpp"

namespace cmd_lag {
namespace {

dkf::cli::RegisterCommand reg("lag", [](CLI::App& app) {
  auto cfg = std::make_shared<dkf::io::DataConfig>();
  auto max_lag = std::make_shared<double>(0.2);
  CLI::App* cmd = app.add_subcommand(
      "lag",
      "Estimate how far the gyro lags its time tags, against the data's reference attitude (grid "
      "search). "
      "Use the result as imu.gyro_lag_s; estimate it on data you do not test on.");
  cmd->add_option("-d,--data", cfg->path, "data path (KITTI drive/oxts folder, CSV or dkf folder)")
      ->required();
  cmd->add_option("--format", cfg->format, "kitti_oxts | kitti_csv | dkf_csv")
      ->capture_default_str();
  cmd->add_option("--max-lag", *max_lag, "search range, s")->capture_default_str();
  cmd->callback([cfg, max_lag]() {
    const dkf::Dataset ds = dkf::app::load_dataset(dkf::app::default_run_config(), *cfg);
    dkf::filter::TimeReport rep;
    const auto imu = dkf::filter::screen_imu_times(ds.imu, 0.25, rep);
    const auto est = dkf::pipeline::estimate_gyro_lag(imu, ds.reference, *max_lag);
    fmt::print(
        "{}: gyro lag {:.3f} s (rate residual against the reference {:.4f} rad/s at zero lag, "
        "{:.4f} at "
        "the best lag)\n",
        ds.name, est.lag_s, est.rms_at_zero, est.rms_at_best);
  });
});

}  // namespace
}  // namespace cmd_lag
