// The run's other sections: study:, motion: (learned motion measurements) and output:.
// Parts of parse_run_config (config.cpp), apart for size; each errors with the file, line and key.
#include "app/config/run_sections.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>

#include "common/units.hpp"

namespace dkf::app {

// The readers' primitives this layer builds on (io/).
using io::YamlReader;

void parse_study_section(const YamlReader& r, const YAML::Node& s, RunConfig& c) {
  r.require_map(s, "study");
  r.check_keys(s, "study.", {"enabled", "lengths_s", "per_length", "first_start_s", "last_end_s"});
  if (s["enabled"]) c.study.enabled = r.boolean(s["enabled"], "study.enabled");
  if (s["lengths_s"]) c.study.lengths_s = r.list(s["lengths_s"], "study.lengths_s");
  if (s["per_length"]) {
    const double n = r.positive(s["per_length"], "study.per_length");
    // The bound keeps the cast to int defined (per_length: 1e300 was undefined behaviour;
    // fuzzing).
    if (n != std::floor(n) || n > 1e6)
      r.fail_at(s["per_length"], "study.per_length", "must be a whole number up to 1e6");
    c.study.per_length = static_cast<int>(n);
  }
  if (s["first_start_s"])
    c.study.first_start_s = r.non_negative(s["first_start_s"], "study.first_start_s");
  if (s["last_end_s"]) c.study.last_end_s = r.non_negative(s["last_end_s"], "study.last_end_s");
}

void parse_motion_section(const YamlReader& r, const YAML::Node& m, RunConfig& c) {
  r.require_map(m, "motion");
  r.check_keys(
      m, "motion.",
      {"model", "use", "interval_s", "stationary_threshold", "sigma_zupt_mps", "sigma_zaru_dps",
       "nhc_sigma_scale", "speed_sigma_scale", "speed_gate_chi2", "lever_arm_m"});
  MotionConfig mc;
  if (!m["model"]) r.fail_at(m, "motion", "needs motion.model (a file from 'dkf motion train')");
  mc.model = r.text(m["model"], "motion.model");
  motion::MotionUse& u = mc.use;
  if (const auto use = m["use"]) {
    if (!use.IsSequence() || use.size() == 0)
      r.fail_at(use, "motion.use", "expected a list of nhc, speed, stops");
    u.nhc = u.speed = u.stops = false;
    for (const auto& item : use) {
      const int k = r.index_of(item, "motion.use", {"nhc", "speed", "stops"});
      (k == 0 ? u.nhc : k == 1 ? u.speed : u.stops) = true;
    }
  }
  if (m["interval_s"])
    c.run.filter.motion_interval_s = r.positive(m["interval_s"], "motion.interval_s");
  if (m["stationary_threshold"]) {
    u.stationary_threshold = r.positive(m["stationary_threshold"], "motion.stationary_threshold");
    if (u.stationary_threshold >= 1.0)
      r.fail_at(m["stationary_threshold"], "motion.stationary_threshold",
                "is a probability: give a value in (0, 1)");
  }
  if (m["sigma_zupt_mps"])
    u.sigma_zupt_mps = r.positive(m["sigma_zupt_mps"], "motion.sigma_zupt_mps");
  if (m["sigma_zaru_dps"])
    u.sigma_zaru_radps =
        r.positive(m["sigma_zaru_dps"], "motion.sigma_zaru_dps") * units::kDegToRad;
  if (m["nhc_sigma_scale"])
    u.nhc_sigma_scale = r.positive(m["nhc_sigma_scale"], "motion.nhc_sigma_scale");
  if (m["speed_sigma_scale"])
    u.speed_sigma_scale = r.positive(m["speed_sigma_scale"], "motion.speed_sigma_scale");
  if (m["speed_gate_chi2"])
    u.speed_gate_chi2 = r.non_negative(m["speed_gate_chi2"], "motion.speed_gate_chi2");
  if (m["lever_arm_m"])
    u.lever_b_m = r.vec3(m["lever_arm_m"], "motion.lever_arm_m", YamlReader::Sign::kAny);
  u.max_gap_s = c.run.filter.max_imu_gap_s;
  c.motion = mc;
}

void parse_output_section(const YamlReader& r, const YAML::Node& out, RunConfig& c) {
  r.require_map(out, "output");
  r.check_keys(out, "output.", {"dir", "kfgins"});
  if (out["dir"]) c.output_dir = r.text(out["dir"], "output.dir");
  if (out["kfgins"]) c.output_kfgins = r.boolean(out["kfgins"], "output.kfgins");
}

}  // namespace dkf::app
