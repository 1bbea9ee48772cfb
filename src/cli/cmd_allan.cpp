// dkf allan: Allan deviation of a static IMU record and the noise terms read off it.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "app/config/config.hpp"
#include "cli/commands.hpp"
#include "common/error.hpp"
#include "eval/allan.hpp"
#include "io/common/atomic_file.hpp"
#include "io/formats/dkf_csv.hpp"
#include "sim/imu_errors.hpp"

namespace cmd_allan {
namespace {

struct Options {
  std::string imu;
  std::string config;
  std::string out;
  double white_tau_max_s = 1.0;
  double fit_tau_max_s = 0.0;
  double min_clusters = 10.0;
  std::vector<std::string> sets;
};

dkf::cli::RegisterCommand reg("allan", [](CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "allan",
      "Overlapping Allan deviation (IEEE Std 952-1997) of a static IMU record and the angle/"
      "velocity random walk, bias instability and rate random walk read off it, with the imu: "
      "keys they suggest. The record: a dkf imu.csv (-i alone), or any IMU log that a "
      "configuration's data.imu describes (-c, with -i for a log other than data.imu.path).");
  cmd->add_option("-i,--imu", o->imu,
                  "the static record (dkf imu.csv; with -c, a log in data.imu's format)");
  cmd->add_option("-c,--config", o->config,
                  "a run configuration with data.format: files whose data.imu describes the log "
                  "(format, columns, units, axes)")
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--out", o->out,
                  "write the curves as CSV (tau_s, then 6 axes in rad/s and m/s^2)");
  cmd->add_option("--white-tau-max", o->white_tau_max_s, "largest tau of the -1/2 line reading, s")
      ->capture_default_str();
  cmd->add_option("--fit-tau-max", o->fit_tau_max_s, "largest tau used by the fit, s (0: all)")
      ->capture_default_str();
  cmd->add_option("--min-clusters", o->min_clusters,
                  "fewest clusters (N - 2m) / m for a point to be used")
      ->capture_default_str();
  dkf::cli::add_set_option(cmd, o->sets);
  cmd->callback([o]() {
    if (o->imu.empty() && o->config.empty())
      throw dkf::InputError("dkf allan: give the static record (-i) or a configuration (-c)");
    std::vector<dkf::ImuSample> imu;
    std::string name = o->imu;
    if (!o->config.empty()) {
      const dkf::app::RunConfig cfg =
          dkf::app::load_run_config(o->config, dkf::app::parse_set_options(o->sets));
      if (cfg.data.format != "files")
        throw dkf::InputError(fmt::format(
            "{}: data.format is {}; dkf allan -c reads the data.imu of data.format: files",
            o->config, cfg.data.format));
      dkf::io::FilesConfig::Imu stream = cfg.data.files.imu;
      if (!o->imu.empty()) stream.path = o->imu;
      name = stream.path.string();
      imu = dkf::io::read_files_imu(stream);
    } else {
      imu = dkf::io::read_imu_csv(o->imu);
    }
    if (imu.size() < 100)
      throw dkf::InputError(
          fmt::format("{}: {} records, too few for an Allan deviation", name, imu.size()));
    std::vector<double> dts;
    for (std::size_t k = 1; k < imu.size(); ++k) dts.push_back(imu[k].t_s - imu[k - 1].t_s);
    std::nth_element(dts.begin(), dts.begin() + dts.size() / 2, dts.end());
    const double tau0 = dts[dts.size() / 2];
    // A logger's time tags jitter around the nominal interval (a MEMS part read by a
    // microcontroller: 8-11 ms at 100 Hz); treating its records as equally spaced at the median
    // interval changes the deviation only at the jitter's size. A gap or a backward step does not:
    // it is refused, with its record.
    std::size_t jittered = 0;
    for (std::size_t k = 1; k < imu.size(); ++k) {
      const double dt = imu[k].t_s - imu[k - 1].t_s;
      if (!(dt > 0.5 * tau0 && dt < 1.5 * tau0))
        throw dkf::InputError(
            fmt::format("{}: record {} is {:.6f} s after the previous one, the median interval is "
                        "{:.6f} s; the Allan deviation needs a record without gaps",
                        name, k + 1, dt, tau0));
      if (std::abs(dt - tau0) > 0.01 * tau0) ++jittered;
    }
    if (jittered)
      fmt::print(
          "{}: {} of {} intervals differ from the median by more than 1 %: taken as equally "
          "spaced\n",
          name, jittered, imu.size() - 1);
    const bool inc = imu.front().kind == dkf::ImuSample::Kind::kIncrement;
    // An increment file's first record may be the zero record that only starts the clock.
    const std::size_t first =
        inc && imu.front().gyro_b.isZero() && imu.front().accel_b.isZero() ? 1 : 0;
    std::vector<std::vector<dkf::eval::AllanPoint>> curves;
    for (int ax = 0; ax < 6; ++ax) {
      std::vector<double> x;
      x.reserve(imu.size());
      for (std::size_t k = first; k < imu.size(); ++k) {
        const double v = ax < 3 ? imu[k].gyro_b[ax] : imu[k].accel_b[ax - 3];
        x.push_back(inc ? v : v * tau0);
      }
      curves.push_back(dkf::eval::overlapping_allan_deviation(x, tau0));
    }
    fmt::print("{}: {} records at {:.6g} s ({}), {:.2f} h\n", name, imu.size() - first, tau0,
               inc ? "increments" : "rates", (imu.size() - first) * tau0 / 3600.0);
    fmt::print(
        "axis | white (fit) | white (-1/2 line) | bias instability (fit) | B (min / 0.664, at tau) "
        "| rate RW (fit)\n");
    const char* names[6] = {"gx", "gy", "gz", "ax", "ay", "az"};
    // The filter has one density per sensor kind: the noisiest axis sets it.
    double arw = 0.0, vrw = 0.0, gyro_bi = 0.0, acc_bi_mg = 0.0;
    for (int ax = 0; ax < 6; ++ax) {
      const auto f =
          dkf::eval::fit_allan(curves[ax], o->white_tau_max_s, o->min_clusters, o->fit_tau_max_s);
      if (ax < 3) {
        const auto d = dkf::sim::gyro_to_datasheet(
            {0, 0, 0, f.white, 0, 1, f.rate_random_walk, f.bias_instability});
        const auto g =
            dkf::sim::gyro_to_datasheet({0, 0, 0, f.white_slope, 0, 1, 0, f.bias_instability_min});
        fmt::print(
            "{}   | {:.4g} deg/sqrt(h) | {:.4g} deg/sqrt(h) | {:.4g} deg/h | {:.4g} deg/h at "
            "{:.0f} s | {:.4g} deg/h/sqrt(h)\n",
            names[ax], d.arw_deg_sqrt_h, g.arw_deg_sqrt_h, d.bias_instability_deg_h,
            g.bias_instability_deg_h, f.bias_instability_tau_s, d.rrw_deg_h_sqrt_h);
        arw = std::max(arw, d.arw_deg_sqrt_h);
        gyro_bi = std::max(gyro_bi, g.bias_instability_deg_h);
      } else {
        const auto d = dkf::sim::accel_to_datasheet(
            {0, 0, 0, f.white, 0, 1, f.rate_random_walk, f.bias_instability});
        const auto g =
            dkf::sim::accel_to_datasheet({0, 0, 0, f.white_slope, 0, 1, 0, f.bias_instability_min});
        fmt::print(
            "{}   | {:.4g} m/s/sqrt(h) | {:.4g} m/s/sqrt(h) | {:.4g} mg | {:.4g} mg at {:.0f} s | "
            "{:.4g} m/s/h/sqrt(h)\n",
            names[ax], d.vrw_mps_sqrt_h, g.vrw_mps_sqrt_h, d.bias_instability_mg,
            g.bias_instability_mg, f.bias_instability_tau_s, d.rw_mps_h_sqrt_h);
        vrw = std::max(vrw, d.vrw_mps_sqrt_h);
        acc_bi_mg = std::max(acc_bi_mg, g.bias_instability_mg);
      }
    }
    // The densities go to the filter as they are. The bias keys are the Gauss-Markov biases'
    // steady-state sigmas and also their initial sigmas: a part's turn-on bias (its data sheet) is
    // usually far larger than its bias instability, which is only their floor. On a vehicle the
    // densities are a floor too: vibration adds to them (docs/getting-started.md).
    fmt::print(
        "\nSuggested imu: keys (the noisiest axis; the bias values are floors, see "
        "docs/getting-started.md):\nimu: {{arw_deg_sqrt_h: {:.3g}, vrw_mps_sqrt_h: {:.3g}}}  # "
        "gyro_bias_deg_h >= {:.3g}, acc_bias_mgal >= {:.3g}\n",
        arw, vrw, gyro_bi, acc_bi_mg * 980.665);  // 1 mg = 9.80665e-3 m/s^2, 1 mGal = 1e-5 m/s^2
    if (!o->out.empty()) {
      std::string csv = "tau_s,gx_radps,gy_radps,gz_radps,ax_mps2,ay_mps2,az_mps2\n";
      for (std::size_t i = 0; i < curves[0].size(); ++i) {
        csv += fmt::format("{:.9g}", curves[0][i].tau_s);
        for (int ax = 0; ax < 6; ++ax) csv += fmt::format(",{:.9g}", curves[ax][i].adev);
        csv += "\n";
      }
      dkf::io::write_file_atomic(o->out, csv);
      fmt::print("curves written to {}\n", o->out);
    }
  });
});

}  // namespace
}  // namespace cmd_allan
