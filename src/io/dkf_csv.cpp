#include "io/dkf_csv.hpp"

#include <fmt/format.h>

#include "common/error.hpp"
#include "common/units.hpp"
#include "io/atomic_file.hpp"
#include "io/csv_table.hpp"
#include "io/validate.hpp"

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

std::vector<ImuSample> read_imu_csv(const fs::path& file) {
  const CsvTable t = read_csv_table(file);
  ImuSample::Kind kind;
  std::array<std::size_t, 6> c{};
  if (t.has("wx_radps")) {
    kind = ImuSample::Kind::kRate;
    c = {t.col("wx_radps"), t.col("wy_radps"), t.col("wz_radps"),
         t.col("ax_mps2"),  t.col("ay_mps2"),  t.col("az_mps2")};
  } else if (t.has("dthx_rad")) {
    kind = ImuSample::Kind::kIncrement;
    c = {t.col("dthx_rad"), t.col("dthy_rad"), t.col("dthz_rad"),
         t.col("dvx_mps"),  t.col("dvy_mps"),  t.col("dvz_mps")};
  } else {
    throw InputError(
        fmt::format("{}: header names neither rates (wx_radps,...) nor increments (dthx_rad,...)",
                    file.string()));
  }
  const std::size_t ct = t.col("t_s");
  std::vector<ImuSample> out;
  out.reserve(t.rows.size());
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const auto& r = t.rows[i];
    ImuSample s;
    s.t_s = r[ct];
    s.kind = kind;
    s.gyro_b = Vector3d(r[c[0]], r[c[1]], r[c[2]]);
    s.accel_b = Vector3d(r[c[3]], r[c[4]], r[c[5]]);
    check_imu_plausible(s, t.loc(i));
    out.push_back(s);
  }
  return out;
}

std::vector<GnssFix> read_gnss_csv(const fs::path& file) {
  const CsvTable t = read_csv_table(file);
  const std::size_t ct = t.col("t_s"), cla = t.col("lat_deg"), clo = t.col("lon_deg"),
                    ch = t.col("h_m");
  const std::size_t sn = t.col("sigma_n_m"), se = t.col("sigma_e_m"), sd = t.col("sigma_d_m");
  std::vector<GnssFix> out;
  out.reserve(t.rows.size());
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const auto& r = t.rows[i];
    const Location loc = t.loc(i);
    GnssFix f;
    f.t_s = r[ct];
    f.lat_rad = check_latitude(r[cla], loc) * kDegToRad;
    f.lon_rad = check_longitude(r[clo], loc) * kDegToRad;
    f.h_m = check_height(r[ch], loc);
    f.sigma_ned_m =
        Vector3d(check_sigma(r[sn], loc, "sigma_n_m"), check_sigma(r[se], loc, "sigma_e_m"),
                 check_sigma(r[sd], loc, "sigma_d_m"));
    if (t.has("vn_mps")) {
      f.v_n = Vector3d(r[t.col("vn_mps")], r[t.col("ve_mps")], r[t.col("vd_mps")]);
      f.sigma_v_mps = Vector3d(check_sigma(r[t.col("sigma_vn_mps")], loc, "sigma_vn_mps"),
                               check_sigma(r[t.col("sigma_ve_mps")], loc, "sigma_ve_mps"),
                               check_sigma(r[t.col("sigma_vd_mps")], loc, "sigma_vd_mps"));
    }
    if (!out.empty() && f.t_s <= out.back().t_s)
      fail(loc,
           fmt::format("time {} s is not after the previous fix ({} s)", f.t_s, out.back().t_s));
    out.push_back(f);
  }
  return out;
}

std::vector<NavState> read_truth_csv(const fs::path& file) {
  const CsvTable t = read_csv_table(file);
  const std::size_t ct = t.col("t_s"), cla = t.col("lat_deg"), clo = t.col("lon_deg"),
                    ch = t.col("h_m");
  const std::size_t cvn = t.col("vn_mps"), cve = t.col("ve_mps"), cvd = t.col("vd_mps");
  const std::size_t cr = t.col("roll_deg"), cp = t.col("pitch_deg"), cy = t.col("yaw_deg");
  std::vector<NavState> out;
  out.reserve(t.rows.size());
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const auto& r = t.rows[i];
    const Location loc = t.loc(i);
    NavState s;
    s.t_s = r[ct];
    s.lat_rad = check_latitude(r[cla], loc) * kDegToRad;
    s.lon_rad = check_longitude(r[clo], loc) * kDegToRad;
    s.h_m = check_height(r[ch], loc);
    s.v_n = Vector3d(r[cvn], r[cve], r[cvd]);
    s.q_bn = Quaterniond(dcm_from_euler(Vector3d(r[cr], r[cp], r[cy]) * kDegToRad));
    if (!out.empty() && s.t_s <= out.back().t_s)
      fail(loc,
           fmt::format("time {} s is not after the previous record ({} s)", s.t_s, out.back().t_s));
    out.push_back(s);
  }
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
