#include "io/formats/stream_records.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <iterator>

#include "common/error.hpp"
#include "common/units.hpp"

namespace dkf::io {

namespace {

constexpr std::size_t kMaxNumbers = 16;

bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r';
}

// The numbers after the kind, each as parse_double reads it, if every one is a finite number and
// there are at most kMaxNumbers: no allocation, nothing formatted (the common case).
bool parse_numbers_fast(std::string_view rest, double* v, std::size_t& n) {
  n = 0;
  const char* p = rest.data();
  const char* const end = p + rest.size();
  while (true) {
    if (n == kMaxNumbers) return false;
    const char* q =
        static_cast<const char*>(std::memchr(p, ',', static_cast<std::size_t>(end - p)));
    const char* fe = q ? q : end;
    const char* b = p;
    while (b < fe && is_blank(*b)) ++b;
    while (fe > b && is_blank(fe[-1])) --fe;
    if (b < fe && *b == '+') ++b;
    if (b == fe) return false;
    const auto [ptr, ec] = std::from_chars(b, fe, v[n]);
    if (ec != std::errc() || ptr != fe || !std::isfinite(v[n])) return false;
    ++n;
    if (!q) return true;
    p = q + 1;
  }
}

// The record from its kind and numbers, with every check on them.
StreamRecord build(std::string_view kind, const double* v, std::size_t n, const Location& loc) {
  StreamRecord r;
  auto need = [&](std::size_t want, const char* layout) {
    if (n != want)
      fail(loc, fmt::format("a {} record has {} numbers ({}), this one {}", kind, want, layout, n));
  };
  using units::kDegToRad;
  if (kind == "imu") {
    need(7, "t_s, 3 rates rad/s, 3 specific forces m/s^2");
    r.kind = StreamRecord::Kind::kImu;
    r.imu.t_s = v[0];
    r.imu.kind = ImuSample::Kind::kRate;
    r.imu.gyro_b = Eigen::Vector3d(v[1], v[2], v[3]);
    r.imu.accel_b = Eigen::Vector3d(v[4], v[5], v[6]);
  } else if (kind == "gnss") {
    if (n != 7 && n != 13)
      fail(loc, fmt::format("a gnss record has 7 numbers (t_s, lat_deg, lon_deg, h_m, 3 sigmas "
                            "m) or 13 (with NED velocity and its sigmas), this one {}",
                            n));
    r.kind = StreamRecord::Kind::kGnss;
    r.gnss.t_s = v[0];
    r.gnss.lat_rad = v[1] * kDegToRad;
    r.gnss.lon_rad = v[2] * kDegToRad;
    r.gnss.h_m = v[3];
    r.gnss.sigma_ned_m = Eigen::Vector3d(v[4], v[5], v[6]);
    if (!(r.gnss.sigma_ned_m.minCoeff() > 0.0)) fail(loc, "GNSS sigmas must be positive");
    if (n == 13) {
      r.gnss.v_n = Eigen::Vector3d(v[7], v[8], v[9]);
      r.gnss.sigma_v_mps = Eigen::Vector3d(v[10], v[11], v[12]);
      if (!(r.gnss.sigma_v_mps.minCoeff() > 0.0))
        fail(loc, "GNSS velocity sigmas must be positive");
    }
    if (std::abs(v[1]) > 90.0) fail(loc, "latitude outside +-90 deg");
  } else if (kind == "init") {
    need(10, "t_s, lat_deg, lon_deg, h_m, vn, ve, vd m/s, roll, pitch, yaw deg");
    r.kind = StreamRecord::Kind::kInit;
    NavState& s = r.init;
    s.t_s = v[0];
    s.lat_rad = v[1] * kDegToRad;
    s.lon_rad = v[2] * kDegToRad;
    s.h_m = v[3];
    s.v_n = Eigen::Vector3d(v[4], v[5], v[6]);
    s.q_bn = Quaterniond(dcm_from_euler(Eigen::Vector3d(v[7], v[8], v[9]) * kDegToRad));
    if (std::abs(v[1]) > 90.0) fail(loc, "latitude outside +-90 deg");
  } else {
    fail(loc, fmt::format("'{}' is not a record kind (init, imu, gnss)", kind));
  }
  return r;
}

}  // namespace

std::optional<StreamRecord> parse_stream_line(std::string_view line, const Location& loc) {
  line = trim(line);
  if (line.empty() || line.front() == '#') return std::nullopt;
  double v[kMaxNumbers];
  std::size_t n = 0;
  const std::size_t comma = line.find(',');
  if (comma != std::string_view::npos && parse_numbers_fast(line.substr(comma + 1), v, n))
    return build(trim(line.substr(0, comma)), v, n, loc);
  // Something is wrong with a number (or there are many): field by field, for the message.
  const std::vector<std::string_view> f = split_fields(line, ',');
  std::vector<double> vs;
  vs.reserve(f.size());
  for (std::size_t i = 1; i < f.size(); ++i)
    vs.push_back(parse_double(f[i], loc, fmt::format("field {}", i + 1)));
  return build(f[0], vs.data(), vs.size(), loc);
}

void append_stream_line(std::string& out, const NavState& s) {
  const Eigen::Vector3d rpy = s.rpy() * units::kRadToDeg;
  fmt::format_to(std::back_inserter(out), "init,{},{},{},{},{},{},{},{},{},{}\n", s.t_s,
                 s.lat_rad * units::kRadToDeg, s.lon_rad * units::kRadToDeg, s.h_m, s.v_n.x(),
                 s.v_n.y(), s.v_n.z(), rpy.x(), rpy.y(), rpy.z());
}

void append_stream_line(std::string& out, const ImuSample& s) {
  if (s.kind != ImuSample::Kind::kRate)
    throw InputError("the record stream carries IMU rates; this data set has increments");
  fmt::format_to(std::back_inserter(out), "imu,{},{},{},{},{},{},{}\n", s.t_s, s.gyro_b.x(),
                 s.gyro_b.y(), s.gyro_b.z(), s.accel_b.x(), s.accel_b.y(), s.accel_b.z());
}

void append_stream_line(std::string& out, const GnssFix& f) {
  fmt::format_to(std::back_inserter(out), "gnss,{},{},{},{},{},{},{}", f.t_s,
                 f.lat_rad * units::kRadToDeg, f.lon_rad * units::kRadToDeg, f.h_m,
                 f.sigma_ned_m.x(), f.sigma_ned_m.y(), f.sigma_ned_m.z());
  if (f.has_velocity())
    fmt::format_to(std::back_inserter(out), ",{},{},{},{},{},{}", f.v_n.x(), f.v_n.y(), f.v_n.z(),
                   f.sigma_v_mps.x(), f.sigma_v_mps.y(), f.sigma_v_mps.z());
  out += '\n';
}

std::string record_stream(const std::vector<ImuSample>& imu, const std::vector<GnssFix>& gnss,
                          const std::optional<NavState>& init, double delay_s) {
  std::string out;
  out.reserve(imu.size() * 100 + gnss.size() * 120);
  if (init) append_stream_line(out, *init);
  std::size_t j = 0;
  for (const ImuSample& s : imu) {
    // The pipeline's rule (filter::kFixTimeSlack_s): a fix is due at the first record at or
    // after its time.
    while (j < gnss.size() && gnss[j].t_s + delay_s <= s.t_s + 1e-9)
      append_stream_line(out, gnss[j++]);
    append_stream_line(out, s);
  }
  for (; j < gnss.size(); ++j) append_stream_line(out, gnss[j]);
  return out;
}

}  // namespace dkf::io
