#pragma once
// The record stream `dkf stream` reads (docs/formats.md, "Record stream"): one record per line,
// the first field naming its kind, units as in dkf's CSV data sets (io/formats/dkf_csv.hpp):
//   init,t_s,lat_deg,lon_deg,h_m,vn_mps,ve_mps,vd_mps,roll_deg,pitch_deg,yaw_deg
//   imu,t_s,wx_radps,wy_radps,wz_radps,ax_mps2,ay_mps2,az_mps2          (rates, body FRD)
//   gnss,t_s,lat_deg,lon_deg,h_m,sigma_n_m,sigma_e_m,sigma_d_m[,vn,ve,vd,sigma_vn,sigma_ve,sigma_vd]
// Blank lines and lines starting with '#' are skipped.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/imu_sample.hpp"
#include "common/nav_state.hpp"
#include "io/common/text_reader.hpp"

namespace dkf::io {

struct StreamRecord {
  enum class Kind { kInit, kImu, kGnss };
  Kind kind = Kind::kImu;
  NavState init;
  ImuSample imu;
  GnssFix gnss;
};

/// Nothing for a blank or comment line; throws InputError naming loc for anything malformed.
std::optional<StreamRecord> parse_stream_line(std::string_view line, const Location& loc);

/// The writer: each record as one line, its numbers in the shortest form that reads back to the
/// same double (the angles in degrees, as the format has them: a round trip through degrees may
/// move the last bit of a radian value).
void append_stream_line(std::string& out, const NavState& init);
void append_stream_line(std::string& out, const ImuSample& rate_record);
void append_stream_line(std::string& out, const GnssFix& fix);

/// Records and fixes interleaved as a live system receives them: each fix before the first IMU
/// record at or after its time plus delay_s (0: on time, as dkf ekf feeds a recording; a
/// receiver's 50-200 ms latency otherwise). init, when given, first. Throws InputError for
/// increment records (the stream carries rates).
std::string record_stream(const std::vector<ImuSample>& imu, const std::vector<GnssFix>& gnss,
                          const std::optional<NavState>& init, double delay_s = 0.0);

}  // namespace dkf::io
