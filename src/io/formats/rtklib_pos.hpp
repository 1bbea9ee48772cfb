#pragma once
// RTKLIB position solution files (.pos) with geodetic output (lat/lon/height in degrees and m), as
// rnx2rtkp/rtkpost/rtknavi/str2str write them. Header lines start with '%'; the last '%' line
// before the data names the columns:
//   GPST  latitude(deg) longitude(deg) height(m) Q ns sdn(m) sde(m) sdu(m) sdne(m) sdeu(m) sdun(m)
//   age(s) ratio [vn(m/s) ve(m/s) vu(m/s) sdvn sdve sdvu sdvne sdveu sdvun]
// The time is GPST, "YYYY/MM/DD HH:MM:SS.sss" or "WWWW SSSSSS.sss" (GPS week, seconds of week).
// RTKLIB's velocity is north/east/up; it is turned into NED (vd = -vu). See docs/formats.md.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "common/imu_sample.hpp"
#include "common/nav_state.hpp"

namespace dkf::io {

/// RTKLIB's solution quality flag Q.
enum class RtkQuality : int { kFix = 1, kFloat = 2, kSbas = 3, kDgps = 4, kSingle = 5, kPpp = 6 };

/// "fix", "float", "sbas", "dgps", "single", "ppp" (lower case).
const char* rtk_quality_name(int q);
/// The flag of a name above, or 0 when it is none of them.
int rtk_quality_from_name(const std::string& name);

struct RtklibPosOptions {
  /// Sigma multiplier per quality, indexed by Q (index 0 unused): a float solution weighs less than
  /// a fix, a single point solution less still.
  std::array<double, 7> quality_factor{0.0, 1.0, 3.0, 5.0, 5.0, 10.0, 2.0};
  /// Floors applied to the file's sdn/sde/sdu (m, N E D) before the factor: RTKLIB's formal sigmas
  /// of a fix (about 1 cm) are optimistic, and they may be 0.
  Eigen::Vector3d floor_m = Eigen::Vector3d(0.02, 0.02, 0.04);
  /// Same for the velocity sigmas sdvn/sdve/sdvu (m/s).
  Eigen::Vector3d floor_v_mps = Eigen::Vector3d(0.05, 0.05, 0.1);
  /// keep[Q]: epochs whose quality is not kept are dropped (default: keep all).
  std::array<bool, 7> keep{false, true, true, true, true, true, true};
};

/// What the file says about an epoch besides the fix.
struct RtklibEpochInfo {
  int quality = 0;   ///< Q, 1..6
  int num_sats = 0;  ///< ns
  double age_s = 0.0;
  double ratio = 0.0;  ///< ambiguity ratio test
  std::size_t line = 0;
};

struct RtklibPosData {
  /// t_s: GPS seconds since 1980-01-06 00:00:00 GPST. sigma_ned_m = max(sd, floor) * factor(Q).
  std::vector<GnssFix> fixes;
  std::vector<RtklibEpochInfo> info;  ///< one per fix
  bool has_velocity = false;          ///< the column header names vn ve vu ...
  bool week_tow_time = false;         ///< the file's time was "week seconds-of-week"
  std::size_t dropped_by_quality = 0;
  std::array<std::size_t, 7> count_by_quality{};  ///< over all epochs of the file, kept or not
};

RtklibPosData read_rtklib_pos(const std::filesystem::path& file, const RtklibPosOptions& opt);

/// The solution as a reference track: positions, velocity when the file has it, identity
/// attitude (Dataset::reference_has_attitude must then be false). t_s as in RtklibPosData.
std::vector<NavState> rtklib_reference_track(const RtklibPosData& pos);

/// GNSS fixes as a reference track (what rtklib_reference_track and the receiver readers'
/// receiver_reference_track share): positions, the fix's velocity where velocity_always or the
/// fix has one, identity attitude.
std::vector<NavState> reference_track_of_fixes(const std::vector<GnssFix>& fixes,
                                               bool velocity_always);

}  // namespace dkf::io
