#include "io/formats/dkf_csv.hpp"

#include <fmt/format.h>

#include "common/error.hpp"
#include "common/units.hpp"
#include "io/common/atomic_file.hpp"
#include "io/common/csv_source.hpp"
#include "io/common/validate.hpp"

namespace dkf::io {

namespace fs = std::filesystem;
using units::kDegToRad;
using units::kRadToDeg;

void write_dataset_csv(const Dataset& ds, const fs::path& dir) {
  std::string imu;
  const bool increments = !ds.imu.empty() && ds.imu.front().kind == ImuSample::Kind::kIncrement;
  imu += fmt::format("# dkf imu.csv: {}\n", ds.name);
  imu += increments ? "t_s,dthx_rad,dthy_rad,dthz_rad,dvx_mps,dvy_mps,dvz_mps\n"
                    : "t_s,wx_radps,wy_radps,wz_radps,ax_mps2,ay_mps2,az_mps2\n";
  for (const auto& s : ds.imu)
    imu +=
        fmt::format("{:.9f},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", s.t_s, s.gyro_b.x(),
                    s.gyro_b.y(), s.gyro_b.z(), s.accel_b.x(), s.accel_b.y(), s.accel_b.z());
  write_file_atomic(dir / "imu.csv", imu);

  bool with_velocity = false;
  for (const auto& f : ds.gnss) with_velocity = with_velocity || f.has_velocity();
  std::string gnss = fmt::format(
      "# dkf gnss.csv: {}\nt_s,lat_deg,lon_deg,h_m,sigma_n_m,sigma_e_m,sigma_d_m{}\n", ds.name,
      with_velocity ? ",vn_mps,ve_mps,vd_mps,sigma_vn_mps,sigma_ve_mps,sigma_vd_mps" : "");
  for (const auto& f : ds.gnss) {
    gnss += fmt::format("{:.9f},{:.15f},{:.15f},{:.6f},{:.6g},{:.6g},{:.6g}", f.t_s,
                        f.lat_rad * kRadToDeg, f.lon_rad * kRadToDeg, f.h_m, f.sigma_ned_m.x(),
                        f.sigma_ned_m.y(), f.sigma_ned_m.z());
    if (with_velocity)
      gnss += fmt::format(",{:.9g},{:.9g},{:.9g},{:.6g},{:.6g},{:.6g}", f.v_n.x(), f.v_n.y(),
                          f.v_n.z(), f.sigma_v_mps.x(), f.sigma_v_mps.y(), f.sigma_v_mps.z());
    gnss += "\n";
  }
  write_file_atomic(dir / "gnss.csv", gnss);

  if (!ds.reference.empty()) {
    std::string truth = fmt::format(
        "# dkf truth.csv: "
        "{}\nt_s,lat_deg,lon_deg,h_m,vn_mps,ve_mps,vd_mps,roll_deg,pitch_deg,yaw_deg\n",
        ds.name);
    for (const auto& s : ds.reference) {
      const Vector3d rpy = s.rpy() * kRadToDeg;
      truth += fmt::format(
          "{:.9f},{:.15f},{:.15f},{:.6f},{:.9g},{:.9g},{:.9g},{:.12g},{:.12g},{:.12g}\n", s.t_s,
          s.lat_rad * kRadToDeg, s.lon_rad * kRadToDeg, s.h_m, s.v_n.x(), s.v_n.y(), s.v_n.z(),
          rpy.x(), rpy.y(), rpy.z());
    }
    write_file_atomic(dir / "truth.csv", truth);
  }
}

// The readers take one record at a time (io/common/csv_source.hpp): no whole-file table in memory.

ImuCsvSource::ImuCsvSource(const fs::path& file) : src_(std::make_unique<CsvRecordSource>(file)) {
  const CsvRecordSource& t = *src_;
  if (t.has("wx_radps")) {
    kind_ = ImuSample::Kind::kRate;
    c_ = {t.col("wx_radps"), t.col("wy_radps"), t.col("wz_radps"),
          t.col("ax_mps2"),  t.col("ay_mps2"),  t.col("az_mps2")};
  } else if (t.has("dthx_rad")) {
    kind_ = ImuSample::Kind::kIncrement;
    c_ = {t.col("dthx_rad"), t.col("dthy_rad"), t.col("dthz_rad"),
          t.col("dvx_mps"),  t.col("dvy_mps"),  t.col("dvz_mps")};
  } else {
    throw InputError(
        fmt::format("{}: header names neither rates (wx_radps,...) nor increments (dthx_rad,...)",
                    file.string()));
  }
  ct_ = t.col("t_s");
}

ImuCsvSource::~ImuCsvSource() = default;

bool ImuCsvSource::next(ImuSample& s) {
  CsvRecordSource& t = *src_;
  if (!t.next()) return false;
  s = ImuSample{};
  s.t_s = t[ct_];
  s.kind = kind_;
  s.gyro_b = Vector3d(t[c_[0]], t[c_[1]], t[c_[2]]);
  s.accel_b = Vector3d(t[c_[3]], t[c_[4]], t[c_[5]]);
  check_imu_plausible(s, t.loc());
  return true;
}

std::vector<ImuSample> read_imu_csv(const fs::path& file) {
  ImuCsvSource src(file);
  std::vector<ImuSample> out;
  ImuSample s;
  while (src.next(s)) out.push_back(s);
  return out;
}

GnssCsvSource::GnssCsvSource(const fs::path& file) : src_(std::make_unique<CsvRecordSource>(file)) {
  const CsvRecordSource& t = *src_;
  c_ = {t.col("t_s"),       t.col("lat_deg"),   t.col("lon_deg"),  t.col("h_m"),
        t.col("sigma_n_m"), t.col("sigma_e_m"), t.col("sigma_d_m")};
  with_velocity_ = t.has("vn_mps");
  if (with_velocity_)
    cv_ = {t.col("vn_mps"),       t.col("ve_mps"),       t.col("vd_mps"),
           t.col("sigma_vn_mps"), t.col("sigma_ve_mps"), t.col("sigma_vd_mps")};
}

GnssCsvSource::~GnssCsvSource() = default;

bool GnssCsvSource::next(GnssFix& f) {
  CsvRecordSource& t = *src_;
  if (!t.next()) return false;
  const Location& loc = t.loc();
  f = GnssFix{};
  f.t_s = t[c_[0]];
  f.lat_rad = check_latitude(t[c_[1]], loc) * kDegToRad;
  f.lon_rad = check_longitude(t[c_[2]], loc) * kDegToRad;
  f.h_m = check_height(t[c_[3]], loc);
  f.sigma_ned_m =
      Vector3d(check_sigma(t[c_[4]], loc, "sigma_n_m"), check_sigma(t[c_[5]], loc, "sigma_e_m"),
               check_sigma(t[c_[6]], loc, "sigma_d_m"));
  if (with_velocity_) {
    f.v_n = Vector3d(t[cv_[0]], t[cv_[1]], t[cv_[2]]);
    f.sigma_v_mps = Vector3d(check_sigma(t[cv_[3]], loc, "sigma_vn_mps"),
                             check_sigma(t[cv_[4]], loc, "sigma_ve_mps"),
                             check_sigma(t[cv_[5]], loc, "sigma_vd_mps"));
  }
  if (last_t_ && f.t_s <= *last_t_)
    fail(loc, fmt::format("time {} s is not after the previous fix ({} s)", f.t_s, *last_t_));
  last_t_ = f.t_s;
  return true;
}

std::vector<GnssFix> read_gnss_csv(const fs::path& file) {
  GnssCsvSource src(file);
  std::vector<GnssFix> out;
  GnssFix f;
  while (src.next(f)) out.push_back(f);
  return out;
}

TruthCsvSource::TruthCsvSource(const fs::path& file)
    : src_(std::make_unique<CsvRecordSource>(file)) {
  const CsvRecordSource& t = *src_;
  c_ = {t.col("t_s"),    t.col("lat_deg"), t.col("lon_deg"),  t.col("h_m"),       t.col("vn_mps"),
        t.col("ve_mps"), t.col("vd_mps"),  t.col("roll_deg"), t.col("pitch_deg"), t.col("yaw_deg")};
}

TruthCsvSource::~TruthCsvSource() = default;

bool TruthCsvSource::next(NavState& s) {
  CsvRecordSource& t = *src_;
  if (!t.next()) return false;
  const Location& loc = t.loc();
  s = NavState{};
  s.t_s = t[c_[0]];
  s.lat_rad = check_latitude(t[c_[1]], loc) * kDegToRad;
  s.lon_rad = check_longitude(t[c_[2]], loc) * kDegToRad;
  s.h_m = check_height(t[c_[3]], loc);
  s.v_n = Vector3d(t[c_[4]], t[c_[5]], t[c_[6]]);
  s.q_bn = Quaterniond(dcm_from_euler(Vector3d(t[c_[7]], t[c_[8]], t[c_[9]]) * kDegToRad));
  if (last_t_ && s.t_s <= *last_t_)
    fail(loc, fmt::format("time {} s is not after the previous record ({} s)", s.t_s, *last_t_));
  last_t_ = s.t_s;
  return true;
}

std::vector<NavState> read_truth_csv(const fs::path& file) {
  TruthCsvSource src(file);
  std::vector<NavState> out;
  NavState s;
  while (src.next(s)) out.push_back(s);
  return out;
}

Dataset read_dataset_csv(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(fmt::format("{}: no such folder (expected imu.csv, gnss.csv)", dir.string()));
  Dataset ds;
  ds.name = dir.filename().string();
  ds.imu = read_imu_csv(dir / "imu.csv");
  ds.gnss = read_gnss_csv(dir / "gnss.csv");
  if (fs::exists(dir / "truth.csv")) ds.reference = read_truth_csv(dir / "truth.csv");
  return ds;
}

}  // namespace dkf::io
