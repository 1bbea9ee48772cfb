#include "app/config/profile_reader.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>
#include <vector>

#include "common/error.hpp"
#include "common/units.hpp"
#include "io/common/text_reader.hpp"
#include "io/common/yaml_reader.hpp"

namespace dkf::app {

// The readers' primitives this layer builds on (io/).
using io::read_file;
using io::YamlReader;

namespace {

using sim::Segment;
constexpr double kDeg = units::kDegToRad;

// YamlReader (io/common/yaml_reader.hpp) with the profile files' key paths: "a.b" joined by dots
// and a mapping check before the key check.
class Yaml : public YamlReader {
 public:
  using YamlReader::YamlReader;
  void keys(const YAML::Node& n, const std::string& path,
            const std::set<std::string>& allowed) const {
    require_map(n, path.empty() ? "(top level)" : path);
    check_keys(n, path.empty() ? path : path + ".", allowed);
  }
  static std::string join(const std::string& path, const std::string& k) {
    return path.empty() ? k : path + "." + k;
  }
  /// A whole number >= 0 (seed, repeat).
  std::uint64_t count(const YAML::Node& n, const std::string& key) const {
    return static_cast<std::uint64_t>(whole(n, key, 0, 9'000'000'000'000'000LL));
  }
};

YAML::Node load_yaml(const std::string& text, const std::string& source) {
  try {
    YAML::Node root = YAML::Load(text);
    if (!root.IsDefined() || root.IsNull())
      throw InputError(fmt::format("{}: the file is empty", source));
    return root;
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("{}:{}: YAML syntax error: {}", source, e.mark.line + 1, e.msg));
  }
}

Segment parse_segment(const Yaml& y, const YAML::Node& item, const std::string& path) {
  if (!item.IsMap() || item.size() != 1)
    y.fail_at(
        item, path,
        "expected one segment: a mapping with one key (accelerate, cruise, turn, stop, climb)");
  if (!item.begin()->first.IsScalar())
    y.fail_at(item, path, "a segment's type must be a plain name");
  const std::string type = item.begin()->first.Scalar();
  const YAML::Node p = item.begin()->second;
  const std::string at = path + "." + type;
  Segment s;
  auto get = [&](const char* k) { return p[k]; };
  auto has = [&](const char* k) { return static_cast<bool>(p[k]); };
  auto one_of = [&](const char* a, const char* b) {
    if (has(a) == has(b)) y.fail_at(p, at, fmt::format("give exactly one of {} and {}", a, b));
  };
  if (type == "accelerate") {
    y.keys(p, at, {"to_mps", "to_kmh", "duration_s", "accel_mps2"});
    one_of("to_mps", "to_kmh");
    one_of("duration_s", "accel_mps2");
    s.type = Segment::Type::kAccelerate;
    s.target_speed_mps = has("to_mps") ? y.non_negative(get("to_mps"), at + ".to_mps")
                                       : y.non_negative(get("to_kmh"), at + ".to_kmh") / 3.6;
    if (has("duration_s")) s.duration_s = y.positive(get("duration_s"), at + ".duration_s");
    if (has("accel_mps2")) s.accel_mps2 = y.positive(get("accel_mps2"), at + ".accel_mps2");
  } else if (type == "cruise") {
    y.keys(p, at, {"duration_s", "distance_m"});
    one_of("duration_s", "distance_m");
    s.type = Segment::Type::kCruise;
    if (has("duration_s")) s.duration_s = y.positive(get("duration_s"), at + ".duration_s");
    if (has("distance_m")) s.distance_m = y.positive(get("distance_m"), at + ".distance_m");
  } else if (type == "turn") {
    y.keys(p, at, {"angle_deg", "rate_dps", "radius_m", "ramp_s"});
    if (!has("angle_deg")) y.fail_at(p, at, "angle_deg is required (positive: to the right)");
    one_of("rate_dps", "radius_m");
    s.type = Segment::Type::kTurn;
    s.angle_rad = y.number(get("angle_deg"), at + ".angle_deg") * kDeg;
    if (s.angle_rad == 0.0) y.fail_at(get("angle_deg"), at + ".angle_deg", "must not be zero");
    if (has("rate_dps")) s.yaw_rate_radps = y.positive(get("rate_dps"), at + ".rate_dps") * kDeg;
    if (has("radius_m")) s.radius_m = y.positive(get("radius_m"), at + ".radius_m");
    if (has("ramp_s")) s.ramp_s = y.non_negative(get("ramp_s"), at + ".ramp_s");
  } else if (type == "stop") {
    y.keys(p, at, {"duration_s", "dwell_s"});
    s.type = Segment::Type::kStop;
    if (has("duration_s")) s.duration_s = y.positive(get("duration_s"), at + ".duration_s");
    if (has("dwell_s")) s.dwell_s = y.non_negative(get("dwell_s"), at + ".dwell_s");
  } else if (type == "climb") {
    y.keys(p, at, {"height_m", "duration_s", "ramp_s"});
    if (!has("height_m") || !has("duration_s"))
      y.fail_at(p, at, "height_m and duration_s are required");
    s.type = Segment::Type::kClimb;
    s.height_m = y.number(get("height_m"), at + ".height_m");
    s.duration_s = y.positive(get("duration_s"), at + ".duration_s");
    s.ramp_s = has("ramp_s") ? y.non_negative(get("ramp_s"), at + ".ramp_s")
                             : std::min(2.0, 0.25 * s.duration_s);
  } else {
    y.fail_at(
        item.begin()->first, path,
        fmt::format("unknown segment type '{}' (accelerate, cruise, turn, stop, climb)", type));
  }
  return s;
}

sim::MotionProfile parse_profile_node(const Yaml& y, const YAML::Node& root,
                                      const std::string& path) {
  y.keys(root, path, {"name", "start", "segments", "repeat"});
  sim::MotionProfile prof;
  if (root["name"]) prof.name = y.text(root["name"], Yaml::join(path, "name"));
  const std::string sp = Yaml::join(path, "start");
  const YAML::Node st = root["start"];
  if (!st) y.fail_at(root, sp, "is required (lat_deg, lon_deg, h_m, yaw_deg, speed_mps)");
  y.keys(st, sp, {"lat_deg", "lon_deg", "h_m", "yaw_deg", "speed_mps"});
  for (const char* k : {"lat_deg", "lon_deg", "h_m"})
    if (!st[k]) y.fail_at(st, sp, fmt::format("{} is required", k));
  const double lat = y.number(st["lat_deg"], sp + ".lat_deg");
  if (std::abs(lat) > 89.0)
    y.fail_at(st["lat_deg"], sp + ".lat_deg",
              "must be within +-89 deg (NED is singular at the poles)");
  const double lon = y.number(st["lon_deg"], sp + ".lon_deg");
  if (lon < -180.0 || lon > 360.0)
    y.fail_at(st["lon_deg"], sp + ".lon_deg", "must be within [-180, 360] deg");
  prof.start.lat_rad = lat * kDeg;
  prof.start.lon_rad = lon * kDeg;
  prof.start.h_m = y.number(st["h_m"], sp + ".h_m");
  if (st["yaw_deg"]) prof.start.yaw_rad = y.number(st["yaw_deg"], sp + ".yaw_deg") * kDeg;
  if (st["speed_mps"]) prof.start.speed_mps = y.non_negative(st["speed_mps"], sp + ".speed_mps");

  const std::string gp = Yaml::join(path, "segments");
  const YAML::Node segs = root["segments"];
  if (!segs || !segs.IsSequence() || segs.size() == 0)
    y.fail_at(segs ? segs : root, gp, "expected a non-empty list of segments");
  std::uint64_t repeat = 1;
  if (root["repeat"]) {
    repeat = y.count(root["repeat"], Yaml::join(path, "repeat"));
    if (repeat < 1) y.fail_at(root["repeat"], Yaml::join(path, "repeat"), "must be at least 1");
  }
  std::vector<YAML::Node> nodes;
  std::vector<std::string> paths;
  for (std::uint64_t r = 0; r < repeat; ++r) {
    for (std::size_t i = 0; i < segs.size(); ++i) {
      const std::string at =
          fmt::format("{}[{}]", gp, i) + (repeat > 1 ? fmt::format(" (repeat {})", r + 1) : "");
      prof.segments.push_back(parse_segment(y, segs[i], at));
      nodes.push_back(segs[i]);
      paths.push_back(at);
    }
  }
  try {
    const sim::Trajectory check(prof);
  } catch (const sim::SegmentError& e) {
    const std::size_t i = std::min(e.index(), nodes.size() - 1);
    const std::string what = e.what();
    const std::size_t colon = what.find(": ");
    y.fail_at(nodes[i], paths[i], colon == std::string::npos ? what : what.substr(colon + 2));
  } catch (const InputError& e) {
    y.fail_at(st, sp, e.what());
  }
  return prof;
}

// One sensor triad's terms; the key names carry the units, which differ between gyro and
// accelerometer, so each caller names its own keys and fields.
struct TriadKeys {
  const char *bias, *white, *gm, *rrw, *bi;
};
struct TriadFields {
  double &bias, &scale_factor_ppm, &misalignment_mrad, &white, &gm, &gm_tau_s, &rrw, &bi,
      &bi_tau_min_s, &bi_tau_max_s;
};

void parse_triad(const Yaml& y, const YAML::Node& n, const std::string& path, const TriadKeys& k,
                 const TriadFields& d) {
  y.keys(n, path,
         {k.bias, "scale_factor_ppm", "misalignment_mrad", k.white, k.gm, "gm_tau_s", k.rrw, k.bi,
          "bi_tau_min_s", "bi_tau_max_s"});
  auto set = [&](const std::string& key, double& v) {
    if (n[key]) v = y.non_negative(n[key], path + "." + key);
  };
  set(k.bias, d.bias);
  set("scale_factor_ppm", d.scale_factor_ppm);
  set("misalignment_mrad", d.misalignment_mrad);
  set(k.white, d.white);
  set(k.gm, d.gm);
  if (n["gm_tau_s"]) d.gm_tau_s = y.positive(n["gm_tau_s"], path + ".gm_tau_s");
  set(k.rrw, d.rrw);
  set(k.bi, d.bi);
  if (n["bi_tau_min_s"]) d.bi_tau_min_s = y.positive(n["bi_tau_min_s"], path + ".bi_tau_min_s");
  if (n["bi_tau_max_s"]) d.bi_tau_max_s = y.positive(n["bi_tau_max_s"], path + ".bi_tau_max_s");
  if (d.bi > 0.0 && !(d.bi_tau_max_s > d.bi_tau_min_s))
    y.fail_at(n, path, "bi_tau_max_s must be greater than bi_tau_min_s");
}

void parse_gyro(const Yaml& y, const YAML::Node& n, sim::GyroDatasheet& d) {
  parse_triad(
      y, n, "imu.gyro",
      {"bias_deg_h", "arw_deg_sqrt_h", "gm_sigma_deg_h", "rrw_deg_h_sqrt_h",
       "bias_instability_deg_h"},
      {d.bias_deg_h, d.scale_factor_ppm, d.misalignment_mrad, d.arw_deg_sqrt_h, d.gm_sigma_deg_h,
       d.gm_tau_s, d.rrw_deg_h_sqrt_h, d.bias_instability_deg_h, d.bi_tau_min_s, d.bi_tau_max_s});
}

void parse_accel(const Yaml& y, const YAML::Node& n, sim::AccelDatasheet& d) {
  parse_triad(
      y, n, "imu.accel",
      {"bias_mg", "vrw_mps_sqrt_h", "gm_sigma_mg", "acc_rw_mps_h_sqrt_h", "bias_instability_mg"},
      {d.bias_mg, d.scale_factor_ppm, d.misalignment_mrad, d.vrw_mps_sqrt_h, d.gm_sigma_mg,
       d.gm_tau_s, d.rw_mps_h_sqrt_h, d.bias_instability_mg, d.bi_tau_min_s, d.bi_tau_max_s});
}

void parse_imu(const Yaml& y, const YAML::Node& n, sim::SimConfig& c) {
  y.keys(n, "imu", {"rate_hz", "output", "grade", "gyro", "accel"});
  if (n["rate_hz"]) c.imu_rate_hz = y.positive(n["rate_hz"], "imu.rate_hz");
  if (n["output"]) {
    const std::string o = y.text(n["output"], "imu.output");
    if (o == "increments")
      c.imu_kind = ImuSample::Kind::kIncrement;
    else if (o == "rates")
      c.imu_kind = ImuSample::Kind::kRate;
    else
      y.fail_at(n["output"], "imu.output",
                fmt::format("expected increments or rates, got '{}'", o));
  }
  sim::ImuErrorSpec spec;  // all zero: error-free unless a grade or terms are given
  if (n["grade"]) {
    const std::string g = y.text(n["grade"], "imu.grade");
    if (g != "none" && !sim::imu_grade_preset(g, spec)) {
      std::string list = "none";
      for (const auto& name : sim::imu_grade_names()) list += ", " + name;
      y.fail_at(n["grade"], "imu.grade", fmt::format("unknown grade '{}' (known: {})", g, list));
    }
  }
  sim::GyroDatasheet g = sim::gyro_to_datasheet(spec.gyro);
  sim::AccelDatasheet a = sim::accel_to_datasheet(spec.accel);
  if (n["gyro"]) parse_gyro(y, n["gyro"], g);
  if (n["accel"]) parse_accel(y, n["accel"], a);
  c.imu.gyro = sim::gyro_from_datasheet(g);
  c.imu.accel = sim::accel_from_datasheet(a);
}

void parse_thermal(const Yaml& y, const YAML::Node& n, sim::ThermalSpec& t) {
  const std::set<std::string> allowed{"enabled",
                                      "sensitivity",
                                      "ambient_C",
                                      "warmup_rise_K",
                                      "warmup_tau_s",
                                      "time_since_power_on_s",
                                      "drift_amplitude_K",
                                      "drift_period_min_s",
                                      "drift_period_max_s",
                                      "hysteresis_K",
                                      "reference_C",
                                      "gyro_c1_deg_h_per_K",
                                      "gyro_c2_deg_h_per_K2",
                                      "gyro_c3_deg_h_per_K3",
                                      "gyro_gradient_deg_h_per_K_per_min",
                                      "acc_c1_mg_per_K",
                                      "acc_c2_mg_per_K2",
                                      "acc_c3_mg_per_K3",
                                      "acc_gradient_mg_per_K_per_min"};
  y.keys(n, "thermal", allowed);
  t.enabled = true;
  if (n["sensitivity"]) {
    const std::string s = y.text(n["sensitivity"], "thermal.sensitivity");
    if (s != "industrial_mems")
      y.fail_at(n["sensitivity"], "thermal.sensitivity",
                fmt::format("unknown '{}' (known: industrial_mems)", s));
    t = sim::industrial_mems_thermal();
  }
  if (n["enabled"]) t.enabled = y.boolean(n["enabled"], "thermal.enabled");
  auto num = [&](const char* k, double& v, bool pos) {
    if (n[k])
      v = pos ? y.positive(n[k], std::string("thermal.") + k)
              : y.number(n[k], std::string("thermal.") + k);
  };
  num("ambient_C", t.ambient_C, false);
  num("warmup_rise_K", t.warmup_rise_K, false);
  num("warmup_tau_s", t.warmup_tau_s, true);
  if (n["time_since_power_on_s"])
    t.time_since_power_on_s =
        y.non_negative(n["time_since_power_on_s"], "thermal.time_since_power_on_s");
  if (n["drift_amplitude_K"])
    t.drift_amplitude_K = y.non_negative(n["drift_amplitude_K"], "thermal.drift_amplitude_K");
  num("drift_period_min_s", t.drift_period_min_s, true);
  num("drift_period_max_s", t.drift_period_max_s, true);
  if (t.drift_period_max_s < t.drift_period_min_s)
    y.fail_at(n, "thermal", "drift_period_max_s must be >= drift_period_min_s");
  if (n["hysteresis_K"]) t.hysteresis_K = y.non_negative(n["hysteresis_K"], "thermal.hysteresis_K");
  num("reference_C", t.reference_C, false);
  auto v3 = [&](const char* k, Eigen::Vector3d& v) {
    if (n[k]) v = y.vec3(n[k], std::string("thermal.") + k, YamlReader::Sign::kAny);
  };
  v3("gyro_c1_deg_h_per_K", t.gyro_c1_degph);
  v3("gyro_c2_deg_h_per_K2", t.gyro_c2_degph);
  v3("gyro_c3_deg_h_per_K3", t.gyro_c3_degph);
  v3("gyro_gradient_deg_h_per_K_per_min", t.gyro_grad_degph_per_K_per_min);
  v3("acc_c1_mg_per_K", t.acc_c1_mg);
  v3("acc_c2_mg_per_K2", t.acc_c2_mg);
  v3("acc_c3_mg_per_K3", t.acc_c3_mg);
  v3("acc_gradient_mg_per_K_per_min", t.acc_grad_mg_per_K_per_min);
}

void parse_gnss(const Yaml& y, const YAML::Node& n, sim::GnssSpec& g) {
  y.keys(n, "gnss", {"enabled", "rate_hz", "sigma_ned_m", "lever_arm_b_m", "outages"});
  if (n["enabled"]) g.enabled = y.boolean(n["enabled"], "gnss.enabled");
  if (n["rate_hz"]) g.rate_hz = y.positive(n["rate_hz"], "gnss.rate_hz");
  if (n["sigma_ned_m"]) {
    g.sigma_ned_m = y.vec3(n["sigma_ned_m"], "gnss.sigma_ned_m", YamlReader::Sign::kPositive);
  }
  if (n["lever_arm_b_m"])
    g.lever_arm_b_m = y.vec3(n["lever_arm_b_m"], "gnss.lever_arm_b_m", YamlReader::Sign::kAny);
  if (n["outages"]) {
    const YAML::Node o = n["outages"];
    if (!o.IsSequence()) y.fail_at(o, "gnss.outages", "expected a list of {start_s, duration_s}");
    for (std::size_t i = 0; i < o.size(); ++i) {
      const std::string at = fmt::format("gnss.outages[{}]", i);
      y.keys(o[i], at, {"start_s", "duration_s"});
      if (!o[i]["start_s"] || !o[i]["duration_s"])
        y.fail_at(o[i], at, "start_s and duration_s are required");
      g.outages.push_back({y.non_negative(o[i]["start_s"], at + ".start_s"),
                           y.positive(o[i]["duration_s"], at + ".duration_s")});
    }
  }
}

}  // namespace

sim::MotionProfile parse_motion_profile(const std::string& yaml_text,
                                        const std::string& source_name) {
  const Yaml y(source_name);
  return parse_profile_node(y, load_yaml(yaml_text, source_name), "");
}

sim::MotionProfile load_motion_profile(const std::filesystem::path& file) {
  return parse_motion_profile(read_file(file), file.string());
}

sim::SimConfig parse_sim_config(const std::string& yaml_text, const std::string& source_name,
                                const std::filesystem::path& base_dir) {
  const Yaml y(source_name);
  const YAML::Node root = load_yaml(yaml_text, source_name);
  y.keys(root, "", {"name", "seed", "profile", "repeat", "duration_s", "imu", "thermal", "gnss"});
  sim::SimConfig c;
  if (!root["profile"])
    y.fail_at(root, "profile", "is required (a profile file or an inline profile)");
  const YAML::Node p = root["profile"];
  if (p.IsScalar()) {
    std::filesystem::path f = y.text(p, "profile");
    if (f.is_relative()) f = base_dir / f;
    try {
      c.profile = load_motion_profile(f);
    } catch (const InputError& e) {
      y.fail_at(p, "profile", e.what());
    }
  } else {
    c.profile = parse_profile_node(y, p, "profile");
  }
  if (root["repeat"]) {
    // The profile's segment list driven this many times (a long drive from a short profile).
    const std::uint64_t n = y.count(root["repeat"], "repeat");
    if (n < 1 || n > 1000) y.fail_at(root["repeat"], "repeat", "must be between 1 and 1000");
    const std::vector<sim::Segment> one = c.profile.segments;
    for (std::uint64_t i = 1; i < n; ++i)
      c.profile.segments.insert(c.profile.segments.end(), one.begin(), one.end());
  }
  c.name = root["name"] ? y.text(root["name"], "name") : c.profile.name;
  if (root["seed"]) c.seed = y.count(root["seed"], "seed");
  if (root["duration_s"]) c.duration_s = y.positive(root["duration_s"], "duration_s");
  if (root["imu"]) parse_imu(y, root["imu"], c);
  if (root["thermal"]) parse_thermal(y, root["thermal"], c.thermal);
  if (root["gnss"]) parse_gnss(y, root["gnss"], c.gnss);
  return c;
}

sim::SimConfig load_sim_config(const std::filesystem::path& file) {
  return parse_sim_config(read_file(file), file.string(), file.parent_path());
}

}  // namespace dkf::app
