// dkf allan: Allan deviation of a static IMU record and the noise terms read off it.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>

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
  std::string out;
  double white_tau_max_s = 1.0;
  double fit_tau_max_s = 0.0;
  double min_clusters = 10.0;
};

dkf::cli::RegisterCommand reg("allan", [](CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "allan",
      "Overlapping Allan deviation (IEEE Std 952-1997) of a static IMU record (dkf imu.csv, rates "
      "or increments) "
      "and the angle/velocity random walk, bias instability and rate random walk read off it.");
  cmd->add_option("-i,--imu", o->imu, "imu.csv of a static record")->required();
  cmd->add_option("-o,--out", o->out,
                  "write the curves as CSV (tau_s, then 6 axes in rad/s and m/s^2)");
  cmd->add_option("--white-tau-max", o->white_tau_max_s, "largest tau of the -1/2 line reading, s")
      ->capture_default_str();
  cmd->add_option("--fit-tau-max", o->fit_tau_max_s, "largest tau used by the fit, s (0: all)")
      ->capture_default_str();
  cmd->add_option("--min-clusters", o->min_clusters,
                  "fewest clusters (N - 2m) / m for a point to be used")
      ->capture_default_str();
  cmd->callback([o]() {
    const auto imu = dkf::io::read_imu_csv(o->imu);
    if (imu.size() < 100)
      throw dkf::InputError(
          fmt::format("{}: {} records, too few for an Allan deviation", o->imu, imu.size()));
    std::vector<double> dts;
    for (std::size_t k = 1; k < imu.size(); ++k) dts.push_back(imu[k].t_s - imu[k - 1].t_s);
    std::nth_element(dts.begin(), dts.begin() + dts.size() / 2, dts.end());
    const double tau0 = dts[dts.size() / 2];
    for (std::size_t k = 1; k < imu.size(); ++k) {
      const double dt = imu[k].t_s - imu[k - 1].t_s;
      if (std::abs(dt - tau0) > 0.01 * tau0)
        throw dkf::InputError(
            fmt::format("{}: record {} is {:.6f} s after the previous one, the median interval is "
                        "{:.6f} s; the Allan deviation needs a record without gaps",
                        o->imu, k + 1, dt, tau0));
    }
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
    fmt::print("{}: {} records at {:.6g} s ({}), {:.2f} h\n", o->imu, imu.size() - first, tau0,
               inc ? "increments" : "rates", (imu.size() - first) * tau0 / 3600.0);
    fmt::print(
        "axis | white (fit) | white (-1/2 line) | bias instability (fit) | B (min / 0.664, at tau) "
        "| rate RW (fit)\n");
    const char* names[6] = {"gx", "gy", "gz", "ax", "ay", "az"};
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
      }
    }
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
