#pragma once
// What the receiver readers (UBX NAV-PVT: ubx.hpp, NMEA 0183: nmea.hpp) give: fixes on the GPS
// time base of RtklibPosData, and a report that counts every message and every skipped one.
#include <array>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "common/imu_sample.hpp"
#include "common/nav_state.hpp"
#include "io/formats/receiver_scanner.hpp"

namespace dkf::io {

struct ReceiverReport {
  ScanReport scan;  ///< framing: valid, failed, cut short, garbage
  /// Valid messages by name ("NAV-PVT", "RXM-RAWX", "UBX-0A-04", "GGA", "RMC", "TXT", ...).
  std::map<std::string, std::size_t> messages;
  std::size_t epochs = 0;            ///< navigation epochs seen (a NAV-PVT; an NMEA time)
  std::size_t no_fix = 0;            ///< epochs without a usable fix (quality / fix type / flags)
  std::size_t no_time = 0;           ///< epochs whose date or GPS week is not known
  std::size_t without_position = 0;  ///< NMEA epochs without a GGA (RMC or GST alone)
  std::size_t no_sigma = 0;          ///< NMEA fixes with neither GST nor HDOP
  std::size_t bad_fields = 0;        ///< valid frames whose fields do not parse or are out of range
  std::size_t not_after_previous = 0;  ///< fixes whose time is not after the previous fix's
  std::size_t dropped_by_quality = 0;  ///< fixes of a quality not kept
  std::array<std::size_t, 7> count_by_quality{};  ///< by RTKLIB Q of the usable fixes, kept or not
  std::size_t fixes = 0;                          ///< fixes returned
};

/// What the file says about an epoch besides the fix.
struct ReceiverEpochInfo {
  int quality = 0;         ///< RTKLIB's Q: 1 fix, 2 float, 4 DGPS, 5 single
  int num_sats = 0;        ///< satellites used
  std::size_t offset = 0;  ///< byte offset of the epoch's position message in the file
};

struct ReceiverData {
  /// t_s: GPS seconds since 1980-01-06 00:00:00 GPST (as RtklibPosData). sigma_ned_m =
  /// max(receiver sigma, floor) * factor(Q), as for RTKLIB solutions.
  std::vector<GnssFix> fixes;
  std::vector<ReceiverEpochInfo> info;  ///< one per fix
  ReceiverReport report;
};

/// One line for the run's data notes: the counts of fixes, messages and skipped input.
std::string describe_receiver_report(const ReceiverReport& r, const std::string& file_name);

/// The fixes as a reference track: positions, velocity when the fixes have it, identity attitude
/// (Dataset::reference_has_attitude must then be false).
std::vector<NavState> receiver_reference_track(const ReceiverData& d);

/// The report's counts of skipped input, summed (0 for a clean log).
std::size_t skipped_total(const ReceiverReport& r);

}  // namespace dkf::io
