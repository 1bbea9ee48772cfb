#pragma once
// Writes GNSS fixes as a receiver would log them, NMEA 0183 (GGA, RMC, VTG, GST per epoch) or UBX
// NAV-PVT frames, with seeded faults injected (flipped checksums, cut-short messages, garbage
// bytes, foreign messages), so that the receiver readers' fixtures are made by the project
// (`dkf convert`). The layouts are those the readers take (nmea.hpp, ubx.hpp).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "common/imu_sample.hpp"

namespace dkf::io {

enum class ReceiverFormat { kNmea, kUbx };

/// How many of each fault to inject; each hits a different epoch, never two neighbours, never the
/// last one, so that each is counted exactly once by the reader (docs/formats.md).
struct ReceiverFaults {
  std::size_t bad_checksum = 0;  ///< a checksum byte (UBX) or digit (NMEA) changed
  std::size_t truncated = 0;     ///< a message cut short (the rest of it missing)
  std::size_t garbage = 0;       ///< runs of 1..32 random bytes between epochs (no sync byte)
  std::size_t foreign = 0;       ///< valid messages of other kinds between epochs
  std::uint64_t seed = 1;
  std::size_t total() const { return bad_checksum + truncated + garbage + foreign; }
};

/// What was written: the reader's counts of the same log must match.
struct ReceiverWriteReport {
  std::size_t epochs = 0;
  std::size_t bad_checksum = 0;
  std::size_t truncated = 0;
  std::size_t garbage_runs = 0;
  std::size_t foreign_ubx = 0;   ///< valid UBX frames other than NAV-PVT
  std::size_t foreign_nmea = 0;  ///< valid NMEA sentences the reader does not use (TXT, GSV)
  /// Epochs whose position message (NAV-PVT, GGA) was damaged: no fix for them.
  std::size_t position_lost = 0;
  /// Bytes the reader will count as garbage: the runs, the UBX frames skipped for their checksum
  /// and the cut-short UBX frames.
  std::size_t expected_garbage_bytes = 0;
  std::size_t bytes = 0;
};

/// One epoch's sentences, GGA, RMC, VTG (when the fix has velocity) and GST, CR LF ended. The
/// times are UTC (GPS - leap seconds), with three decimals; the ellipsoidal height goes into GGA's
/// altitude with a geoid separation of 0 (dkf has no geoid model); the quality maps back from
/// RTKLIB's Q (1 -> 4 RTK fixed, 2 -> 5 float, 3 and 4 -> 2 DGPS, 5 and 6 -> 1); GST carries
/// sigma_ned_m, HDOP is written as 1.0.
std::vector<std::string> nmea_epoch_sentences(const GnssFix& fix);

/// One UBX-NAV-PVT frame of the fix: gnssFixOK, fixType 3, carrSoln and diffSoln from Q, hAcc =
/// |(sigma_n, sigma_e)|, vAcc = sigma_d, sAcc = |sigma_v| (0 without velocity), valid date and
/// time (UTC from the GPS time and the leap seconds).
std::string ubx_nav_pvt_frame(const GnssFix& fix);

/// A UBX frame of any class and id around the payload, with its checksum.
std::string ubx_frame(std::uint8_t cls, std::uint8_t id, const std::string& payload);

/// Writes the log with the faults; throws InputError naming the file when it cannot be written or
/// when there are too few epochs for the faults (each needs an epoch of its own and a clean one
/// after it).
ReceiverWriteReport write_receiver_log(const std::filesystem::path& file,
                                       const std::vector<GnssFix>& fixes, ReceiverFormat format,
                                       const ReceiverFaults& faults);

}  // namespace dkf::io
