#include "app/config/motion_adapt_config.hpp"

#include <fmt/format.h>

namespace dkf::app {

// The readers' primitives this layer builds on (io/).
using io::YamlReader;

void parse_motion_adapt(const YAML::Node& n, const YamlReader& r, motion::AdaptOptions& opt) {
  r.require_map(n, "motion_adapt");
  r.check_keys(n, "motion_adapt.",
               {"enabled", "speed", "calibrate_nhc", "learn_within_s", "outage_after_s", "memory_s",
                "feature_window_s", "warmup_s", "max_speed_sigma_mps", "min_speed_sigma_mps",
                "extrapolation_s", "speed_gate_chi2", "nhc_scale_min", "nhc_scale_max"});
  const auto flag = [&](const char* key, bool& v) {
    if (n[key]) v = r.boolean(n[key], fmt::format("motion_adapt.{}", key));
  };
  const auto positive = [&](const char* key, double& v) {
    if (n[key]) v = r.positive(n[key], fmt::format("motion_adapt.{}", key));
  };
  flag("enabled", opt.enabled);
  flag("speed", opt.speed);
  flag("calibrate_nhc", opt.calibrate_nhc);
  positive("learn_within_s", opt.learn_within_s);
  positive("outage_after_s", opt.outage_after_s);
  positive("memory_s", opt.memory_s);
  positive("feature_window_s", opt.feature_window_s);
  if (n["warmup_s"]) opt.warmup_s = r.non_negative(n["warmup_s"], "motion_adapt.warmup_s");
  positive("max_speed_sigma_mps", opt.max_speed_sigma_mps);
  positive("min_speed_sigma_mps", opt.min_speed_sigma_mps);
  positive("extrapolation_s", opt.extrapolation_s);
  if (n["speed_gate_chi2"])
    opt.speed_gate_chi2 = r.non_negative(n["speed_gate_chi2"], "motion_adapt.speed_gate_chi2");
  positive("nhc_scale_min", opt.nhc_scale_min);
  positive("nhc_scale_max", opt.nhc_scale_max);
  if (opt.outage_after_s < opt.learn_within_s)
    r.fail_at(n, "motion_adapt.outage_after_s",
              fmt::format("must not be below motion_adapt.learn_within_s ({} s): the model would "
                          "be used while it still learns",
                          opt.learn_within_s));
  if (opt.nhc_scale_min > opt.nhc_scale_max)
    r.fail_at(n, "motion_adapt.nhc_scale_min", "must not exceed motion_adapt.nhc_scale_max");
  if (opt.min_speed_sigma_mps > opt.max_speed_sigma_mps)
    r.fail_at(n, "motion_adapt.min_speed_sigma_mps",
              "must not exceed motion_adapt.max_speed_sigma_mps");
}

}  // namespace dkf::app
