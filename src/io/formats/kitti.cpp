#include "io/formats/kitti.hpp"

#include <fmt/format.h>

#include <charconv>

#include "common/error.hpp"
#include "common/units.hpp"
#include "io/common/csv_source.hpp"
#include "io/common/text_reader.hpp"
#include "io/common/validate.hpp"

namespace dkf::io {

namespace fs = std::filesystem;
using units::kDegToRad;

Vector3d kitti_body_to_frd(const Vector3d& v_flu) {
  return {v_flu.x(), -v_flu.y(), -v_flu.z()};
}

Quaterniond kitti_attitude_to_q_bn(double roll, double pitch, double yaw) {
  // C_bn (FRD -> NED) = T_ned_enu * R_flu_enu * T_flu_frd, with T_ned_enu swapping east/north and
  // negating up, and T_flu_frd = diag(1, -1, -1).
  const Matrix3d R =
      (Eigen::AngleAxisd(yaw, Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Vector3d::UnitY()) *
       Eigen::AngleAxisd(roll, Vector3d::UnitX()))
          .toRotationMatrix();
  Matrix3d T_ned_enu;
  T_ned_enu << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  const Matrix3d T_flu_frd = Eigen::Vector3d(1, -1, -1).asDiagonal();
  return Quaterniond(T_ned_enu * R * T_flu_frd).normalized();
}

namespace {

// Days from 1970-01-01 to a civil date (proleptic Gregorian), H. Hinnant's well-known formula,
// rewritten.
long days_from_civil(long y, unsigned m, unsigned d) {
  y -= m <= 2 ? 1 : 0;
  const long era = (y >= 0 ? y : y - 399) / 400;
  const long yoe = y - era * 400;
  const long doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const long doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

template <typename T>
T parse_int(std::string_view s, const Location& loc, std::string_view what, T lo, T hi) {
  T v{};
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || v < lo || v > hi)
    fail(loc, fmt::format("timestamp: bad {} '{}'", what, s));
  return v;
}

// One OXTS pose as the files hold it (dataformat.txt): degrees, metres, radians, m/s east-north-up.
struct OxtsPose {
  double lat_deg = 0.0, lon_deg = 0.0, alt_m = 0.0;
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;
  double vn_mps = 0.0, ve_mps = 0.0, vu_mps = 0.0;
};

NavState make_reference(double t_s, const OxtsPose& p, const Location& loc) {
  NavState s;
  s.t_s = t_s;
  s.lat_rad = check_latitude(p.lat_deg, loc) * kDegToRad;
  s.lon_rad = check_longitude(p.lon_deg, loc) * kDegToRad;
  s.h_m = check_height(p.alt_m, loc);
  s.v_n = Vector3d(p.vn_mps, p.ve_mps, -p.vu_mps);
  s.q_bn = kitti_attitude_to_q_bn(p.roll_rad, p.pitch_rad, p.yaw_rad);
  return s;
}

// The OXTS solution is both the reference and the GNSS input (docs/formats.md).
GnssFix fix_from_reference(const NavState& ref, const KittiOptions& opt) {
  GnssFix f;
  f.t_s = ref.t_s;
  f.lat_rad = ref.lat_rad;
  f.lon_rad = ref.lon_rad;
  f.h_m = ref.h_m;
  f.sigma_ned_m = opt.gnss_sigma_m;
  f.v_n = ref.v_n;
  f.sigma_v_mps = opt.gnss_sigma_v_mps;
  return f;
}

fs::path locate_oxts(const fs::path& folder) {
  std::error_code ec;
  if (!fs::exists(folder, ec)) throw InputError(fmt::format("{}: no such folder", folder.string()));
  if (!fs::is_directory(folder, ec))
    throw InputError(fmt::format("{}: is a file; expected a KITTI drive folder or its oxts folder",
                                 folder.string()));
  if (fs::exists(folder / "timestamps.txt") && fs::is_directory(folder / "data")) return folder;
  if (fs::exists(folder / "oxts" / "timestamps.txt")) return folder / "oxts";
  throw InputError(
      fmt::format("{}: not a KITTI oxts folder (expected oxts/timestamps.txt and oxts/data/, or "
                  "timestamps.txt and data/)",
                  folder.string()));
}

}  // namespace

double parse_kitti_timestamp(std::string_view text, const Location& loc) {
  text = trim(text);
  // YYYY-MM-DD HH:MM:SS.fraction
  if (text.size() < 19 || text[4] != '-' || text[7] != '-' || text[10] != ' ' || text[13] != ':' ||
      text[16] != ':')
    fail(loc, fmt::format("timestamp '{}' is not 'YYYY-MM-DD HH:MM:SS.nnnnnnnnn'", text));
  const long y = parse_int<long>(text.substr(0, 4), loc, "year", 1900, 2200);
  const auto mo = parse_int<unsigned>(text.substr(5, 2), loc, "month", 1, 12);
  const auto d = parse_int<unsigned>(text.substr(8, 2), loc, "day", 1, 31);
  const auto hh = parse_int<int>(text.substr(11, 2), loc, "hour", 0, 23);
  const auto mm = parse_int<int>(text.substr(14, 2), loc, "minute", 0, 59);
  const auto ss = parse_int<int>(text.substr(17, 2), loc, "second", 0, 60);
  double frac = 0.0;
  if (text.size() > 19) {
    if (text[19] != '.')
      fail(loc, fmt::format("timestamp '{}': expected '.' after the seconds", text));
    const std::string_view f = text.substr(20);
    if (f.empty() || f.size() > 12)
      fail(loc, fmt::format("timestamp '{}': bad fraction of second", text));
    const auto n = parse_int<long long>(f, loc, "fraction of second", 0, 999999999999LL);
    frac = static_cast<double>(n) / std::pow(10.0, static_cast<double>(f.size()));
  }
  return static_cast<double>(days_from_civil(y, mo, d)) * 86400.0 + hh * 3600.0 + mm * 60.0 + ss +
         frac;
}

Dataset read_kitti_oxts(const fs::path& folder, const KittiOptions& opt) {
  const fs::path oxts = locate_oxts(folder);
  const fs::path ts_file = oxts / "timestamps.txt";
  const std::string ts_text = read_file(ts_file);
  const auto ts_lines = split_lines(ts_text);
  std::vector<double> t_abs;
  for (std::size_t i = 0; i < ts_lines.size(); ++i) {
    if (trim(ts_lines[i]).empty()) {
      // A blank last line is harmless; a blank line in the middle would shift every frame.
      bool rest_blank = true;
      for (std::size_t j = i; j < ts_lines.size(); ++j)
        rest_blank = rest_blank && trim(ts_lines[j]).empty();
      if (rest_blank) break;
      fail({ts_file.string(), i + 1}, "empty line inside the timestamps");
    }
    t_abs.push_back(parse_kitti_timestamp(ts_lines[i], {ts_file.string(), i + 1}));
  }
  if (t_abs.empty()) throw InputError(fmt::format("{}: empty file", ts_file.string()));

  Dataset ds;
  ds.name = folder.filename().string() == "oxts" ? folder.parent_path().filename().string()
                                                 : folder.filename().string();
  ds.name += " (KITTI OXTS 10 Hz sync)";
  ds.t0_source_s = t_abs.front();
  const std::size_t n = t_abs.size();
  ds.imu.reserve(n);
  ds.gnss.reserve(n);
  ds.reference.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const fs::path file = oxts / "data" / fmt::format("{:010d}.txt", k);
    std::error_code ec;
    if (!fs::exists(file, ec))
      throw InputError(
          fmt::format("{}: missing (timestamps.txt has {} lines, so frames 0..{} are expected)",
                      file.string(), n, n - 1));
    const std::string text = read_file(file);
    std::string_view line;
    for (auto l : split_lines(text))
      if (!trim(l).empty()) {
        if (!line.empty()) fail({file.string(), 2}, "more than one line of values");
        line = l;
      }
    if (line.empty()) throw InputError(fmt::format("{}: empty file", file.string()));
    const Location loc{file.string(), 1};
    const std::vector<double> v = parse_numbers(line, ' ', 30, loc);
    const double t = t_abs[k] - ds.t0_source_s;
    ImuSample s;
    s.t_s = t;
    s.kind = ImuSample::Kind::kRate;
    s.accel_b = kitti_body_to_frd(Vector3d(v[11], v[12], v[13]));
    s.gyro_b = kitti_body_to_frd(Vector3d(v[17], v[18], v[19]));
    check_imu_plausible(s, loc);
    ds.imu.push_back(s);
    // dataformat.txt: lat lon alt roll pitch yaw vn ve vf vl vu ...
    const NavState ref = make_reference(t,
                                        {.lat_deg = v[0],
                                         .lon_deg = v[1],
                                         .alt_m = v[2],
                                         .roll_rad = v[3],
                                         .pitch_rad = v[4],
                                         .yaw_rad = v[5],
                                         .vn_mps = v[6],
                                         .ve_mps = v[7],
                                         .vu_mps = v[10]},
                                        loc);
    // Backward and duplicate time tags: the IMU record stays, for the filter's time screening to
    // report and drop (filter/time_screen.hpp, summary.json imu_time); the reference and the GNSS
    // keep time order by leaving it out. The same rule as read_kitti_csv.
    if (!ds.reference.empty() && !(t > ds.reference.back().t_s)) continue;
    ds.reference.push_back(ref);
    GnssFix f = fix_from_reference(ref, opt);
    if (opt.use_pos_accuracy) {
      if (!(v[23] >= 0.0)) fail(loc, fmt::format("pos_accuracy {} must not be negative", v[23]));
      const double s_h = std::max(v[23], opt.gnss_sigma_m.x());
      f.sigma_ned_m =
          Vector3d(s_h, s_h, std::max(opt.vertical_factor * v[23], opt.gnss_sigma_m.z()));
    }
    if (opt.use_pos_accuracy) {
      if (!(v[24] >= 0.0)) fail(loc, fmt::format("vel_accuracy {} must not be negative", v[24]));
      const double s_v = std::max(v[24], opt.gnss_sigma_v_mps.x());
      f.sigma_v_mps =
          Vector3d(s_v, s_v, std::max(opt.vertical_factor * v[24], opt.gnss_sigma_v_mps.z()));
    }
    ds.gnss.push_back(f);
  }
  // A data/ file beyond the timestamps would be silently ignored otherwise.
  if (fs::exists(oxts / "data" / fmt::format("{:010d}.txt", n)))
    throw InputError(fmt::format("{}: more data files than the {} lines of timestamps.txt",
                                 (oxts / "data").string(), n));
  return ds;
}

namespace {
constexpr std::array<const char*, 17> kCsvColumns{
    "t_s",     "time_of_day_s", "wx",   "wy",    "wz",  "ax", "ay", "az", "lat_deg",
    "lon_deg", "alt_m",         "roll", "pitch", "yaw", "ve", "vn", "vu"};
}  // namespace

KittiCsvSource::KittiCsvSource(const fs::path& file)
    : src_(std::make_unique<CsvRecordSource>(file)) {
  for (std::size_t i = 0; i < kCsvColumns.size(); ++i) c_[i] = src_->col(kCsvColumns[i]);
}

KittiCsvSource::~KittiCsvSource() = default;

bool KittiCsvSource::next(KittiCsvRecord& out) {
  CsvRecordSource& r = *src_;
  if (!r.next()) return false;
  const Location& loc = r.loc();
  const double time = r[c_[0]];
  if (times_only_) {
    out.imu.t_s = out.reference.t_s = time;
    return true;
  }
  out.time_of_day_s = r[c_[1]];
  ImuSample& s = out.imu;
  s = ImuSample{};
  s.t_s = time;
  s.kind = ImuSample::Kind::kRate;
  s.gyro_b = kitti_body_to_frd(Vector3d(r[c_[2]], r[c_[3]], r[c_[4]]));
  s.accel_b = kitti_body_to_frd(Vector3d(r[c_[5]], r[c_[6]], r[c_[7]]));
  check_imu_plausible(s, loc);
  out.reference = make_reference(time,
                                 {.lat_deg = r[c_[8]],
                                  .lon_deg = r[c_[9]],
                                  .alt_m = r[c_[10]],
                                  .roll_rad = r[c_[11]],
                                  .pitch_rad = r[c_[12]],
                                  .yaw_rad = r[c_[13]],
                                  .vn_mps = r[c_[15]],
                                  .ve_mps = r[c_[14]],
                                  .vu_mps = r[c_[16]]},
                                 loc);
  return true;
}

void KittiCsvSource::times_only() {
  src_->parse_only(c_[0]);
  times_only_ = true;
}

KittiCsvSplit::Parts KittiCsvSplit::next(double time) {
  Parts p;
  // The stream holds out-of-order duplicate records (README.md): the IMU record stays, for the
  // filter's time screening to report and drop; the reference and GNSS keep time order by leaving
  // it out. The same rule as read_kitti_oxts.
  if (have_ref_ && !(time > last_ref_t_)) return p;
  have_ref_ = true;
  last_ref_t_ = time;
  p.reference = true;
  // Take a fix when the next GNSS epoch is due (with 1 ms slack for the 10 ms jitter).
  if (time >= next_gnss_t_ - 1e-3) {
    p.gnss = true;
    next_gnss_t_ = (next_gnss_t_ < -1e299 ? time : next_gnss_t_) + gnss_dt_s_;
    if (next_gnss_t_ < time - 1e-3) next_gnss_t_ = time + gnss_dt_s_;  // after a gap, restart
  }
  return p;
}

Dataset read_kitti_csv(const fs::path& file, const KittiOptions& opt) {
  KittiCsvSource src(file);
  Dataset ds;
  ds.name = kitti_csv_name(file);
  KittiCsvSplit split(opt.gnss_rate_hz);
  KittiCsvRecord rec;
  bool first = true;
  while (src.next(rec)) {
    if (first) ds.t0_source_s = rec.time_of_day_s;
    first = false;
    ds.imu.push_back(rec.imu);
    const KittiCsvSplit::Parts p = split.next(rec.imu.t_s);
    if (p.reference) ds.reference.push_back(rec.reference);
    if (p.gnss) ds.gnss.push_back(fix_from_reference(rec.reference, opt));
  }
  return ds;
}

std::string kitti_csv_name(const fs::path& file) {
  return file.stem().string() + " (KITTI OXTS 100 Hz extract)";
}

GnssFix kitti_fix_from_reference(const NavState& ref, const KittiOptions& opt) {
  return fix_from_reference(ref, opt);
}

}  // namespace dkf::io
