// The filter's sections: imu:, filter:, experimental: (the settings measured and left off) and
// outages:.
// Parts of parse_run_config (config.cpp), apart for size; each errors with the file, line and key.
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>

#include "app/config/run_sections.hpp"
#include "common/units.hpp"

namespace dkf::app {

// The readers' primitives this layer builds on (io/).
using io::YamlReader;

namespace {

/// The keys that moved to the experimental: section (measured, left off: docs/configuration.md).
/// The old place is an error that says where the key went, so that no configuration silently
/// changes its meaning.
void reject_moved_keys(const YamlReader& r, const YAML::Node& section, const std::string& name,
                       std::initializer_list<const char*> keys) {
  for (const char* k : keys)
    if (section[k])
      r.fail_at(section[k], name + "." + k,
                fmt::format("moved to experimental.{} (docs/configuration.md, section "
                            "'experimental')",
                            k));
}

}  // namespace

void parse_imu_section(const YamlReader& r, const YAML::Node& m, RunConfig& c) {
  r.require_map(m, "imu");
  reject_moved_keys(r, m, "imu",
                    {"unaided_after_s", "unaided_arw_deg_sqrt_h", "unaided_vrw_mps_sqrt_h"});
  r.check_keys(m, "imu.",
               {"arw_deg_sqrt_h", "vrw_mps_sqrt_h", "gyro_bias_deg_h", "acc_bias_mgal",
                "gyro_bias_tau_s", "acc_bias_tau_s", "gyro_lag_s"});
  auto& im = c.run.filter.ekf.imu;
  if (m["arw_deg_sqrt_h"])
    im.arw_rad_per_sqrt_s =
        units::deg_per_sqrt_h(r.positive(m["arw_deg_sqrt_h"], "imu.arw_deg_sqrt_h"));
  if (m["vrw_mps_sqrt_h"])
    im.vrw_mps_per_sqrt_s =
        units::mps_per_sqrt_h(r.positive(m["vrw_mps_sqrt_h"], "imu.vrw_mps_sqrt_h"));
  if (m["gyro_bias_deg_h"])
    im.gyro_bias_sigma_radps =
        units::deg_per_h(r.positive(m["gyro_bias_deg_h"], "imu.gyro_bias_deg_h"));
  if (m["acc_bias_mgal"])
    im.acc_bias_sigma_mps2 = units::mgal(r.positive(m["acc_bias_mgal"], "imu.acc_bias_mgal"));
  if (m["gyro_bias_tau_s"])
    im.gyro_bias_tau_s = r.positive(m["gyro_bias_tau_s"], "imu.gyro_bias_tau_s");
  if (m["acc_bias_tau_s"])
    im.acc_bias_tau_s = r.positive(m["acc_bias_tau_s"], "imu.acc_bias_tau_s");
  if (m["gyro_lag_s"]) {
    c.run.prepare.gyro_lag_s = r.number(m["gyro_lag_s"], "imu.gyro_lag_s");
    if (std::abs(c.run.prepare.gyro_lag_s) > 1.0)
      r.fail_at(m["gyro_lag_s"], "imu.gyro_lag_s", "must be within +-1 s");
  }
}

void parse_filter_section(const YamlReader& r, const YAML::Node& f, RunConfig& c) {
  r.require_map(f, "filter");
  reject_moved_keys(
      r, f, "filter",
      {"gnss_gm_sigma_m", "gnss_gm_tau_s", "gnss_adapt_min_fraction", "gnss_adapt_velocity_tau_s",
       "gnss_adapt_velocity_min_fraction", "motion_corrects_position", "motion_corrects_heading"});
  r.check_keys(f, "filter.",
               {"lever_arm_m",
                "init_sigma_pos_m",
                "init_sigma_vel_mps",
                "init_sigma_att_deg",
                "innovation_gate_chi2",
                "max_imu_gap_s",
                "gap_accel_sigma_mps2",
                "gap_rate_sigma_dps",
                "gnss_time_tolerance_s",
                "gnss_velocity",
                "drop_interpolated_imu",
                "nhc_sigma_mps",
                "nhc_interval_s",
                "imu_only",
                "gnss_reacquire_after_s",
                "gnss_downweight_below_chi2",
                "gnss_reacquire_drift_mps",
                "gnss_reacquire_fixes",
                "gnss_reacquire_spread_m",
                "gnss_adapt_tau_s",
                "gnss_adapt_sigma_max_m",
                "gnss_adapt_sigma_max_mps"});
  auto& e = c.run.filter.ekf;
  if (f["lever_arm_m"])
    e.lever_arm_b_m = r.vec3(f["lever_arm_m"], "filter.lever_arm_m", YamlReader::Sign::kAny);
  if (f["init_sigma_pos_m"])
    e.initial.pos_m =
        r.vec3(f["init_sigma_pos_m"], "filter.init_sigma_pos_m", YamlReader::Sign::kPositive);
  if (f["init_sigma_vel_mps"])
    e.initial.vel_mps =
        r.vec3(f["init_sigma_vel_mps"], "filter.init_sigma_vel_mps", YamlReader::Sign::kPositive);
  if (f["init_sigma_att_deg"])
    e.initial.att_rad =
        r.vec3(f["init_sigma_att_deg"], "filter.init_sigma_att_deg", YamlReader::Sign::kPositive) *
        units::kDegToRad;
  if (f["innovation_gate_chi2"])
    e.innovation_gate_chi2 =
        r.non_negative(f["innovation_gate_chi2"], "filter.innovation_gate_chi2");
  if (f["max_imu_gap_s"])
    c.run.filter.max_imu_gap_s = r.positive(f["max_imu_gap_s"], "filter.max_imu_gap_s");
  if (f["gap_accel_sigma_mps2"])
    c.run.filter.gap_accel_sigma_mps2 =
        r.positive(f["gap_accel_sigma_mps2"], "filter.gap_accel_sigma_mps2");
  if (f["nhc_sigma_mps"])
    c.run.filter.nhc_sigma_mps = r.non_negative(f["nhc_sigma_mps"], "filter.nhc_sigma_mps");
  if (f["nhc_interval_s"])
    c.run.filter.motion_interval_s = r.positive(f["nhc_interval_s"], "filter.nhc_interval_s");
  if (f["drop_interpolated_imu"])
    c.run.prepare.drop_interpolated_imu =
        r.boolean(f["drop_interpolated_imu"], "filter.drop_interpolated_imu");
  if (f["imu_only"]) c.run.imu_only = r.boolean(f["imu_only"], "filter.imu_only");
  if (f["gnss_velocity"])
    c.run.filter.gnss_velocity = r.boolean(f["gnss_velocity"], "filter.gnss_velocity");
  if (f["gap_rate_sigma_dps"])
    c.run.filter.gap_rate_sigma_radps =
        r.positive(f["gap_rate_sigma_dps"], "filter.gap_rate_sigma_dps") * units::kDegToRad;
  if (f["gnss_time_tolerance_s"])
    c.run.filter.gnss_time_tolerance_s =
        r.positive(f["gnss_time_tolerance_s"], "filter.gnss_time_tolerance_s");
  if (f["gnss_downweight_below_chi2"]) {
    // Read after the gate (above): a limit at or below it would do nothing, surely a mistake.
    const double d =
        r.non_negative(f["gnss_downweight_below_chi2"], "filter.gnss_downweight_below_chi2");
    if (d > 0.0 && d <= e.innovation_gate_chi2)
      r.fail_at(f["gnss_downweight_below_chi2"], "filter.gnss_downweight_below_chi2",
                fmt::format("must be 0 (off) or above filter.innovation_gate_chi2 ({})",
                            e.innovation_gate_chi2));
    c.run.filter.gnss_downweight_below_chi2 = d;
  }
  if (f["gnss_reacquire_after_s"])
    c.run.filter.gnss_reacquire_after_s =
        r.non_negative(f["gnss_reacquire_after_s"], "filter.gnss_reacquire_after_s");
  if (f["gnss_reacquire_drift_mps"])
    c.run.filter.gnss_reacquire_drift_mps =
        r.non_negative(f["gnss_reacquire_drift_mps"], "filter.gnss_reacquire_drift_mps");
  if (f["gnss_reacquire_fixes"]) {
    const double n = r.positive(f["gnss_reacquire_fixes"], "filter.gnss_reacquire_fixes");
    if (n != std::floor(n) || n > 16)
      r.fail_at(f["gnss_reacquire_fixes"], "filter.gnss_reacquire_fixes",
                "must be a whole number from 1 to 16");
    c.run.filter.gnss_reacquire_fixes = static_cast<int>(n);
  }
  if (f["gnss_reacquire_spread_m"])
    c.run.filter.gnss_reacquire_spread_m =
        r.positive(f["gnss_reacquire_spread_m"], "filter.gnss_reacquire_spread_m");
  if (f["gnss_adapt_tau_s"]) {
    const double tau = r.non_negative(f["gnss_adapt_tau_s"], "filter.gnss_adapt_tau_s");
    c.run.filter.gnss_pos_adapt.time_constant_s = tau;
    c.run.filter.gnss_vel_adapt.time_constant_s = tau;
  }
  if (f["gnss_adapt_sigma_max_m"])
    c.run.filter.gnss_pos_adapt.sigma_max =
        r.positive(f["gnss_adapt_sigma_max_m"], "filter.gnss_adapt_sigma_max_m");
  if (f["gnss_adapt_sigma_max_mps"])
    c.run.filter.gnss_vel_adapt.sigma_max =
        r.positive(f["gnss_adapt_sigma_max_mps"], "filter.gnss_adapt_sigma_max_mps");
}

// The experimental: section: settings built, measured and left off (docs/configuration.md says
// where each was measured). Read after filter:, so that its adapter floors and the velocity
// adapter's own keys apply after filter.gnss_adapt_tau_s, as they did there.
void parse_experimental_section(const YamlReader& r, const YAML::Node& x, RunConfig& c) {
  r.require_map(x, "experimental");
  r.check_keys(x, "experimental.",
               {"gnss_gm_sigma_m",
                "gnss_gm_tau_s",
                "unaided_after_s",
                "unaided_arw_deg_sqrt_h",
                "unaided_vrw_mps_sqrt_h",
                "gnss_adapt_min_fraction",
                "gnss_adapt_velocity_tau_s",
                "gnss_adapt_velocity_min_fraction",
                "motion_corrects_position",
                "motion_corrects_heading",
                "nhc_frame",
                "train_augment_gyro_bias_radps",
                "train_augment_acc_bias_mps2",
                "train_augment_gyro_noise_radps",
                "train_augment_acc_noise_mps2",
                "train_estimate_lever",
                "train_estimate_attitude_lead",
                "tune_mode",
                "tune_fixed_start_mps",
                "tune_network_bound",
                "tune_evaluations",
                "tune_step",
                "tune_objective",
                "tune_objective_lengths_s"});
  // The GNSS correlated-error model (filter::GnssCorrelatedError): a sigma of 0 turns an axis
  // off. The bounds keep the discretisation meaningful: a tau under 1 ms is white noise at any
  // IMU rate, and a sigma beyond 100 m is no GNSS position error model.
  auto& e = c.run.filter.ekf;
  if (x["gnss_gm_sigma_m"]) {
    const Eigen::Vector3d s_m = r.vec3(x["gnss_gm_sigma_m"], "experimental.gnss_gm_sigma_m",
                                       YamlReader::Sign::kNonNegative);
    if (s_m.maxCoeff() > 100.0)
      r.fail_at(x["gnss_gm_sigma_m"], "experimental.gnss_gm_sigma_m", "must be at most 100 m");
    e.gnss_gm.sigma_gm_pos_m = s_m;
  }
  if (x["gnss_gm_tau_s"]) {
    const Eigen::Vector3d t_s =
        r.vec3(x["gnss_gm_tau_s"], "experimental.gnss_gm_tau_s", YamlReader::Sign::kPositive);
    if (t_s.minCoeff() < 1e-3 || t_s.maxCoeff() > 1e5)
      r.fail_at(x["gnss_gm_tau_s"], "experimental.gnss_gm_tau_s",
                "must be within [0.001, 100000] s");
    e.gnss_gm.tau_gm_s = t_s;
  }
  // The white noise without GNSS (filter::UnaidedImuNoise): after_s 0 is off. The bounds: an
  // hour without a fix is no longer an outage, and 100 deg/sqrt(h) or m/s/sqrt(h) is far beyond
  // any IMU (a MEMS gyro's ARW is about 0.1-1 deg/sqrt(h)).
  auto& un = c.run.filter.unaided_imu;
  const auto density = [&](const char* name, const char* unit) {  // positive, at most 100
    const std::string key = std::string("experimental.") + name;
    const double v = r.positive(x[name], key);
    if (v > 100.0) r.fail_at(x[name], key, fmt::format("must be at most 100 {}", unit));
    return v;
  };
  if (x["unaided_after_s"]) {
    un.after_s = r.non_negative(x["unaided_after_s"], "experimental.unaided_after_s");
    if (un.after_s > 3600.0)
      r.fail_at(x["unaided_after_s"], "experimental.unaided_after_s", "must be within [0, 3600] s");
  }
  if (x["unaided_arw_deg_sqrt_h"])
    un.arw_rad_per_sqrt_s = units::deg_per_sqrt_h(density("unaided_arw_deg_sqrt_h", "deg/sqrt(h)"));
  if (x["unaided_vrw_mps_sqrt_h"])
    un.vrw_mps_per_sqrt_s = units::mps_per_sqrt_h(density("unaided_vrw_mps_sqrt_h", "m/s/sqrt(h)"));
  const auto min_fraction = [&](const char* key) {
    const std::string name = std::string("experimental.") + key;
    const double m = r.positive(x[key], name);
    if (m > 1.0) r.fail_at(x[key], name, "must be in (0, 1]: a fraction of the fix's sigma");
    return m;
  };
  if (x["gnss_adapt_min_fraction"])
    c.run.filter.gnss_pos_adapt.min_fraction = c.run.filter.gnss_vel_adapt.min_fraction =
        min_fraction("gnss_adapt_min_fraction");
  // Overrides for the velocity adapter alone, read after the key for both (so they win whatever
  // the order in the file): e.g. a velocity sigma that may narrow while positions only widen.
  if (x["gnss_adapt_velocity_tau_s"])
    c.run.filter.gnss_vel_adapt.time_constant_s =
        r.non_negative(x["gnss_adapt_velocity_tau_s"], "experimental.gnss_adapt_velocity_tau_s");
  if (x["gnss_adapt_velocity_min_fraction"])
    c.run.filter.gnss_vel_adapt.min_fraction = min_fraction("gnss_adapt_velocity_min_fraction");
  if (x["motion_corrects_position"])
    c.run.filter.motion_corrects_position =
        r.boolean(x["motion_corrects_position"], "experimental.motion_corrects_position");
  if (x["motion_corrects_heading"])
    c.run.filter.motion_corrects_heading =
        r.boolean(x["motion_corrects_heading"], "experimental.motion_corrects_heading");
  auto& ex = c.experimental;
  if (x["nhc_frame"]) ex.nhc_frame = r.text(x["nhc_frame"], "experimental.nhc_frame");
  for (const auto& [key, value] :
       {std::pair{"train_augment_gyro_bias_radps", &ex.train_augment_gyro_bias_radps},
        {"train_augment_acc_bias_mps2", &ex.train_augment_acc_bias_mps2},
        {"train_augment_gyro_noise_radps", &ex.train_augment_gyro_noise_radps},
        {"train_augment_acc_noise_mps2", &ex.train_augment_acc_noise_mps2}})
    if (x[key]) *value = r.non_negative(x[key], std::string("experimental.") + key);
  if (x["train_estimate_lever"])
    ex.train_estimate_lever =
        r.boolean(x["train_estimate_lever"], "experimental.train_estimate_lever");
  if (x["train_estimate_attitude_lead"])
    ex.train_estimate_attitude_lead =
        r.boolean(x["train_estimate_attitude_lead"], "experimental.train_estimate_attitude_lead");
  // dkf motion tune's search; the enums in the order of their names.
  if (x["tune_mode"])
    ex.tune_mode = static_cast<ExperimentalConfig::TuneMode>(r.index_of(
        x["tune_mode"], "experimental.tune_mode", {"learned", "fixed", "filter_noise", "network"}));
  if (x["tune_fixed_start_mps"])
    ex.tune_fixed_start_mps =
        r.positive(x["tune_fixed_start_mps"], "experimental.tune_fixed_start_mps");
  if (x["tune_network_bound"])
    ex.tune_network_bound = r.positive(x["tune_network_bound"], "experimental.tune_network_bound");
  if (x["tune_evaluations"]) {
    const double n = r.positive(x["tune_evaluations"], "experimental.tune_evaluations");
    // The bound keeps the cast to int defined.
    if (n != std::floor(n) || n > 1e6)
      r.fail_at(x["tune_evaluations"], "experimental.tune_evaluations",
                "must be a whole number up to 1e6");
    ex.tune_evaluations = static_cast<int>(n);
  }
  if (x["tune_step"]) ex.tune_step = r.positive(x["tune_step"], "experimental.tune_step");
  if (x["tune_objective"])
    ex.tune_objective = static_cast<ExperimentalConfig::TuneObjective>(
        r.index_of(x["tune_objective"], "experimental.tune_objective", {"t_rel", "outages"}));
  if (x["tune_objective_lengths_s"])
    ex.tune_objective_lengths_s =
        r.list(x["tune_objective_lengths_s"], "experimental.tune_objective_lengths_s");
}

void parse_outages_section(const YamlReader& r, const YAML::Node& o, RunConfig& c) {
  r.require_map(o, "outages");
  r.check_keys(o, "outages.", {"list", "periodic"});
  if (const auto l = o["list"]) {
    if (!l.IsSequence())
      r.fail_at(l, "outages.list", "expected a list of [start_s, length_s] pairs");
    for (const auto& p : l) {
      if (!p.IsSequence() || p.size() != 2)
        r.fail_at(p, "outages.list", "each entry must be [start_s, length_s]");
      c.run.filter.outages.list.push_back({r.non_negative(p[0], "outages.list start_s"),
                                           r.positive(p[1], "outages.list length_s")});
    }
  }
  if (const auto p = o["periodic"]) {
    r.require_map(p, "outages.periodic");
    r.check_keys(p, "outages.periodic.", {"start_s", "period_s", "length_s"});
    if (!p["period_s"] || !p["length_s"])
      r.fail_at(p, "outages.periodic", "needs period_s and length_s");
    c.run.filter.outages.periodic_start_s =
        p["start_s"] ? r.non_negative(p["start_s"], "outages.periodic.start_s") : 0.0;
    c.run.filter.outages.periodic_period_s = r.positive(p["period_s"], "outages.periodic.period_s");
    c.run.filter.outages.periodic_length_s = r.positive(p["length_s"], "outages.periodic.length_s");
    if (c.run.filter.outages.periodic_length_s >= c.run.filter.outages.periodic_period_s)
      r.fail_at(p["length_s"], "outages.periodic.length_s", "must be shorter than period_s");
  }
}

}  // namespace dkf::app
