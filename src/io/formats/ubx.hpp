#pragma once
// u-blox UBX logs: the receiver's own solution from UBX-NAV-PVT (class 0x01, id 0x07, 92-byte
// payload), every other UBX message (RXM-RAWX, RXM-SFRBX, ...) and NMEA sentences mixed into the
// log counted and skipped (docs/formats.md).
//
// NAV-PVT payload layout (u-blox ZED-F9P Interface Description UBX-18010854 R04, section 5.14.11,
// "UBX-NAV-PVT"), little-endian: 0 U4 iTOW [ms], 4 U2 year, 6 U1 month, 7 day, 8 hour, 9 min,
// 10 sec (UTC), 11 X1 valid (bit 0 validDate, bit 1 validTime), 12 U4 tAcc [ns], 16 I4 nano [ns],
// 20 U1 fixType (0 none, 1 dead reckoning, 2 2D, 3 3D, 4 GNSS + dead reckoning, 5 time only),
// 21 X1 flags (bit 0 gnssFixOK, bit 1 diffSoln, bits 6-7 carrSoln: 0 none, 1 float, 2 fixed),
// 22 X1 flags2, 23 U1 numSV, 24 I4 lon [1e-7 deg], 28 I4 lat [1e-7 deg], 32 I4 height above the
// ellipsoid [mm], 36 I4 hMSL [mm], 40 U4 hAcc [mm], 44 U4 vAcc [mm], 48/52/56 I4 velN/velE/velD
// [mm/s], 60 I4 gSpeed, 64 I4 headMot, 68 U4 sAcc [mm/s], 72 U4 headAcc, 76 U2 pDOP [0.01].
#include <filesystem>
#include <string_view>

#include "io/formats/receiver_data.hpp"
#include "io/formats/rtklib_pos.hpp"

namespace dkf::io {

struct UbxOptions {
  /// Quality factors, floors and kept qualities, as for RTKLIB solutions (RtklibPosOptions): the
  /// receiver's accuracy estimates take the place of RTKLIB's sdn/sde/sdu.
  RtklibPosOptions weights;
  /// GPS week of the NAV-PVT messages before the first with a valid UTC date (-1: those are
  /// skipped and counted as no_time). Later weeks follow from the dates and iTOW roll-overs.
  int gps_week = -1;
  /// Use the NAV-PVT velocity (NED, sigma sAcc / sqrt(3) per axis, floored and weighted).
  bool velocity = true;
};

inline constexpr std::size_t kNavPvtLength = 92;

/// Reads the NAV-PVT fixes of a UBX log, streaming it in blocks. A usable fix has gnssFixOK set
/// and fixType 3 (3D) or 4 (GNSS + dead reckoning): a 2D fix's height is assumed, not measured.
/// Q: carrSoln 2 -> 1 (fix), 1 -> 2 (float), else diffSoln -> 4 (DGPS), else 5 (single).
/// sigma_ned_m = max((hAcc / sqrt 2, hAcc / sqrt 2, vAcc), floor) * factor(Q). Time: GPS week
/// (from the UTC date and GPS-UTC leap seconds) * 604800 + iTOW / 1000. Throws InputError naming
/// the file when it gives no usable fix.
ReceiverData read_ubx(const std::filesystem::path& file, const UbxOptions& opt);

/// The name of a UBX message for the report: "NAV-PVT", "RXM-RAWX", ... or "UBX-0A-04".
std::string ubx_message_name(std::uint8_t cls, std::uint8_t id);

/// Incremental NAV-PVT decoding, for read_ubx and the record stream (dkf stream).
class UbxDecoder {
 public:
  explicit UbxDecoder(const UbxOptions& opt) : opt_(opt) {}
  /// A valid UBX frame; a usable NAV-PVT adds a fix to out.
  void frame(std::uint8_t cls, std::uint8_t id, std::string_view payload, std::size_t offset,
             ReceiverData& out);
  /// A valid NMEA sentence found in the UBX log: counted only.
  void sentence(std::string_view body, ReceiverData& out);

 private:
  UbxOptions opt_;
  long week_ = -1;  ///< GPS week of the last NAV-PVT with a known week
  long last_itow_ms_ = -1;
};

}  // namespace dkf::io
