#include "io/config.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <functional>
#include <map>
#include <set>

#include "common/error.hpp"
#include "common/units.hpp"
#include "io/dkf_csv.hpp"
#include "io/kfgins.hpp"
#include "io/text_reader.hpp"
#include "io/yaml_reader.hpp"

namespace dkf::io {

namespace {

namespace fs = std::filesystem;

// Paths inside data.imu / data.gnss / data.reference are relative to the YAML file's folder.
fs::path resolve_path(const YamlReader& r, const YAML::Node& n, const std::string& key,
                      const fs::path& base) {
  const std::string text = r.text(n, key);
  if (text.empty()) r.fail_at(n, key, "empty path");
  const fs::path p(text);
  return p.is_absolute() || base.empty() ? p : base / p;
}

std::string one_of(const YamlReader& r, const YAML::Node& n, const std::string& key,
                   const std::vector<std::string>& allowed) {
  const std::string v = r.text(n, key);
  for (const auto& a : allowed)
    if (v == a) return v;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  r.fail_at(n, key, fmt::format("'{}' is not one of {}", v, list));
}

/// The position of the value in `allowed` (for enums listed in the same order).
int index_of(const YamlReader& r, const YAML::Node& n, const std::string& key,
             const std::vector<std::string>& allowed) {
  const std::string v = one_of(r, n, key, allowed);
  return static_cast<int>(std::find(allowed.begin(), allowed.end(), v) - allowed.begin());
}

std::size_t column(const YamlReader& r, const YAML::Node& n, const std::string& key) {
  return static_cast<std::size_t>(r.whole(n, key, 0, 10000));
}

std::array<std::size_t, 3> columns3(const YamlReader& r, const YAML::Node& n,
                                    const std::string& key) {
  if (!n.IsSequence() || n.size() != 3)
    r.fail_at(n, key, "expected a list of three 0-based column indices");
  return {column(r, n[0], key), column(r, n[1], key), column(r, n[2], key)};
}

CsvImuFormat parse_csv_imu_format(const YamlReader& r, const YAML::Node& n, const std::string& pre,
                                  const fs::path& base) {
  r.require_map(n, pre);
  r.check_keys(n, pre + ".",
               {"delimiter", "header_lines", "comment_prefix", "field_count", "columns", "kind",
                "accel_unit", "gyro_unit", "axes", "time_unit", "time_offset_s", "time_source",
                "time_base", "tag_path", "skip_malformed_lines"});
  CsvImuFormat f;
  using F = CsvImuFormat;
  if (const auto d = n["delimiter"]) {
    const std::string v = r.text(d, pre + ".delimiter");
    if (v == "," || v == ";" || v == "|")
      f.delimiter = v[0];
    else if (v == "tab" || v == "\t")
      f.delimiter = '\t';
    else if (v == "space" || v == " ")
      f.delimiter = ' ';
    else
      r.fail_at(d, pre + ".delimiter",
                fmt::format("'{}' is not one of ',', ';', '|', tab, space", v));
  }
  if (n["header_lines"])
    f.header_lines =
        static_cast<std::size_t>(r.whole(n["header_lines"], pre + ".header_lines", 0, 1000000));
  if (n["comment_prefix"]) f.comment_prefix = r.text(n["comment_prefix"], pre + ".comment_prefix");
  if (n["field_count"])
    f.field_count =
        static_cast<std::size_t>(r.whole(n["field_count"], pre + ".field_count", 0, 10001));
  if (const auto c = n["columns"]) {
    const std::string k = pre + ".columns";
    r.require_map(c, k);
    r.check_keys(c, k + ".", {"time", "gyro", "accel"});
    if (c["time"]) f.time_column = column(r, c["time"], k + ".time");
    if (c["gyro"]) f.gyro_columns = columns3(r, c["gyro"], k + ".gyro");
    if (c["accel"]) f.accel_columns = columns3(r, c["accel"], k + ".accel");
  }
  if (n["kind"])
    f.kind = one_of(r, n["kind"], pre + ".kind", {"rate", "increment"}) == "rate"
                 ? ImuSample::Kind::kRate
                 : ImuSample::Kind::kIncrement;
  // Units default to the kind's SI units.
  f.accel_unit = f.kind == ImuSample::Kind::kRate ? F::AccelUnit::kMps2 : F::AccelUnit::kMps;
  f.gyro_unit = f.kind == ImuSample::Kind::kRate ? F::GyroUnit::kRadps : F::GyroUnit::kRad;
  if (n["accel_unit"]) {
    const std::string u = one_of(r, n["accel_unit"], pre + ".accel_unit", {"mps2", "g", "mps"});
    f.accel_unit = u == "mps2" ? F::AccelUnit::kMps2
                   : u == "g"  ? F::AccelUnit::kG
                               : F::AccelUnit::kMps;
  }
  if (n["gyro_unit"]) {
    const std::string u =
        one_of(r, n["gyro_unit"], pre + ".gyro_unit", {"radps", "dps", "rad", "deg"});
    f.gyro_unit = u == "radps" ? F::GyroUnit::kRadps
                  : u == "dps" ? F::GyroUnit::kDps
                  : u == "rad" ? F::GyroUnit::kRad
                               : F::GyroUnit::kDeg;
  }
  if (const auto a = n["axes"]) {
    const std::string k = pre + ".axes";
    if (!a.IsSequence() || a.size() != 3)
      r.fail_at(a, k, "expected three signed file axes for body x, y, z, e.g. [x, -y, -z]");
    for (int i = 0; i < 3; ++i) {
      f.axes[i] = parse_axis_token(r.text(a[i], k));
      if (f.axes[i] == 0)
        r.fail_at(a[i], k,
                  fmt::format("'{}' is not x, y or z with an optional sign", a[i].Scalar()));
    }
    if (const std::string e = check_axes(f.axes); !e.empty()) r.fail_at(a, k, e);
  }
  if (n["time_unit"]) {
    const std::string u = one_of(r, n["time_unit"], pre + ".time_unit", {"s", "ms", "us", "ns"});
    f.time_unit_s = u == "s" ? 1.0 : u == "ms" ? 1e-3 : u == "us" ? 1e-6 : 1e-9;
  }
  if (n["time_offset_s"]) f.time_offset_s = r.number(n["time_offset_s"], pre + ".time_offset_s");
  if (n["time_source"])
    f.time_source =
        one_of(r, n["time_source"], pre + ".time_source", {"column", "rtklib_tag"}) == "column"
            ? F::TimeSource::kColumn
            : F::TimeSource::kRtklibTag;
  if (n["time_base"]) {
    if (f.time_source != F::TimeSource::kColumn)
      r.fail_at(n["time_base"], pre + ".time_base",
                "only with time_source column (the tag gives GPST)");
    const std::string b =
        one_of(r, n["time_base"], pre + ".time_base", {"gps", "gps_sow", "unix_gpst"});
    f.time_base = b == "gps"       ? F::TimeBase::kGps
                  : b == "gps_sow" ? F::TimeBase::kGpsSow
                                   : F::TimeBase::kUnixGpst;
  }
  if (n["tag_path"]) {
    if (f.time_source != F::TimeSource::kRtklibTag)
      r.fail_at(n["tag_path"], pre + ".tag_path", "only with time_source rtklib_tag");
    f.tag_path = resolve_path(r, n["tag_path"], pre + ".tag_path", base);
  }
  if (n["skip_malformed_lines"])
    f.skip_malformed_lines = r.boolean(n["skip_malformed_lines"], pre + ".skip_malformed_lines");
  if (const std::string e = check_csv_imu_format(f); !e.empty()) r.fail_at(n, pre, e);
  return f;
}

int quality_of(const YamlReader& r, const YAML::Node& n, const std::string& key) {
  if (n.IsScalar()) {
    const int q = rtk_quality_from_name(n.Scalar());
    if (q != 0) return q;
  }
  r.fail_at(n, key,
            fmt::format("'{}' is not one of fix, float, sbas, dgps, single, ppp",
                        n.IsScalar() ? n.Scalar() : std::string("(not a name)")));
}

RtklibPosOptions parse_rtklib_options(const YamlReader& r, const YAML::Node& n,
                                      const std::string& pre) {
  r.require_map(n, pre);
  r.check_keys(n, pre + ".", {"quality_factor", "floor_m", "floor_v_mps", "keep_quality"});
  RtklibPosOptions o;
  if (const auto q = n["quality_factor"]) {
    const std::string k = pre + ".quality_factor";
    r.require_map(q, k);
    r.check_keys(q, k + ".", {"fix", "float", "sbas", "dgps", "single", "ppp"});
    for (const auto& kv : q)
      o.quality_factor[rtk_quality_from_name(kv.first.Scalar())] =
          r.positive(kv.second, k + "." + kv.first.Scalar());
  }
  if (n["floor_m"]) o.floor_m = r.vec3(n["floor_m"], pre + ".floor_m", false);
  if (n["floor_v_mps"]) o.floor_v_mps = r.vec3(n["floor_v_mps"], pre + ".floor_v_mps", false);
  if (o.floor_m.minCoeff() < 0.0) r.fail_at(n["floor_m"], pre + ".floor_m", "must not be negative");
  if (o.floor_v_mps.minCoeff() < 0.0)
    r.fail_at(n["floor_v_mps"], pre + ".floor_v_mps", "must not be negative");
  if (const auto l = n["keep_quality"]) {
    const std::string k = pre + ".keep_quality";
    if (!l.IsSequence() || l.size() == 0)
      r.fail_at(l, k, "expected a non-empty list of fix, float, sbas, dgps, single, ppp");
    o.keep.fill(false);
    for (const auto& e : l) o.keep[quality_of(r, e, k)] = true;
  }
  return o;
}

void parse_files(const YamlReader& r, const YAML::Node& d, FilesConfig& fc, const fs::path& base) {
  const auto imu = d["imu"];
  const auto gnss = d["gnss"];
  if (!imu) r.fail_at(d, "data.imu", "data.format files needs data.imu (path, format)");
  if (!gnss) r.fail_at(d, "data.gnss", "data.format files needs data.gnss (path, format)");
  {
    r.require_map(imu, "data.imu");
    r.check_keys(imu, "data.imu.", {"path", "format", "csv"});
    if (!imu["path"]) r.fail_at(imu, "data.imu.path", "missing");
    fc.imu.path = resolve_path(r, imu["path"], "data.imu.path", base);
    if (imu["format"])
      fc.imu.format = one_of(r, imu["format"], "data.imu.format", {"csv", "kfgins", "dkf"});
    if (imu["csv"]) {
      if (fc.imu.format != "csv")
        r.fail_at(imu["csv"], "data.imu.csv", "only with data.imu.format csv");
      fc.imu.csv = parse_csv_imu_format(r, imu["csv"], "data.imu.csv", base);
    } else if (fc.imu.format == "csv") {
      r.fail_at(imu, "data.imu.csv",
                "data.imu.format csv needs the csv map (columns, units, axes)");
    }
  }
  {
    r.require_map(gnss, "data.gnss");
    r.check_keys(gnss, "data.gnss.", {"path", "format", "rtklib"});
    if (!gnss["path"]) r.fail_at(gnss, "data.gnss.path", "missing");
    fc.gnss.path = resolve_path(r, gnss["path"], "data.gnss.path", base);
    if (gnss["format"])
      fc.gnss.format =
          one_of(r, gnss["format"], "data.gnss.format", {"rtklib_pos", "kfgins", "dkf"});
    if (gnss["rtklib"]) {
      if (fc.gnss.format != "rtklib_pos")
        r.fail_at(gnss["rtklib"], "data.gnss.rtklib", "only with data.gnss.format rtklib_pos");
      fc.gnss.rtklib = parse_rtklib_options(r, gnss["rtklib"], "data.gnss.rtklib");
    }
  }
  if (const auto ref = d["reference"]) {
    r.require_map(ref, "data.reference");
    r.check_keys(ref, "data.reference.", {"path", "format", "rtklib"});
    if (!ref["path"]) r.fail_at(ref, "data.reference.path", "missing");
    fc.reference.path = resolve_path(r, ref["path"], "data.reference.path", base);
    if (ref["format"])
      fc.reference.format =
          one_of(r, ref["format"], "data.reference.format", {"rtklib_pos", "kfgins_nav", "dkf"});
    if (ref["rtklib"]) {
      if (fc.reference.format != "rtklib_pos")
        r.fail_at(ref["rtklib"], "data.reference.rtklib",
                  "only with data.reference.format rtklib_pos");
      fc.reference.rtklib = parse_rtklib_options(r, ref["rtklib"], "data.reference.rtklib");
    }
  }
  if (d["gps_week"])
    fc.gps_week = static_cast<int>(r.whole(d["gps_week"], "data.gps_week", 0, 100000));
}

}  // namespace

RunConfig default_run_config() {
  RunConfig c;
  c.run.ekf.imu = filter::ImuErrorModel::from_datasheet(0.2, 0.05, 2.0, 50.0, 3600.0, 3600.0);
  return c;
}

RunConfig parse_run_config(const std::string& yaml_text, const std::string& source_name) {
  RunConfig c = default_run_config();
  c.source = source_name;
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(
        fmt::format("{}:{}: YAML syntax error: {}", source_name, e.mark.line + 1, e.msg));
  }
  if (root.IsNull()) return c;
  const YamlReader r(source_name);
  r.require_map(root, "(top level)");
  r.check_keys(root, "", {"data", "imu", "filter", "outages", "study", "output", "deep", "align"});

  if (const auto d = root["data"]) {
    r.require_map(d, "data");
    r.check_keys(d, "data.",
                 {"format", "path", "gnss_rate_hz", "gnss_sigma_m", "gnss_sigma_v_mps",
                  "use_data_sigma", "vertical_factor", "imu", "gnss", "reference", "gps_week"});
    if (d["format"]) {
      c.data.format = r.text(d["format"], "data.format");
      if (c.data.format != "kitti_oxts" && c.data.format != "kitti_csv" &&
          c.data.format != "dkf_csv" && c.data.format != "files")
        r.fail_at(
            d["format"], "data.format",
            fmt::format("'{}' is not one of kitti_oxts, kitti_csv, dkf_csv, files", c.data.format));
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
      parse_files(r, d, c.data.files, fs::path(source_name).parent_path());
    if (d["path"]) c.data.path = r.text(d["path"], "data.path");
    if (d["gnss_rate_hz"])
      c.data.kitti.gnss_rate_hz = r.non_negative(d["gnss_rate_hz"], "data.gnss_rate_hz");
    if (d["gnss_sigma_m"])
      c.data.kitti.gnss_sigma_m = r.vec3(d["gnss_sigma_m"], "data.gnss_sigma_m", true);
    if (d["gnss_sigma_v_mps"])
      c.data.kitti.gnss_sigma_v_mps = r.vec3(d["gnss_sigma_v_mps"], "data.gnss_sigma_v_mps", true);
    if (d["use_data_sigma"])
      c.data.kitti.use_pos_accuracy = r.boolean(d["use_data_sigma"], "data.use_data_sigma");
    if (d["vertical_factor"])
      c.data.kitti.vertical_factor = r.positive(d["vertical_factor"], "data.vertical_factor");
  }
  if (const auto m = root["imu"]) {
    r.require_map(m, "imu");
    r.check_keys(m, "imu.",
                 {"arw_deg_sqrt_h", "vrw_mps_sqrt_h", "gyro_bias_deg_h", "acc_bias_mgal",
                  "gyro_bias_tau_s", "acc_bias_tau_s", "gyro_lag_s"});
    auto& im = c.run.ekf.imu;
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
      c.run.gyro_lag_s = r.number(m["gyro_lag_s"], "imu.gyro_lag_s");
      if (std::abs(c.run.gyro_lag_s) > 1.0)
        r.fail_at(m["gyro_lag_s"], "imu.gyro_lag_s", "must be within +-1 s");
    }
  }
  if (const auto f = root["filter"]) {
    r.require_map(f, "filter");
    r.check_keys(f, "filter.",
                 {"lever_arm_m", "init_sigma_pos_m", "init_sigma_vel_mps", "init_sigma_att_deg",
                  "innovation_gate_chi2", "max_imu_gap_s", "gap_accel_sigma_mps2",
                  "gap_rate_sigma_dps", "gnss_time_tolerance_s", "gnss_velocity",
                  "drop_interpolated_imu", "nhc_sigma_mps", "nhc_interval_s"});
    auto& e = c.run.ekf;
    if (f["lever_arm_m"]) e.lever_arm_b_m = r.vec3(f["lever_arm_m"], "filter.lever_arm_m", false);
    if (f["init_sigma_pos_m"])
      e.initial.pos_m = r.vec3(f["init_sigma_pos_m"], "filter.init_sigma_pos_m", true);
    if (f["init_sigma_vel_mps"])
      e.initial.vel_mps = r.vec3(f["init_sigma_vel_mps"], "filter.init_sigma_vel_mps", true);
    if (f["init_sigma_att_deg"])
      e.initial.att_rad =
          r.vec3(f["init_sigma_att_deg"], "filter.init_sigma_att_deg", true) * units::kDegToRad;
    if (f["innovation_gate_chi2"])
      e.innovation_gate_chi2 =
          r.non_negative(f["innovation_gate_chi2"], "filter.innovation_gate_chi2");
    if (f["max_imu_gap_s"])
      c.run.max_imu_gap_s = r.positive(f["max_imu_gap_s"], "filter.max_imu_gap_s");
    if (f["gap_accel_sigma_mps2"])
      c.run.gap_accel_sigma_mps2 =
          r.positive(f["gap_accel_sigma_mps2"], "filter.gap_accel_sigma_mps2");
    if (f["nhc_sigma_mps"])
      c.run.nhc_sigma_mps = r.non_negative(f["nhc_sigma_mps"], "filter.nhc_sigma_mps");
    if (f["nhc_interval_s"])
      c.run.nhc_interval_s = r.positive(f["nhc_interval_s"], "filter.nhc_interval_s");
    if (f["drop_interpolated_imu"])
      c.run.drop_interpolated_imu =
          r.boolean(f["drop_interpolated_imu"], "filter.drop_interpolated_imu");
    if (f["gnss_velocity"])
      c.run.gnss_velocity = r.boolean(f["gnss_velocity"], "filter.gnss_velocity");
    if (f["gap_rate_sigma_dps"])
      c.run.gap_rate_sigma_radps =
          r.positive(f["gap_rate_sigma_dps"], "filter.gap_rate_sigma_dps") * units::kDegToRad;
    if (f["gnss_time_tolerance_s"])
      c.run.gnss_time_tolerance_s =
          r.positive(f["gnss_time_tolerance_s"], "filter.gnss_time_tolerance_s");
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
        c.run.outages.list.push_back({r.non_negative(p[0], "outages.list start_s"),
                                      r.positive(p[1], "outages.list length_s")});
      }
    }
    if (const auto p = o["periodic"]) {
      r.require_map(p, "outages.periodic");
      r.check_keys(p, "outages.periodic.", {"start_s", "period_s", "length_s"});
      if (!p["period_s"] || !p["length_s"])
        r.fail_at(p, "outages.periodic", "needs period_s and length_s");
      c.run.outages.periodic_start_s =
          p["start_s"] ? r.non_negative(p["start_s"], "outages.periodic.start_s") : 0.0;
      c.run.outages.periodic_period_s = r.positive(p["period_s"], "outages.periodic.period_s");
      c.run.outages.periodic_length_s = r.positive(p["length_s"], "outages.periodic.length_s");
      if (c.run.outages.periodic_length_s >= c.run.outages.periodic_period_s)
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
    eval::PrepareOptions& p = c.data.align;
    // The enums in the order of their names.
    if (a["mode"])
      p.align = static_cast<eval::PrepareOptions::Align>(
          index_of(r, a["mode"], "align.mode", {"auto", "reference", "track"}));
    if (a["mounting"])
      p.mounting = static_cast<eval::PrepareOptions::Mounting>(
          index_of(r, a["mounting"], "align.mounting", {"none", "given", "estimate"}));
    if (a["mounting_rpy_deg"]) {
      if (p.mounting != eval::PrepareOptions::Mounting::kGiven)
        r.fail_at(a["mounting_rpy_deg"], "align.mounting_rpy_deg",
                  "only with align.mounting: given");
      p.mounting_rpy_rad =
          r.vec3(a["mounting_rpy_deg"], "align.mounting_rpy_deg", false) * units::kDegToRad;
    } else if (p.mounting == eval::PrepareOptions::Mounting::kGiven) {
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
  c.data.align.lever_arm_b_m = c.run.ekf.lever_arm_b_m;
  if (const auto out = root["output"]) {
    r.require_map(out, "output");
    r.check_keys(out, "output.", {"dir", "kfgins"});
    if (out["dir"]) c.output_dir = r.text(out["dir"], "output.dir");
    if (out["kfgins"]) c.output_kfgins = r.boolean(out["kfgins"], "output.kfgins");
  }
  return c;
}

eval::StudyPlan study_plan(const StudyConfig& c) {
  eval::StudyPlan p;
  p.enabled = c.enabled;
  p.lengths_s = c.lengths_s;
  p.per_length = c.per_length;
  p.first_start_s = c.first_start_s;
  p.last_end_s = c.last_end_s;
  return p;
}

RunConfig load_run_config(const std::filesystem::path& file) {
  return parse_run_config(read_file(file), file.string());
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

namespace {

// Each stream's times are either GPS seconds since 1980-01-06 ("absolute") or seconds of the GPS
// week; dkf's own CSV files keep whatever base they were written with, taken as absolute.
struct Stream {
  bool seconds_of_week = false;
  std::string what;  ///< for messages: "data.imu (file)"
};

[[noreturn]] void unknown_format(const std::string& key, const std::string& format) {
  throw InputError(fmt::format("{}: '{}' is not a format of this stream", key, format));
}

void span_check(double a0, double a1, const std::string& a, double b0, double b1,
                const std::string& b) {
  // Streams on different time bases (seconds of week against dated, a forgotten offset) do not
  // overlap at all; say so rather than let the filter run on nothing.
  if (b1 < a0 || b0 > a1)
    throw InputError(
        fmt::format("{} spans {:.3f} .. {:.3f} s and {} spans {:.3f} .. {:.3f} s: they "
                    "do not overlap (different time bases? see data.gps_week and the "
                    "CSV time_base / time_offset_s)",
                    a, a0, a1, b, b0, b1));
}

}  // namespace

Dataset load_files_dataset(const FilesConfig& cfg, FilesReport* report) {
  FilesReport rep;
  Dataset ds;
  ds.name =
      fmt::format("{} + {}", cfg.imu.path.filename().string(), cfg.gnss.path.filename().string());
  Stream imu{false, fmt::format("data.imu ({})", cfg.imu.path.string())};
  Stream gnss{false, fmt::format("data.gnss ({})", cfg.gnss.path.string())};
  Stream ref{false, fmt::format("data.reference ({})", cfg.reference.path.string())};
  if (cfg.imu.format == "csv") {
    CsvImuData d = read_csv_imu(cfg.imu.path, cfg.imu.csv);
    ds.imu = std::move(d.samples);
    rep.imu = d.report;
    imu.seconds_of_week = d.report.seconds_of_week;
  } else if (cfg.imu.format == "dkf") {
    ds.imu = read_imu_csv(cfg.imu.path);
  } else if (cfg.imu.format == "kfgins") {
    ds.imu = read_kfgins_imu(cfg.imu.path);
    imu.seconds_of_week = true;
  } else {
    unknown_format("data.imu.format", cfg.imu.format);
  }
  if (ds.imu.empty()) throw InputError(fmt::format("{}: no IMU records", cfg.imu.path.string()));
  if (cfg.gnss.format == "rtklib_pos") {
    RtklibPosData d = read_rtklib_pos(cfg.gnss.path, cfg.gnss.rtklib);
    ds.gnss = std::move(d.fixes);
    rep.gnss_dropped_by_quality = d.dropped_by_quality;
  } else if (cfg.gnss.format == "dkf") {
    ds.gnss = read_gnss_csv(cfg.gnss.path);
  } else if (cfg.gnss.format == "kfgins") {
    ds.gnss = read_kfgins_gnss(cfg.gnss.path);
    gnss.seconds_of_week = true;
  } else {
    unknown_format("data.gnss.format", cfg.gnss.format);
  }
  if (ds.gnss.empty()) throw InputError(fmt::format("{}: no GNSS fixes", cfg.gnss.path.string()));
  const bool with_ref = !cfg.reference.path.empty();
  if (with_ref) {
    if (cfg.reference.format == "rtklib_pos") {
      const RtklibPosData d = read_rtklib_pos(cfg.reference.path, cfg.reference.rtklib);
      ds.reference = rtklib_reference_track(d);
      ds.reference_has_velocity = d.has_velocity;
      ds.reference_has_attitude = false;
      rep.reference_dropped_by_quality = d.dropped_by_quality;
    } else if (cfg.reference.format == "dkf") {
      ds.reference = read_truth_csv(cfg.reference.path);
    } else if (cfg.reference.format == "kfgins_nav") {
      KfginsNav nav = read_kfgins_nav(cfg.reference.path);
      ds.reference = std::move(nav.states);
      ref.seconds_of_week = !nav.has_week;
    } else {
      unknown_format("data.reference.format", cfg.reference.format);
    }
  }

  // One time base: seconds of week become absolute with data.gps_week; mixing without it is an
  // error since the streams would be a week's worth of seconds apart.
  const bool any_sow =
      imu.seconds_of_week || gnss.seconds_of_week || (with_ref && ref.seconds_of_week);
  const bool any_abs =
      !imu.seconds_of_week || !gnss.seconds_of_week || (with_ref && !ref.seconds_of_week);
  if (any_sow && any_abs && cfg.gps_week < 0)
    throw InputError(
        "data.gps_week: needed: some data files give seconds of the GPS week, others dated GPS "
        "times");
  const double week_s = cfg.gps_week >= 0 ? cfg.gps_week * 604800.0 : 0.0;
  auto shift = [&](bool sow, auto& records) {
    if (sow && cfg.gps_week >= 0)
      for (auto& x : records) x.t_s += week_s;
  };
  shift(imu.seconds_of_week, ds.imu);
  shift(gnss.seconds_of_week, ds.gnss);
  shift(ref.seconds_of_week, ds.reference);
  rep.seconds_of_week = any_sow && cfg.gps_week < 0;

  const double t0 = ds.imu.front().t_s;
  double imu_min = t0, imu_max = t0;
  for (const auto& s : ds.imu)
    imu_min = std::min(imu_min, s.t_s), imu_max = std::max(imu_max, s.t_s);
  span_check(imu_min, imu_max, imu.what, ds.gnss.front().t_s, ds.gnss.back().t_s, gnss.what);
  if (with_ref && !ds.reference.empty())
    span_check(imu_min, imu_max, imu.what, ds.reference.front().t_s, ds.reference.back().t_s,
               ref.what);
  for (auto& s : ds.imu) s.t_s -= t0;
  for (auto& f : ds.gnss) f.t_s -= t0;
  for (auto& s : ds.reference) s.t_s -= t0;
  ds.t0_source_s = t0;
  rep.t0_gps_s = t0;
  if (report) *report = rep;
  return ds;
}

std::optional<double> gps_time_origin(const DataConfig& cfg, const Dataset& ds) {
  // Only the files composition puts t0_source_s on GPST; seconds of week are below one week, GPS
  // seconds of any date after 1980-01-13 above.
  if (cfg.format != "files") return std::nullopt;
  return ds.t0_source_s;
}

Dataset load_dataset(const DataConfig& cfg) {
  return eval::prepare_dataset(read_dataset(cfg), cfg.align);
}

Dataset read_dataset(const DataConfig& cfg) {
  if (cfg.format == "files") {
    // Only --data can set it here (the YAML rejects data.path with files); ignoring it would run
    // on other files than the user named.
    if (!cfg.path.empty())
      throw InputError(fmt::format(
          "data path '{}' (--data) is not used with data.format files: the files are named in "
          "data.imu.path, data.gnss.path and data.reference.path",
          cfg.path.string()));
    FilesReport rep;
    Dataset ds = load_files_dataset(cfg.files, &rep);
    const TagFitReport& tag = rep.imu.tag;
    if (tag.used)
      ds.notes.push_back(fmt::format(
          "IMU times from the RTKLIB time tags {}: {} of {} pairs, sensor clock rate {:.9f}, fit "
          "residual rms {:.2f} ms, max {:.2f} ms{}",
          tag.tag_file.filename().string(), tag.pairs_used, tag.pairs, tag.rate,
          1e3 * tag.rms_residual_s, 1e3 * tag.max_residual_s,
          tag.crlf_assumed ? " (byte positions matched as CR LF lines)" : ""));
    if (rep.imu.skipped_lines > 0)
      ds.notes.push_back(fmt::format("{} malformed IMU lines skipped", rep.imu.skipped_lines));
    if (rep.gnss_dropped_by_quality > 0)
      ds.notes.push_back(
          fmt::format("{} GNSS epochs dropped by their quality flag", rep.gnss_dropped_by_quality));
    if (rep.reference_dropped_by_quality > 0)
      ds.notes.push_back(fmt::format("{} reference epochs dropped by their quality flag",
                                     rep.reference_dropped_by_quality));
    return ds;
  }
  if (cfg.path.empty())
    throw InputError("data.path is not set (give it in the configuration or with --data)");
  if (cfg.format == "kitti_oxts") return read_kitti_oxts(cfg.path, cfg.kitti);
  if (cfg.format == "kitti_csv") return read_kitti_csv(cfg.path, cfg.kitti);
  if (cfg.format == "dkf_csv") return read_dataset_csv(cfg.path);
  throw InputError(fmt::format(
      "data.format '{}' is not one of kitti_oxts, kitti_csv, dkf_csv, files", cfg.format));
}

}  // namespace dkf::io
