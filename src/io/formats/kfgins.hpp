#pragma once
// The text formats of KF-GINS (i2Nav's loosely coupled GNSS/INS, Wuhan University), all
// whitespace-separated, times in seconds of the GPS week, geodetic WGS-84 in degrees:
//   IMU file        t dtheta_x dtheta_y dtheta_z (rad) dv_x dv_y dv_z (m/s): increments over the
//                   interval ending at t, body front-right-down
//   GNSS file       t lat lon h std_n std_e std_d (m) [vn ve vd std_vn std_ve std_vd (m/s)]
//   navigation      [week] sow lat lon h vn ve vd (m/s, NED) roll pitch yaw (deg): KF-GINS's
//                   NavResult.nav has the week (11 columns), truth files often not (10 columns)
// Attitude: body FRD to NED, C_bn = Rz(yaw) Ry(pitch) Rx(roll). See docs/formats.md.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "common/imu_sample.hpp"
#include "common/nav_state.hpp"

namespace dkf::io {

/// t_s: seconds of the GPS week.
std::vector<ImuSample> read_kfgins_imu(const std::filesystem::path& file);

/// t_s: seconds of the GPS week. 7 columns, or 13 with velocity and its sigmas.
std::vector<GnssFix> read_kfgins_gnss(const std::filesystem::path& file);

struct KfginsNav {
  /// t_s: GPS seconds since 1980-01-06 when the file has the week column, else seconds of week.
  std::vector<NavState> states;
  bool has_week = false;
};

/// 11 columns (week first) or 10 (no week), decided by the first record; every record must have
/// the same count.
KfginsNav read_kfgins_nav(const std::filesystem::path& file);

/// The text of a NavResult.nav: one line "week sow lat lon h vn ve vd roll pitch yaw" per state,
/// lat/lon with 9 decimals, h and velocity 4, angles 5. gps_origin_s: GPS seconds (since
/// 1980-01-06, or seconds of week for a week-less data set) of t_s = 0; none: week 0 and sow = t_s.
/// One line of it, appended to out (the streaming results writer).
void append_kfgins_nav_row(std::string& out, const NavState& state,
                           std::optional<double> gps_origin_s);
std::string kfgins_nav_text(const std::vector<NavState>& states,
                            std::optional<double> gps_origin_s);

/// Week and seconds of week of a GPS time (seconds since 1980-01-06; a time below one week gives
/// week 0).
void gps_week_sow(double gps_s, int& week, double& sow);

}  // namespace dkf::io
