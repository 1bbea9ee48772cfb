#include "io/results_rows.hpp"

#include <fmt/format.h>

#include <iterator>

#include "common/units.hpp"
#include "io/kfgins.hpp"

namespace dkf::io {

using units::kRadToDeg;

const char* const kSolutionCsvHeader =
    "time_s,lat_deg,lon_deg,h_m,vn_mps,ve_mps,vd_mps,roll_deg,pitch_deg,yaw_deg,sigma_n_m,sigma_e_"
    "m,sigma_d_m,sigma_vn_mps,sigma_ve_mps,sigma_vd_mps,sigma_att_n_deg,sigma_att_e_deg,sigma_att_"
    "d_deg,gnss_used,in_outage,model_prior\n";
const char* const kBiasesCsvHeader =
    "time_s,bax_mps2,bay_mps2,baz_mps2,bgx_degph,bgy_degph,bgz_degph,sigma_bax_mps2,sigma_bay_"
    "mps2,sigma_baz_mps2,sigma_bgx_degph,sigma_bgy_degph,sigma_bgz_degph\n";
const char* const kErrorsCsvHeader =
    "time_s,err_n_m,err_e_m,err_d_m,err_horiz_m,err_3d_m,err_vn_mps,err_ve_mps,err_vd_mps,err_att_"
    "n_deg,err_att_e_deg,err_att_d_deg,in_outage\n";

void append_solution_row(std::string& out, const filter::EpochRecord& e) {
  const Eigen::Vector3d rpy = e.nav.rpy() * kRadToDeg;
  const auto& q = e.sigma;
  fmt::format_to(
      std::back_inserter(out),
      "{:.6f},{:.10f},{:.10f},{:.4f},{:.4f},{:.4f},{:.4f},{:.5f},{:.5f},{:.5f},{:.4g},{:."
      "4g},{:.4g},{:.4g},{:.4g},{:.4g},{:.4g},{:.4g},{:.4g},{:d},{:d},{:d}\n",
      e.t_s, e.nav.lat_rad * kRadToDeg, e.nav.lon_rad * kRadToDeg, e.nav.h_m, e.nav.v_n.x(),
      e.nav.v_n.y(), e.nav.v_n.z(), rpy.x(), rpy.y(), rpy.z(), q(0), q(1), q(2), q(3), q(4), q(5),
      q(6) * kRadToDeg, q(7) * kRadToDeg, q(8) * kRadToDeg, e.gnss_used ? 1 : 0,
      e.in_outage ? 1 : 0, e.model_prior ? 1 : 0);
}

void append_biases_row(std::string& out, const filter::EpochRecord& e) {
  const double dph = kRadToDeg * 3600.0;
  const auto& b = e.bias;
  const auto& q = e.sigma;
  fmt::format_to(std::back_inserter(out),
                 "{:.6f},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.4g},{:.4g},{:.4g},{:.4g},{:."
                 "4g},{:.4g}\n",
                 e.t_s, b.b_acc_b.x(), b.b_acc_b.y(), b.b_acc_b.z(), b.b_gyro_b.x() * dph,
                 b.b_gyro_b.y() * dph, b.b_gyro_b.z() * dph, q(9), q(10), q(11), q(12) * dph,
                 q(13) * dph, q(14) * dph);
}

void append_errors_row(std::string& out, const filter::EpochRecord& rec,
                       const eval::EpochError& e) {
  if (!e.valid) return;
  const Eigen::Vector3d a = e.att_rad * kRadToDeg;
  fmt::format_to(std::back_inserter(out),
                 "{:.6f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.5f},{:.5f},{:."
                 "5f},{:d}\n",
                 rec.t_s, e.pos_ned_m.x(), e.pos_ned_m.y(), e.pos_ned_m.z(),
                 e.pos_ned_m.head<2>().norm(), e.pos_ned_m.norm(), e.vel_ned_mps.x(),
                 e.vel_ned_mps.y(), e.vel_ned_mps.z(), a.x(), a.y(), a.z(), rec.in_outage ? 1 : 0);
}

void append_kfgins_imu_err_row(std::string& out, const filter::EpochRecord& e,
                               std::optional<double> gps_origin_s) {
  const double dph = kRadToDeg * 3600.0;
  int week = 0;
  double sow = e.t_s;
  if (gps_origin_s) gps_week_sow(*gps_origin_s + e.t_s, week, sow);
  const auto& b = e.bias;
  fmt::format_to(std::back_inserter(out), "{:.6f} {:.6f} {:.6f} {:.6f} {:.4f} {:.4f} {:.4f}\n", sow,
                 b.b_gyro_b.x() * dph, b.b_gyro_b.y() * dph, b.b_gyro_b.z() * dph,
                 b.b_acc_b.x() / units::kMilliGalToMps2, b.b_acc_b.y() / units::kMilliGalToMps2,
                 b.b_acc_b.z() / units::kMilliGalToMps2);
}

}  // namespace dkf::io
