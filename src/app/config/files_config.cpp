#include "app/config/files_config.hpp"

#include <fmt/format.h>

#include <array>
#include <cstdio>
#include <initializer_list>
#include <set>

#include "common/error.hpp"

namespace dkf::app {

// The readers' primitives this layer builds on (io/).
using io::check_axes;
using io::CivilDate;
using io::CsvImuFormat;
using io::FilesConfig;
using io::NmeaOptions;
using io::parse_axis_token;
using io::rtk_quality_from_name;
using io::RtklibPosOptions;
using io::UbxOptions;
using io::valid_date;
using io::YamlReader;

namespace fs = std::filesystem;

namespace {

// Paths inside data.imu / data.gnss / data.reference are relative to the YAML file's folder.
fs::path resolve_path(const YamlReader& r, const YAML::Node& n, const std::string& key,
                      const fs::path& base) {
  const std::string text = r.text(n, key);
  if (text.empty()) r.fail_at(n, key, "empty path");
  const fs::path p(text);
  return p.is_absolute() || base.empty() ? p : base / p;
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
    f.kind = r.one_of(n["kind"], pre + ".kind", {"rate", "increment"}) == "rate"
                 ? ImuSample::Kind::kRate
                 : ImuSample::Kind::kIncrement;
  // Units default to the kind's SI units.
  f.accel_unit = f.kind == ImuSample::Kind::kRate ? F::AccelUnit::kMps2 : F::AccelUnit::kMps;
  f.gyro_unit = f.kind == ImuSample::Kind::kRate ? F::GyroUnit::kRadps : F::GyroUnit::kRad;
  if (n["accel_unit"]) {
    const std::string u = r.one_of(n["accel_unit"], pre + ".accel_unit", {"mps2", "g", "mps"});
    f.accel_unit = u == "mps2" ? F::AccelUnit::kMps2
                   : u == "g"  ? F::AccelUnit::kG
                               : F::AccelUnit::kMps;
  }
  if (n["gyro_unit"]) {
    const std::string u =
        r.one_of(n["gyro_unit"], pre + ".gyro_unit", {"radps", "dps", "rad", "deg"});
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
    const std::string u = r.one_of(n["time_unit"], pre + ".time_unit", {"s", "ms", "us", "ns"});
    f.time_unit_s = u == "s" ? 1.0 : u == "ms" ? 1e-3 : u == "us" ? 1e-6 : 1e-9;
  }
  if (n["time_offset_s"]) f.time_offset_s = r.number(n["time_offset_s"], pre + ".time_offset_s");
  if (n["time_source"])
    f.time_source =
        r.one_of(n["time_source"], pre + ".time_source", {"column", "rtklib_tag"}) == "column"
            ? F::TimeSource::kColumn
            : F::TimeSource::kRtklibTag;
  if (n["time_base"]) {
    if (f.time_source != F::TimeSource::kColumn)
      r.fail_at(n["time_base"], pre + ".time_base",
                "only with time_source column (the tag gives GPST)");
    const std::string b =
        r.one_of(n["time_base"], pre + ".time_base", {"gps", "gps_sow", "unix_gpst"});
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

// The quality weights of RTKLIB solutions, also those of the receiver formats (whose own keys are
// `extra`, parsed by the caller).
RtklibPosOptions parse_rtklib_options(const YamlReader& r, const YAML::Node& n,
                                      const std::string& pre,
                                      std::initializer_list<std::string> extra = {}) {
  r.require_map(n, pre);
  std::set<std::string> keys{"quality_factor", "floor_m", "floor_v_mps", "keep_quality"};
  keys.insert(extra.begin(), extra.end());
  r.check_keys(n, pre + ".", keys);
  RtklibPosOptions o;
  if (const auto q = n["quality_factor"]) {
    const std::string k = pre + ".quality_factor";
    r.require_map(q, k);
    r.check_keys(q, k + ".", {"fix", "float", "sbas", "dgps", "single", "ppp"});
    for (const auto& kv : q)
      o.quality_factor[rtk_quality_from_name(kv.first.Scalar())] =
          r.positive(kv.second, k + "." + kv.first.Scalar());
  }
  if (n["floor_m"]) o.floor_m = r.vec3(n["floor_m"], pre + ".floor_m", YamlReader::Sign::kAny);
  if (n["floor_v_mps"])
    o.floor_v_mps = r.vec3(n["floor_v_mps"], pre + ".floor_v_mps", YamlReader::Sign::kAny);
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

NmeaOptions parse_nmea_options(const YamlReader& r, const YAML::Node& n, const std::string& pre) {
  NmeaOptions o;
  o.weights = parse_rtklib_options(
      r, n, pre,
      {"uere_m", "vertical_ratio", "velocity", "sigma_v_h_mps", "sigma_v_d_mps", "date"});
  if (n["uere_m"]) o.uere_m = r.positive(n["uere_m"], pre + ".uere_m");
  if (n["vertical_ratio"])
    o.vertical_ratio = r.positive(n["vertical_ratio"], pre + ".vertical_ratio");
  if (n["velocity"])
    o.velocity = r.one_of(n["velocity"], pre + ".velocity", {"none", "horizontal"}) == "none"
                     ? NmeaOptions::Velocity::kNone
                     : NmeaOptions::Velocity::kHorizontal;
  if (n["sigma_v_h_mps"]) o.sigma_v_h_mps = r.positive(n["sigma_v_h_mps"], pre + ".sigma_v_h_mps");
  if (n["sigma_v_d_mps"]) o.sigma_v_d_mps = r.positive(n["sigma_v_d_mps"], pre + ".sigma_v_d_mps");
  if (const auto d = n["date"]) {
    const std::string text = r.text(d, pre + ".date");
    CivilDate date;
    char dash1 = 0, dash2 = 0;
    int used = 0;
    if (std::sscanf(text.c_str(), "%4d%c%2d%c%2d%n", &date.year, &dash1, &date.month, &dash2,
                    &date.day, &used) != 5 ||
        used != static_cast<int>(text.size()) || dash1 != '-' || dash2 != '-' || !valid_date(date))
      r.fail_at(d, pre + ".date", fmt::format("'{}' is not a UTC date YYYY-MM-DD", text));
    o.date = date;
  }
  return o;
}

UbxOptions parse_ubx_options(const YamlReader& r, const YAML::Node& n, const std::string& pre) {
  UbxOptions o;
  o.weights = parse_rtklib_options(r, n, pre, {"gps_week", "velocity"});
  if (n["gps_week"])
    o.gps_week = static_cast<int>(r.whole(n["gps_week"], pre + ".gps_week", 0, 100000));
  if (n["velocity"]) o.velocity = r.boolean(n["velocity"], pre + ".velocity");
  return o;
}

// The options map of a stream's format (rtklib, nmea, ubx): only with that format.
template <class Stream>
void parse_format_options(const YamlReader& r, const YAML::Node& s, const std::string& pre,
                          Stream& out) {
  if (s["rtklib"]) {
    if (out.format != "rtklib_pos")
      r.fail_at(s["rtklib"], pre + ".rtklib", "only with " + pre + ".format rtklib_pos");
    out.rtklib = parse_rtklib_options(r, s["rtklib"], pre + ".rtklib");
  }
  if (s["nmea"]) {
    if (out.format != "nmea")
      r.fail_at(s["nmea"], pre + ".nmea", "only with " + pre + ".format nmea");
    out.nmea = parse_nmea_options(r, s["nmea"], pre + ".nmea");
  }
  if (s["ubx"]) {
    if (out.format != "ubx") r.fail_at(s["ubx"], pre + ".ubx", "only with " + pre + ".format ubx");
    out.ubx = parse_ubx_options(r, s["ubx"], pre + ".ubx");
  }
}

}  // namespace

void parse_files_section(const YamlReader& r, const YAML::Node& d, FilesConfig& fc,
                         const fs::path& base) {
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
      fc.imu.format = r.one_of(imu["format"], "data.imu.format", {"csv", "kfgins", "dkf"});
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
    r.check_keys(gnss, "data.gnss.", {"path", "format", "rtklib", "nmea", "ubx"});
    if (!gnss["path"]) r.fail_at(gnss, "data.gnss.path", "missing");
    fc.gnss.path = resolve_path(r, gnss["path"], "data.gnss.path", base);
    if (gnss["format"])
      fc.gnss.format = r.one_of(gnss["format"], "data.gnss.format",
                                {"rtklib_pos", "kfgins", "dkf", "nmea", "ubx"});
    parse_format_options(r, gnss, "data.gnss", fc.gnss);
  }
  if (const auto ref = d["reference"]) {
    r.require_map(ref, "data.reference");
    r.check_keys(ref, "data.reference.", {"path", "format", "rtklib", "nmea", "ubx"});
    if (!ref["path"]) r.fail_at(ref, "data.reference.path", "missing");
    fc.reference.path = resolve_path(r, ref["path"], "data.reference.path", base);
    if (ref["format"])
      fc.reference.format = r.one_of(ref["format"], "data.reference.format",
                                     {"rtklib_pos", "kfgins_nav", "dkf", "nmea", "ubx"});
    parse_format_options(r, ref, "data.reference", fc.reference);
  }
  if (d["gps_week"])
    fc.gps_week = static_cast<int>(r.whole(d["gps_week"], "data.gps_week", 0, 100000));
}

}  // namespace dkf::app
