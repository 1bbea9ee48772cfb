#include "io/results/results_rows.hpp"

#include <fmt/format.h>

#include "common/gps_time.hpp"
#include "common/units.hpp"
#include "io/common/number_format.hpp"
#include "io/formats/gps_time.hpp"
#include "io/formats/kfgins.hpp"

namespace dkf::io {

using units::kRadToDeg;

const char* const kSolutionCsvHeader =
    "time_s,lat_deg,lon_deg,h_m,vn_mps,ve_mps,vd_mps,roll_deg,pitch_deg,yaw_deg,sigma_n_m,sigma_e_"
    "m,sigma_d_m,sigma_vn_mps,sigma_ve_mps,sigma_vd_mps,sigma_att_n_deg,sigma_att_e_deg,sigma_att_"
    "d_deg,gnss_used,in_outage,model_prior\n";
const char* const kSolutionCsvHeaderGpsTime =
    "time_s,gps_week,gps_tow_s,utc_unix_s,lat_deg,lon_deg,h_m,vn_mps,ve_mps,vd_mps,roll_deg,pitch_"
    "deg,yaw_deg,"
    "sigma_n_m,sigma_e_m,sigma_d_m,sigma_vn_mps,sigma_ve_mps,sigma_vd_mps,sigma_att_n_deg,sigma_"
    "att_"
    "e_deg,sigma_att_d_deg,gnss_used,in_outage,model_prior\n";
const char* const kBiasesCsvHeader =
    "time_s,bax_mps2,bay_mps2,baz_mps2,bgx_degph,bgy_degph,bgz_degph,sigma_bax_mps2,sigma_bay_"
    "mps2,sigma_baz_mps2,sigma_bgx_degph,sigma_bgy_degph,sigma_bgz_degph\n";
const char* const kErrorsCsvHeader =
    "time_s,err_n_m,err_e_m,err_d_m,err_horiz_m,err_3d_m,err_vn_mps,err_ve_mps,err_vd_mps,err_att_"
    "n_deg,err_att_e_deg,err_att_d_deg,in_outage\n";

void append_solution_row(std::string& out, const filter::EpochRecord& e,
                         std::optional<double> gps_origin_s) {
  const Eigen::Vector3d rpy = e.nav.rpy() * kRadToDeg;
  const auto& q = e.sigma;
  RowWriter w(out);
  w.fixed(e.t_s, 6).ch(',');
  if (gps_origin_s) {
    const GpsWeekTime g = gps_week_time(*gps_origin_s, e.t_s);
    w.integer(g.week).ch(',').fixed(g.tow_s, 6).ch(',');
    w.fixed(unix_utc_from_gps(g.week, g.tow_s), 3).ch(',');
  }
  w.fixed(e.nav.lat_rad * kRadToDeg, 10).ch(',');
  w.fixed(e.nav.lon_rad * kRadToDeg, 10).ch(',').fixed(e.nav.h_m, 4).ch(',');
  for (int i = 0; i < 3; ++i) w.fixed(e.nav.v_n(i), 4).ch(',');
  for (int i = 0; i < 3; ++i) w.fixed(rpy(i), 5).ch(',');
  for (int i = 0; i < 6; ++i) w.general(q(i), 4).ch(',');
  for (int i = 6; i < 9; ++i) w.general(q(i) * kRadToDeg, 4).ch(',');
  w.integer(e.gnss_used ? 1 : 0).ch(',').integer(e.in_outage ? 1 : 0).ch(',');
  w.integer(e.model_prior ? 1 : 0).ch('\n');
}

void append_biases_row(std::string& out, const filter::EpochRecord& e) {
  const double dph = kRadToDeg * 3600.0;
  const auto& b = e.bias;
  const auto& q = e.sigma;
  RowWriter w(out);
  w.fixed(e.t_s, 6).ch(',');
  for (int i = 0; i < 3; ++i) w.general(b.b_acc_b(i), 6).ch(',');
  for (int i = 0; i < 3; ++i) w.general(b.b_gyro_b(i) * dph, 6).ch(',');
  for (int i = 9; i < 12; ++i) w.general(q(i), 4).ch(',');
  w.general(q(12) * dph, 4).ch(',').general(q(13) * dph, 4).ch(',');
  w.general(q(14) * dph, 4).ch('\n');
}

void append_errors_row(std::string& out, const filter::EpochRecord& rec,
                       const pipeline::EpochError& e) {
  if (!e.valid) return;
  const Eigen::Vector3d a = e.att_rad * kRadToDeg;
  RowWriter w(out);
  w.fixed(rec.t_s, 6).ch(',');
  for (int i = 0; i < 3; ++i) w.fixed(e.pos_ned_m(i), 4).ch(',');
  w.fixed(e.pos_ned_m.head<2>().norm(), 4).ch(',').fixed(e.pos_ned_m.norm(), 4).ch(',');
  for (int i = 0; i < 3; ++i) w.fixed(e.vel_ned_mps(i), 4).ch(',');
  for (int i = 0; i < 3; ++i) w.fixed(a(i), 5).ch(',');
  w.integer(rec.in_outage ? 1 : 0).ch('\n');
}

void append_kfgins_imu_err_row(std::string& out, const filter::EpochRecord& e,
                               std::optional<double> gps_origin_s) {
  const double dph = kRadToDeg * 3600.0;
  int week = 0;
  double sow = e.t_s;
  if (gps_origin_s) gps_week_sow(*gps_origin_s + e.t_s, week, sow);
  const auto& b = e.bias;
  RowWriter w(out);
  w.fixed(sow, 6);
  for (int i = 0; i < 3; ++i) w.ch(' ').fixed(b.b_gyro_b(i) * dph, 6);
  for (int i = 0; i < 3; ++i) w.ch(' ').fixed(b.b_acc_b(i) / units::kMilliGalToMps2, 4);
  w.ch('\n');
}

}  // namespace dkf::io
