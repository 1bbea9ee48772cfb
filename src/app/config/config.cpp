#include "app/config/config.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <functional>
#include <map>
#include <set>

#include "app/config/config_tree.hpp"
#include "app/config/files_config.hpp"
#include "app/config/motion_adapt_config.hpp"
#include "common/error.hpp"
#include "common/units.hpp"
#include "io/common/text_reader.hpp"
#include "io/common/yaml_reader.hpp"
#include "io/formats/dkf_csv.hpp"
#include "io/formats/kfgins.hpp"

namespace dkf::app {

// The readers' primitives this layer builds on (io/).
using io::data_format_names;
using io::data_formats;
using io::DataFormat;
using io::Location;
using io::parse_double;
using io::read_file;
using io::split_fields;
using io::YamlReader;

namespace fs = std::filesystem;

// The defaults are the library's option structs' (filter::EkfOptions, filter::FilterOptions, ...):
// one place, which the configuration only overrides.
RunConfig default_run_config() {
  return RunConfig{};
}

ConfigOverride parse_set_option(const std::string& text) {
  const std::string option = "--set " + text;
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError(fmt::format("{}: expected section.key=value", option));
  ConfigOverride o{option, text.substr(0, eq), text.substr(eq + 1)};
  // Every part of the key a plain name: "filter..gate" or "filter.gate " would create a key no
  // parser reads, reported only as "unknown key" under a confusing name.
  std::size_t p = 0;
  while (true) {
    const std::size_t q = std::min(o.key.find('.', p), o.key.size());
    const std::string part = o.key.substr(p, q - p);
    if (part.empty() || part.find_first_of(" \t:[]{},#") != std::string::npos)
      throw InputError(
          fmt::format("{}: '{}' is not a key path of plain names separated by dots (section.key)",
                      option, o.key));
    if (q == o.key.size()) break;
    p = q + 1;
  }
  return o;
}

std::vector<ConfigOverride> parse_set_options(const std::vector<std::string>& texts) {
  std::vector<ConfigOverride> out;
  for (const std::string& t : texts) out.push_back(parse_set_option(t));
  return out;
}

ConfigTree load_config_tree(const std::string& yaml_text, const std::string& source_name,
                            const std::vector<ConfigOverride>& overrides) {
  ConfigTree t;
  try {
    t.root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(
        fmt::format("{}:{}: YAML syntax error: {}", source_name, e.mark.line + 1, e.msg));
  }
  for (const ConfigOverride& o : overrides) {
    YAML::Node value;
    try {
      value = o.literal ? YAML::Node(o.value) : YAML::Load(o.value);
    } catch (const YAML::Exception& e) {
      throw InputError(fmt::format("{}: the value is not YAML: {}", o.option, e.msg));
    }
    if (t.root.IsNull()) t.root = YAML::Node(YAML::NodeType::Map);
    if (!t.root.IsMap())
      throw InputError(fmt::format("{}: the top level of {} is not a mapping of sections", o.option,
                                   source_name));
    // Down the dotted path, creating the sections that are missing; reset() rebinds a node
    // (operator= would overwrite the node it refers to).
    YAML::Node cur;
    cur.reset(t.root);
    std::size_t p = 0;
    std::string walked;
    while (true) {
      const std::size_t q = o.key.find('.', p);
      const std::string part = o.key.substr(p, q == std::string::npos ? q : q - p);
      if (q == std::string::npos) {
        cur[part] = value;
        break;
      }
      walked += (walked.empty() ? "" : ".") + part;
      YAML::Node next = cur[part];
      if (!next.IsDefined() || next.IsNull()) {
        cur[part] = YAML::Node(YAML::NodeType::Map);
        next.reset(cur[part]);
      }
      if (!next.IsMap())
        throw InputError(fmt::format("{}: {} is not a section (a mapping of keys) in {}", o.option,
                                     walked, source_name));
      cur.reset(next);
      p = q + 1;
    }
    t.overridden.push_back({o.key, o.option});
  }
  return t;
}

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

RunConfig parse_run_config(const std::string& yaml_text, const std::string& source_name,
                           const std::vector<ConfigOverride>& overrides) {
  RunConfig c = default_run_config();
  c.source = source_name;
  ConfigTree tree = load_config_tree(yaml_text, source_name, overrides);
  const YAML::Node root = tree.root;
  if (root.IsNull()) return c;
  const YamlReader r(source_name, std::move(tree.overridden));
  r.require_map(root, "(top level)");
  r.check_keys(root, "",
               {"data", "imu", "filter", "outages", "study", "output", "deep", "align", "motion",
                "gnss_faults", "experimental", "motion_adapt"});

  if (const auto d = root["data"]) {
    r.require_map(d, "data");
    r.check_keys(d, "data.",
                 {"format", "path", "gnss_rate_hz", "gnss_sigma_m", "gnss_sigma_v_mps",
                  "use_data_sigma", "vertical_factor", "imu", "gnss", "reference", "gps_week"});
    if (d["format"]) {
      c.data.format = r.text(d["format"], "data.format");
      const auto& formats = data_formats();
      if (std::none_of(formats.begin(), formats.end(),
                       [&](const DataFormat& f) { return f.name == c.data.format; }))
        r.fail_at(d["format"], "data.format",
                  fmt::format("'{}' is not one of {}", c.data.format, data_format_names(", ")));
    }
    // The per-stream maps belong to files, the single path and the KITTI options to the others: a
    // key of the other kind would be silently ignored.
    for (const char* k : {"imu", "gnss", "reference", "gps_week"})
      if (d[k] && c.data.format != "files")
        r.fail_at(d[k], std::string("data.") + k, "only with data.format files");
    for (const char* k : {"path", "gnss_rate_hz", "gnss_sigma_m", "gnss_sigma_v_mps",
                          "use_data_sigma", "vertical_factor"})
      if (d[k] && c.data.format == "files")
        r.fail_at(d[k], std::string("data.") + k,
                  "not used with data.format files (give data.imu, data.gnss, data.reference)");
    if (c.data.format == "files")
      parse_files_section(r, d, c.data.files, fs::path(source_name).parent_path());
    if (d["path"]) c.data.path = r.text(d["path"], "data.path");
    if (d["gnss_rate_hz"])
      c.data.kitti.gnss_rate_hz = r.non_negative(d["gnss_rate_hz"], "data.gnss_rate_hz");
    if (d["gnss_sigma_m"])
      c.data.kitti.gnss_sigma_m =
          r.vec3(d["gnss_sigma_m"], "data.gnss_sigma_m", YamlReader::Sign::kPositive);
    if (d["gnss_sigma_v_mps"])
      c.data.kitti.gnss_sigma_v_mps =
          r.vec3(d["gnss_sigma_v_mps"], "data.gnss_sigma_v_mps", YamlReader::Sign::kPositive);
    if (d["use_data_sigma"])
      c.data.kitti.use_pos_accuracy = r.boolean(d["use_data_sigma"], "data.use_data_sigma");
    if (d["vertical_factor"])
      c.data.kitti.vertical_factor = r.positive(d["vertical_factor"], "data.vertical_factor");
  }
  if (const auto m = root["imu"]) {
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
  if (const auto f = root["filter"]) {
    r.require_map(f, "filter");
    reject_moved_keys(r, f, "filter",
                      {"gnss_gm_sigma_m", "gnss_gm_tau_s", "gnss_adapt_min_fraction",
                       "gnss_adapt_velocity_tau_s", "gnss_adapt_velocity_min_fraction",
                       "motion_corrects_position", "motion_corrects_heading"});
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
      e.initial.att_rad = r.vec3(f["init_sigma_att_deg"], "filter.init_sigma_att_deg",
                                 YamlReader::Sign::kPositive) *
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
  if (const auto x = root["experimental"]) {
    r.require_map(x, "experimental");
    r.check_keys(
        x, "experimental.",
        {"gnss_gm_sigma_m", "gnss_gm_tau_s", "unaided_after_s", "unaided_arw_deg_sqrt_h",
         "unaided_vrw_mps_sqrt_h", "gnss_adapt_min_fraction", "gnss_adapt_velocity_tau_s",
         "gnss_adapt_velocity_min_fraction", "motion_corrects_position", "motion_corrects_heading",
         "nhc_frame", "train_augment_gyro_bias_radps", "train_augment_acc_bias_mps2",
         "train_augment_gyro_noise_radps", "train_augment_acc_noise_mps2", "train_estimate_lever",
         "train_estimate_attitude_lead"});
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
        r.fail_at(x["unaided_after_s"], "experimental.unaided_after_s",
                  "must be within [0, 3600] s");
    }
    if (x["unaided_arw_deg_sqrt_h"])
      un.arw_rad_per_sqrt_s =
          units::deg_per_sqrt_h(density("unaided_arw_deg_sqrt_h", "deg/sqrt(h)"));
    if (x["unaided_vrw_mps_sqrt_h"])
      un.vrw_mps_per_sqrt_s =
          units::mps_per_sqrt_h(density("unaided_vrw_mps_sqrt_h", "m/s/sqrt(h)"));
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
  }
  if (const auto o = root["outages"]) {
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
      c.run.filter.outages.periodic_period_s =
          r.positive(p["period_s"], "outages.periodic.period_s");
      c.run.filter.outages.periodic_length_s =
          r.positive(p["length_s"], "outages.periodic.length_s");
      if (c.run.filter.outages.periodic_length_s >= c.run.filter.outages.periodic_period_s)
        r.fail_at(p["length_s"], "outages.periodic.length_s", "must be shorter than period_s");
    }
  }
  if (const auto s = root["study"]) {
    r.require_map(s, "study");
    r.check_keys(s, "study.",
                 {"enabled", "lengths_s", "per_length", "first_start_s", "last_end_s"});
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
  if (const auto a = root["align"]) {
    r.require_map(a, "align");
    r.check_keys(a, "align.",
                 {"mode", "mounting", "mounting_rpy_deg", "imu_time_offset_s", "max_time_offset_s",
                  "min_speed_mps"});
    pipeline::PrepareOptions& p = c.align;
    // The enums in the order of their names.
    if (a["mode"])
      p.align = static_cast<pipeline::PrepareOptions::Align>(
          r.index_of(a["mode"], "align.mode", {"auto", "reference", "track"}));
    if (a["mounting"])
      p.mounting = static_cast<pipeline::PrepareOptions::Mounting>(
          r.index_of(a["mounting"], "align.mounting", {"none", "given", "estimate"}));
    if (a["mounting_rpy_deg"]) {
      if (p.mounting != pipeline::PrepareOptions::Mounting::kGiven)
        r.fail_at(a["mounting_rpy_deg"], "align.mounting_rpy_deg",
                  "only with align.mounting: given");
      p.mounting_rpy_rad =
          r.vec3(a["mounting_rpy_deg"], "align.mounting_rpy_deg", YamlReader::Sign::kAny) *
          units::kDegToRad;
    } else if (p.mounting == pipeline::PrepareOptions::Mounting::kGiven) {
      r.fail_at(a["mounting"], "align.mounting", "given needs align.mounting_rpy_deg");
    }
    if (a["imu_time_offset_s"]) {
      const YAML::Node o = a["imu_time_offset_s"];
      if (o.IsScalar() && o.Scalar() == "estimate") {
        p.estimate_time_offset = true;
      } else {
        p.imu_time_offset_s = r.number(o, "align.imu_time_offset_s");
        if (std::abs(p.imu_time_offset_s) > 10.0)
          r.fail_at(o, "align.imu_time_offset_s", "must be 'estimate' or within +-10 s");
      }
    }
    if (a["max_time_offset_s"]) {
      p.max_time_offset_s = r.positive(a["max_time_offset_s"], "align.max_time_offset_s");
      if (p.max_time_offset_s > 10.0)
        r.fail_at(a["max_time_offset_s"], "align.max_time_offset_s", "must be at most 10 s");
    }
    if (a["min_speed_mps"]) p.min_speed_mps = r.positive(a["min_speed_mps"], "align.min_speed_mps");
  }
  c.align.lever_arm_b_m = c.run.filter.ekf.lever_arm_b_m;
  if (const auto g = root["gnss_faults"]) {
    if (!g.IsSequence())
      r.fail_at(
          g, "gnss_faults",
          "expected a list of {kind: jump|step|ramp, start_s, duration_s, offset_m: [n, e, d]}");
    for (const auto& item : g) {
      r.require_map(item, "gnss_faults entry");
      r.check_keys(item, "gnss_faults.", {"kind", "start_s", "duration_s", "offset_m"});
      pipeline::GnssFault f;
      if (!item["kind"] || !item["start_s"] || !item["offset_m"])
        r.fail_at(item, "gnss_faults entry", "needs kind, start_s and offset_m");
      const int k = r.index_of(item["kind"], "gnss_faults.kind", {"jump", "step", "ramp"});
      f.kind = k == 0   ? pipeline::GnssFault::Kind::kJump
               : k == 1 ? pipeline::GnssFault::Kind::kStep
                        : pipeline::GnssFault::Kind::kRamp;
      f.start_s = r.non_negative(item["start_s"], "gnss_faults.start_s");
      if (item["duration_s"])
        f.duration_s = r.non_negative(item["duration_s"], "gnss_faults.duration_s");
      if (k != 0 && !(f.duration_s > 0.0))
        r.fail_at(item, "gnss_faults entry", "a step or ramp needs a positive duration_s");
      f.offset_ned_m = r.vec3(item["offset_m"], "gnss_faults.offset_m", YamlReader::Sign::kAny);
      c.gnss_faults.push_back(f);
    }
  }
  if (const auto m = root["motion"]) {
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
  if (const auto a = root["motion_adapt"]) parse_motion_adapt(a, r, c.motion_adapt);
  if (const auto out = root["output"]) {
    r.require_map(out, "output");
    r.check_keys(out, "output.", {"dir", "kfgins"});
    if (out["dir"]) c.output_dir = r.text(out["dir"], "output.dir");
    if (out["kfgins"]) c.output_kfgins = r.boolean(out["kfgins"], "output.kfgins");
  }
  return c;
}

RunConfig load_run_config(const std::filesystem::path& file,
                          const std::vector<ConfigOverride>& overrides) {
  return parse_run_config(read_file(file), file.string(), overrides);
}

RunConfig load_run_config_or_defaults(const std::filesystem::path& file,
                                      const std::vector<ConfigOverride>& overrides) {
  if (!file.empty()) return load_run_config(file, overrides);
  if (overrides.empty()) return default_run_config();
  RunConfig c = parse_run_config("", "the defaults", overrides);
  c.source.clear();
  return c;
}

std::vector<filter::Outage> parse_outage_list(const std::string& text,
                                              const std::string& option_name) {
  std::vector<filter::Outage> out;
  for (auto item : split_fields(text, ',')) {
    const auto colon = item.find(':');
    if (colon == std::string_view::npos)
      throw InputError(fmt::format("{}: '{}' is not start_s:length_s", option_name, item));
    const Location loc{option_name, 0};
    const double s = parse_double(item.substr(0, colon), loc, "start_s");
    const double l = parse_double(item.substr(colon + 1), loc, "length_s");
    if (s < 0.0 || !(l > 0.0))
      throw InputError(
          fmt::format("{}: '{}': start must be >= 0 and length > 0", option_name, item));
    out.push_back({s, l});
  }
  if (out.empty()) throw InputError(fmt::format("{}: empty outage list", option_name));
  return out;
}

}  // namespace dkf::app
