#pragma once
// RTKLIB's binary time-tag file (<log>.tag, written by str2str/rtknavi beside a logged stream): it
// records, for each chunk of bytes the logger wrote, the host time at which the chunk arrived.
// Layout, all little-endian:
//   60 bytes  header text, starts with "TIMETAG RTKLIB" (rest: version, NUL padded)
//   uint32    tick_f   host tick (ms) at the start of the log
//   uint32    time     start time, GPST as unix-style seconds (seconds since 1970-01-01 GPST)
//   double    sec      fraction of a second of the start time
//   then pairs of uint32 tick_ms (ms since the start) and uint32 file_pos (byte count of the
//   logged file after the chunk).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace dkf::io {

/// GPST seconds since 1970-01-01 (unix-style) minus this = GPS seconds since 1980-01-06 00:00:00.
inline constexpr double kUnixToGpsEpochS = 315964800.0;

struct TimeTagPair {
  std::uint32_t tick_ms = 0;   ///< ms since the start of the log
  std::uint32_t file_pos = 0;  ///< bytes of the logged file written by then
};

struct RtklibTimeTag {
  std::string header_text;  ///< the header's text up to the first NUL, e.g. "TIMETAG RTKLIB demo5"
  std::uint32_t tick_f = 0;
  std::uint32_t start_time_s = 0;  ///< GPST, unix-style whole seconds
  double start_frac_s = 0.0;
  std::vector<TimeTagPair> pairs;
  /// Start time as GPS seconds since 1980-01-06 (GPST is continuous: no leap seconds).
  double start_gps_s() const {
    return (static_cast<double>(start_time_s) - kUnixToGpsEpochS) + start_frac_s;
  }
  /// GPS seconds since 1980-01-06 at which pair k's chunk was received.
  double pair_gps_s(std::size_t k) const { return start_gps_s() + 1e-3 * pairs[k].tick_ms; }
};

/// Reads and checks a time-tag file: header text, whole pairs, at least one pair, ticks that do
/// not go back (equal ticks are accepted: two chunks within one ms), file positions that do not go
/// back. Errors are InputError naming the file and the byte offset.
RtklibTimeTag read_rtklib_timetag(const std::filesystem::path& file);

/// Same, from the file's bytes (for tests); `name` is used in error messages.
RtklibTimeTag parse_rtklib_timetag(const std::string& bytes, const std::string& name);

}  // namespace dkf::io
