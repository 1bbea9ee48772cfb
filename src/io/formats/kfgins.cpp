#include "io/formats/kfgins.hpp"

#include <fmt/format.h>

#include <cmath>
#include <iterator>

#include "common/error.hpp"
#include "common/gps_time.hpp"
#include "common/units.hpp"
#include "io/common/number_format.hpp"
#include "io/common/text_reader.hpp"
#include "io/common/validate.hpp"

namespace dkf::io {

namespace {

// The non-blank lines of a file with their 1-based numbers; '#' and '%' lines are comments
// (KF-GINS writes none, but hand-made truth files often carry a header).
struct NumberedLine {
  std::string_view text;
  std::size_t line = 0;
};
std::vector<NumberedLine> data_lines(const std::string& text) {
  std::vector<NumberedLine> out;
  const auto lines = split_lines(text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string_view l = trim(lines[i]);
    if (l.empty() || l.front() == '#' || l.front() == '%') continue;
    out.push_back({l, i + 1});
  }
  return out;
}

double check_sow(double t, const Location& loc) {
  if (!(t >= 0.0 && t < kGpsSecondsPerWeek))
    fail(loc, fmt::format("time {} s is not a second of the GPS week [0, 604800)", t));
  return t;
}

}  // namespace

void gps_week_sow(double gps_s, int& week, double& sow) {
  const GpsWeekTime t = gps_week_time(gps_s);
  week = t.week;
  sow = t.tow_s;
}

std::vector<ImuSample> read_kfgins_imu(const std::filesystem::path& file) {
  const std::string text = read_file(file);
  const auto lines = data_lines(text);
  if (lines.empty())
    throw InputError(fmt::format("{}: no IMU records (empty file)", file.string()));
  std::vector<ImuSample> out;
  out.reserve(lines.size());
  for (const auto& l : lines) {
    const Location loc{file.string(), l.line};
    const auto v = parse_numbers(l.text, ' ', 7, loc);
    ImuSample s;
    s.t_s = check_sow(v[0], loc);
    s.kind = ImuSample::Kind::kIncrement;
    s.gyro_b = Vector3d(v[1], v[2], v[3]);
    s.accel_b = Vector3d(v[4], v[5], v[6]);
    // Increments are checked as the rates they imply over the step from the previous record, so
    // that rates given where increments belong (a factor of the rate, 100 or 200) show up.
    if (!out.empty()) {
      const double dt = s.t_s - out.back().t_s;
      if (dt > 0.0 && dt < 1.0) {
        ImuSample rate = s;
        rate.kind = ImuSample::Kind::kRate;
        rate.gyro_b /= dt;
        rate.accel_b /= dt;
        if (rate.gyro_b.cwiseAbs().maxCoeff() > 50.0 || rate.accel_b.cwiseAbs().maxCoeff() > 500.0)
          fail(loc,
               fmt::format("increments ({:.4g} rad, {:.4g} m/s over {:.4g} s) imply an "
                           "implausible rate: rates or degrees where increments in rad and m/s "
                           "belong?",
                           s.gyro_b.cwiseAbs().maxCoeff(), s.accel_b.cwiseAbs().maxCoeff(), dt));
      }
    }
    out.push_back(s);
  }
  return out;
}

std::vector<GnssFix> read_kfgins_gnss(const std::filesystem::path& file) {
  const std::string text = read_file(file);
  const auto lines = data_lines(text);
  if (lines.empty()) throw InputError(fmt::format("{}: no GNSS fixes (empty file)", file.string()));
  std::vector<GnssFix> out;
  out.reserve(lines.size());
  const std::size_t n = split_fields(lines.front().text, ' ').size() == 13 ? 13 : 7;
  for (const auto& l : lines) {
    const Location loc{file.string(), l.line};
    const auto v = parse_numbers(l.text, ' ', n, loc);
    GnssFix f;
    f.t_s = check_sow(v[0], loc);
    f.lat_rad = check_latitude(v[1], loc) * units::kDegToRad;
    f.lon_rad = check_longitude(v[2], loc) * units::kDegToRad;
    f.h_m = check_height(v[3], loc);
    f.sigma_ned_m = Vector3d(check_sigma(v[4], loc, "std_n"), check_sigma(v[5], loc, "std_e"),
                             check_sigma(v[6], loc, "std_d"));
    if (n == 13) {
      f.v_n = Vector3d(v[7], v[8], v[9]);
      f.sigma_v_mps = Vector3d(check_sigma(v[10], loc, "std_vn"), check_sigma(v[11], loc, "std_ve"),
                               check_sigma(v[12], loc, "std_vd"));
    }
    if (!out.empty() && !(f.t_s > out.back().t_s))
      fail(loc,
           fmt::format("time {} s is not after the previous fix ({} s)", f.t_s, out.back().t_s));
    out.push_back(f);
  }
  return out;
}

KfginsNav read_kfgins_nav(const std::filesystem::path& file) {
  const std::string text = read_file(file);
  const auto lines = data_lines(text);
  if (lines.empty())
    throw InputError(fmt::format("{}: no navigation records (empty file)", file.string()));
  KfginsNav out;
  const std::size_t first = split_fields(lines.front().text, ' ').size();
  if (first != 10 && first != 11)
    fail({file.string(), lines.front().line},
         fmt::format(
             "expected 11 values (week sow lat lon h vn ve vd roll pitch yaw) or 10 (without "
             "the week), found {}",
             first));
  out.has_week = first == 11;
  out.states.reserve(lines.size());
  for (const auto& l : lines) {
    const Location loc{file.string(), l.line};
    const auto v0 = parse_numbers(l.text, ' ', first, loc);
    const double* v = v0.data() + (out.has_week ? 1 : 0);
    NavState s;
    s.t_s = check_sow(v[0], loc);
    if (out.has_week) {
      if (v0[0] != std::floor(v0[0]) || v0[0] < 0.0 || v0[0] > 1e5)
        fail(loc, fmt::format("GPS week {} is not a whole number in [0, 100000]", v0[0]));
      s.t_s += v0[0] * kGpsSecondsPerWeek;
    }
    s.lat_rad = check_latitude(v[1], loc) * units::kDegToRad;
    s.lon_rad = check_longitude(v[2], loc) * units::kDegToRad;
    s.h_m = check_height(v[3], loc);
    s.v_n = Vector3d(v[4], v[5], v[6]);
    const Vector3d rpy_deg(v[7], v[8], v[9]);
    if (rpy_deg.cwiseAbs().maxCoeff() > 360.0)
      fail(loc, fmt::format("attitude ({}, {}, {}) deg: an angle beyond 360 deg (radians or "
                            "degrees mixed up?)",
                            v[7], v[8], v[9]));
    s.q_bn = Quaterniond(dcm_from_euler(rpy_deg * units::kDegToRad)).normalized();
    if (!out.states.empty() && !(s.t_s > out.states.back().t_s))
      fail(loc, fmt::format("time {} s is not after the previous record ({} s)", s.t_s,
                            out.states.back().t_s));
    out.states.push_back(s);
  }
  return out;
}

void append_kfgins_nav_row(std::string& s, const NavState& x, std::optional<double> gps_origin_s) {
  int week = 0;
  double sow = x.t_s;
  if (gps_origin_s) gps_week_sow(*gps_origin_s + x.t_s, week, sow);
  const Vector3d rpy = x.rpy() * units::kRadToDeg;
  RowWriter w(s);
  w.integer(week).ch(' ').fixed(sow, 6).ch(' ').fixed(x.lat_rad * units::kRadToDeg, 9).ch(' ');
  w.fixed(x.lon_rad * units::kRadToDeg, 9).ch(' ').fixed(x.h_m, 4);
  for (int i = 0; i < 3; ++i) w.ch(' ').fixed(x.v_n(i), 4);
  for (int i = 0; i < 3; ++i) w.ch(' ').fixed(rpy(i), 5);
  w.ch('\n');
}

std::string kfgins_nav_text(const std::vector<NavState>& states,
                            std::optional<double> gps_origin_s) {
  std::string s;
  s.reserve(states.size() * 120);
  for (const auto& x : states) append_kfgins_nav_row(s, x, gps_origin_s);
  return s;
}

}  // namespace dkf::io
