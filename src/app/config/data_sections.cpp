// The data: section and the preparation sections that follow the reading (align:, gnss_faults:).
// Parts of parse_run_config (config.cpp), apart for size; each errors with the file, line and key.
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>

#include "app/config/files_config.hpp"
#include "app/config/run_sections.hpp"
#include "common/units.hpp"

namespace dkf::app {

// The readers' primitives this layer builds on (io/).
using io::data_format_names;
using io::data_formats;
using io::DataFormat;
using io::YamlReader;

namespace fs = std::filesystem;

void parse_data_section(const YamlReader& r, const YAML::Node& d, const fs::path& base,
                        RunConfig& c) {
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
  if (c.data.format == "files") parse_files_section(r, d, c.data.files, base);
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

void parse_align_section(const YamlReader& r, const YAML::Node& a, RunConfig& c) {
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
      r.fail_at(a["mounting_rpy_deg"], "align.mounting_rpy_deg", "only with align.mounting: given");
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

void parse_gnss_faults_section(const YamlReader& r, const YAML::Node& g, RunConfig& c) {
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

}  // namespace dkf::app
