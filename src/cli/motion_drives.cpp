#include "cli/motion_drives.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

#include "app/data/load_dataset.hpp"
#include "common/error.hpp"
#include "eval/dataset_window.hpp"
#include "io/results/solution_reader.hpp"

namespace dkf::cli {

namespace {

bool parse_number(const std::string& text, double& v) {
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  return r.ec == std::errc() && r.ptr == text.data() + text.size() && std::isfinite(v);
}

}  // namespace

MotionDrive load_motion_drive(const app::RunConfig& cfg, const std::string& spec,
                              const std::string& reference_solution, const std::string& option) {
  const std::size_t at = spec.rfind('@');
  const std::string path = spec.substr(0, at);
  io::DataConfig dc = cfg.data;
  if (!path.empty()) dc.path = path;
  MotionDrive d;
  d.spec = spec;
  d.ds = app::load_dataset(cfg, dc);
  if (!reference_solution.empty()) {
    // The solution's time axis is the data's (the same configuration read the same files); the
    // filter then starts from it, not from an alignment made for the whole drive.
    d.ds.reference = io::read_solution_csv(reference_solution);
    d.ds.reference_has_attitude = d.ds.reference_has_velocity = true;
    d.ds.initial.reset();
  }
  if (at != std::string::npos) {
    const std::string w = spec.substr(at + 1);
    const std::size_t colon = w.find(':');
    double t0 = 0.0, t1 = 0.0;
    if (colon == std::string::npos || !parse_number(w.substr(0, colon), t0) ||
        !parse_number(w.substr(colon + 1), t1))
      throw InputError(fmt::format(
          "{}: '{}': the window after '@' must be T0:T1 in seconds of the data (e.g. @40:280)",
          option, spec));
    if (d.ds.initial && d.ds.initial->t_s < t0)
      throw InputError(fmt::format(
          "{}: '{}': the drive's aligned start ({:.3f} s) lies before the window, so the filter "
          "would start from a stale state there: give a reference solution with attitude "
          "(--reference-solution)",
          option, spec, d.ds.initial->t_s));
    d.ds = eval::slice_dataset(d.ds, t0, t1, fmt::format("{} '{}'", option, spec));
    d.ds.name += fmt::format(" [{:g}, {:g}) s", t0, t1);
  }
  return d;
}

}  // namespace dkf::cli
