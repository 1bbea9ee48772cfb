#include "io/formats/rtklib_pos.hpp"

#include <fmt/format.h>

#include <cmath>

#include "common/error.hpp"
#include "common/gps_time.hpp"
#include "common/units.hpp"
#include "io/common/text_reader.hpp"
#include "io/common/validate.hpp"
#include "io/formats/kitti.hpp"
#include "io/formats/rtklib_timetag.hpp"

namespace dkf::io {

namespace {

constexpr std::array<const char*, 7> kQualityNames{"",     "fix",    "float", "sbas",
                                                   "dgps", "single", "ppp"};

// The column names RTKLIB writes after the time for geodetic output in degrees, in order.
constexpr std::array<const char*, 13> kPositionColumns{
    "latitude(deg)", "longitude(deg)", "height(m)", "Q",       "ns",     "sdn(m)", "sde(m)",
    "sdu(m)",        "sdne(m)",        "sdeu(m)",   "sdun(m)", "age(s)", "ratio"};
constexpr std::array<const char*, 9> kVelocityColumns{
    "vn(m/s)", "ve(m/s)", "vu(m/s)", "sdvn", "sdve", "sdvu", "sdvne", "sdveu", "sdvun"};

// Checks the column header (the last '%' line before the data) and says whether velocity follows.
bool parse_column_header(std::string_view line, const Location& loc) {
  line.remove_prefix(1);  // '%'
  const auto names = split_fields(line, ' ');
  if (names.empty()) fail(loc, "empty column header line");
  if (names[0] == "UTC" || names[0] == "JST")
    fail(loc, fmt::format("time system {} is not supported: write the solution in GPST (RTKLIB "
                          "option out-timesys=gpst)",
                          names[0]));
  if (names[0] != "GPST")
    fail(loc, fmt::format("the column header's first name is '{}', expected GPST (is this the "
                          "column header of an RTKLIB .pos file?)",
                          names[0]));
  if (names.size() >= 2 && (names[1] == "x-ecef(m)" || names[1] == "e-baseline(m)"))
    fail(loc, fmt::format("'{}': only lat/lon/height output is supported (RTKLIB option "
                          "out-solformat=llh)",
                          names[1]));
  if (names.size() >= 2 && names[1].substr(0, 9) == "latitude(" && names[1] != "latitude(deg)")
    fail(loc, "latitude is not in decimal degrees (set RTKLIB's lat/lon format to ddd.ddddddd)");
  const bool with_velocity = names.size() == 1 + kPositionColumns.size() + kVelocityColumns.size();
  if (names.size() != 1 + kPositionColumns.size() && !with_velocity)
    fail(loc, fmt::format("column header has {} names, expected {} (position) or {} (position and "
                          "velocity)",
                          names.size(), 1 + kPositionColumns.size(),
                          1 + kPositionColumns.size() + kVelocityColumns.size()));
  for (std::size_t i = 0; i < kPositionColumns.size(); ++i)
    if (names[1 + i] != kPositionColumns[i])
      fail(loc, fmt::format("column {} is '{}', expected '{}'", i + 2, names[1 + i],
                            kPositionColumns[i]));
  if (with_velocity)
    for (std::size_t i = 0; i < kVelocityColumns.size(); ++i)
      if (names[1 + kPositionColumns.size() + i] != kVelocityColumns[i])
        fail(loc, fmt::format("column {} is '{}', expected '{}'", i + 2 + kPositionColumns.size(),
                              names[1 + kPositionColumns.size() + i], kVelocityColumns[i]));
  return with_velocity;
}

// "YYYY/MM/DD" "HH:MM:SS.sss" (GPST) -> GPS seconds since 1980-01-06.
double parse_date_time(std::string_view date, std::string_view time, const Location& loc) {
  if (date.size() != 10 || date[4] != '/' || date[7] != '/')
    fail(loc, fmt::format("date '{}' is not YYYY/MM/DD", date));
  std::string iso(date);
  iso[4] = iso[7] = '-';
  iso += ' ';
  iso += time;
  // Same calendar arithmetic as the KITTI timestamps; the result is in the clock's own scale
  // (here GPST), so no leap seconds enter.
  return parse_kitti_timestamp(iso, loc) - kUnixToGpsEpochS;
}

double parse_week_tow(std::string_view week, std::string_view tow, const Location& loc) {
  const double w = parse_double(week, loc, "GPS week");
  const double s = parse_double(tow, loc, "seconds of week");
  if (w != std::floor(w) || w < 0.0 || w > 1e5)
    fail(loc, fmt::format("GPS week '{}' is not a whole number in [0, 100000]", week));
  if (s < 0.0 || s >= kGpsSecondsPerWeek)
    fail(loc, fmt::format("seconds of week {} are outside [0, 604800)", s));
  return w * kGpsSecondsPerWeek + s;
}

int parse_quality(std::string_view field, const Location& loc) {
  const double q = parse_double(field, loc, "Q");
  if (q != std::floor(q) || q < 1.0 || q > 6.0)
    fail(loc, fmt::format("quality flag Q = {} is not one of 1 (fix), 2 (float), 3 (sbas), 4 "
                          "(dgps), 5 (single), 6 (ppp)",
                          field));
  return static_cast<int>(q);
}

double check_sd(double v, const Location& loc, const char* what) {
  if (v < 0.0) fail(loc, fmt::format("{} = {} must not be negative", what, v));
  return v;
}

}  // namespace

const char* rtk_quality_name(int q) {
  return q >= 1 && q <= 6 ? kQualityNames[q] : "unknown";
}

int rtk_quality_from_name(const std::string& name) {
  for (int q = 1; q <= 6; ++q)
    if (name == kQualityNames[q]) return q;
  return 0;
}

RtklibPosData read_rtklib_pos(const std::filesystem::path& file, const RtklibPosOptions& opt) {
  const std::string text = read_file(file);
  const auto lines = split_lines(text);
  RtklibPosData out;
  std::string_view column_header;
  std::size_t header_line = 0;
  std::size_t expected_fields = 0;
  std::size_t data_lines = 0;
  int time_form = 0;  // 0 unknown, 1 date, 2 week/tow: every line must keep the first line's form
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const Location loc{file.string(), i + 1};
    const std::string_view line = trim(lines[i]);
    if (line.empty()) continue;
    if (line.front() == '%') {
      if (data_lines > 0) fail(loc, "header line after the data");
      column_header = line;
      header_line = i + 1;
      continue;
    }
    if (expected_fields == 0) {
      if (column_header.empty())
        fail(loc,
             "data before any '%' header line (the column header is needed to tell whether "
             "velocity columns follow)");
      out.has_velocity = parse_column_header(column_header, {file.string(), header_line});
      expected_fields =
          2 + kPositionColumns.size() + (out.has_velocity ? kVelocityColumns.size() : 0);
    }
    ++data_lines;
    const auto f = split_fields(line, ' ');
    if (f.size() != expected_fields)
      fail(loc, fmt::format("expected {} fields (date and time, then the {} columns the header at "
                            "line {} names), found {}{}",
                            expected_fields, expected_fields - 2, header_line, f.size(),
                            f.size() < expected_fields ? " (truncated line?)" : ""));
    const int form = f[0].find('/') != std::string_view::npos ? 1 : 2;
    if (time_form != 0 && form != time_form)
      fail(loc, "time form changes (date and week/seconds-of-week lines mixed)");
    time_form = form;
    const double t = form == 1 ? parse_date_time(f[0], f[1], loc) : parse_week_tow(f[0], f[1], loc);
    std::array<double, 22> v{};
    for (std::size_t k = 2; k < f.size(); ++k) {
      const std::size_t c = k - 2;
      const char* name = c < kPositionColumns.size()
                             ? kPositionColumns[c]
                             : kVelocityColumns[c - kPositionColumns.size()];
      v[c] = parse_double(f[k], loc, name);
    }
    RtklibEpochInfo info;
    info.quality = parse_quality(f[5], loc);
    // Checked before the cast: a double outside int's range makes the cast undefined.
    if (!(v[4] == std::floor(v[4]) && v[4] >= 0.0 && v[4] <= 1000.0))
      fail(loc, fmt::format("number of satellites {} is not a whole number in [0, 1000]", f[6]));
    info.num_sats = static_cast<int>(v[4]);
    info.age_s = v[11];
    info.ratio = v[12];
    info.line = i + 1;
    ++out.count_by_quality[info.quality];
    GnssFix fix;
    fix.t_s = t;
    fix.lat_rad = check_latitude(v[0], loc) * units::kDegToRad;
    fix.lon_rad = check_longitude(v[1], loc) * units::kDegToRad;
    fix.h_m = check_height(v[2], loc);
    fix.quality = info.quality;
    const double factor = opt.quality_factor[info.quality];
    const Vector3d sd(check_sd(v[5], loc, "sdn"), check_sd(v[6], loc, "sde"),
                      check_sd(v[7], loc, "sdu"));
    fix.sigma_ned_m = sd.cwiseMax(opt.floor_m) * factor;
    if (out.has_velocity) {
      fix.v_n = Vector3d(v[13], v[14], -v[15]);  // north, east, up -> NED
      const Vector3d sdv(check_sd(v[16], loc, "sdvn"), check_sd(v[17], loc, "sdve"),
                         check_sd(v[18], loc, "sdvu"));
      fix.sigma_v_mps = sdv.cwiseMax(opt.floor_v_mps) * factor;
    }
    if (!out.fixes.empty() && !(t > out.fixes.back().t_s))
      fail(loc, fmt::format("time {:.3f} s is not after the previous epoch's ({:.3f} s)", t,
                            out.fixes.back().t_s));
    if (!opt.keep[info.quality]) {
      ++out.dropped_by_quality;
      continue;
    }
    out.fixes.push_back(fix);
    out.info.push_back(info);
  }
  if (data_lines == 0)
    throw InputError(
        fmt::format("{}: no solution epochs (empty file or header only)", file.string()));
  if (out.fixes.empty())
    throw InputError(fmt::format("{}: all {} epochs were dropped by their quality flag",
                                 file.string(), data_lines));
  out.week_tow_time = time_form == 2;
  return out;
}

std::vector<NavState> reference_track_of_fixes(const std::vector<GnssFix>& fixes,
                                               bool velocity_always) {
  std::vector<NavState> track;
  track.reserve(fixes.size());
  for (const GnssFix& f : fixes) {
    NavState s;
    s.t_s = f.t_s;
    s.lat_rad = f.lat_rad;
    s.lon_rad = f.lon_rad;
    s.h_m = f.h_m;
    if (velocity_always || f.has_velocity()) s.v_n = f.v_n;
    track.push_back(s);
  }
  return track;
}

std::vector<NavState> rtklib_reference_track(const RtklibPosData& pos) {
  return reference_track_of_fixes(pos.fixes, pos.has_velocity);
}

}  // namespace dkf::io
