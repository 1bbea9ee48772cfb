#pragma once
// NMEA 0183 logs: fixes from GGA (position, quality, satellites, HDOP, altitude + geoid
// separation = ellipsoidal height), with RMC (date; speed and course), VTG (speed and course), ZDA
// (date) and GST (position sigmas) of the same epoch. Any two-letter talker (GP, GN, GL, GA,
// GB, ...). Other sentences and UBX frames mixed into the log are counted and skipped; checksums
// are required and verified (docs/formats.md).
//
// Fields used (NMEA 0183 v4.1):
//   GGA  time, lat ddmm.mmmm, N/S, lon dddmm.mmmm, E/W, quality (0 invalid, 1 GPS, 2 DGPS, 3 PPS,
//        4 RTK fixed, 5 RTK float, 6 estimated, 7 manual, 8 simulator), satellites, HDOP,
//        altitude above mean sea level, M, geoid separation, M, age, station
//   RMC  time, status (A valid, V void), lat, N/S, lon, E/W, speed [knots], course [deg true],
//        date ddmmyy, ...
//   VTG  course true, T, course magnetic, M, speed [knots], N, speed [km/h], K, mode
//   ZDA  time, day, month, year, ...
//   GST  time, rms, semi-major, semi-minor, orientation, sigma lat, sigma lon, sigma alt [m]
// The times are UTC: GPS time = UTC + the leap seconds (gps_time.hpp), on the date of the
// epoch's RMC or ZDA, else of the last dated epoch (a time of day earlier by more than 12 h is
// the next day), else NmeaOptions::date; epochs before any date are skipped and counted (never
// guessed).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "io/formats/gps_time.hpp"
#include "io/formats/receiver_data.hpp"
#include "io/formats/rtklib_pos.hpp"

namespace dkf::io {

struct NmeaOptions {
  /// Quality factors, floors and kept qualities, as for RTKLIB solutions (RtklibPosOptions).
  RtklibPosOptions weights;
  /// Without GST: sigma_n = sigma_e = HDOP * uere_m and sigma_d = vertical_ratio * that, then the
  /// floors and the quality factor. 0.2 m with the default factors gives a single point solution
  /// 2 m * HDOP (a typical multi-GNSS UERE), DGPS 1 m, an RTK float 0.6 m and an RTK fix 0.2 m *
  /// HDOP (conservative: NMEA does not say how good a fix is).
  double uere_m = 0.2;
  /// VDOP is not in GGA; it is typically 1.5..2 times HDOP.
  double vertical_ratio = 2.0;
  /// NMEA has no vertical velocity. horizontal (default): RMC/VTG speed and course north/east
  /// with sigma_v_h_mps, down 0 with sigma_v_d_mps (floored and weighted like the RTKLIB velocity
  /// sigmas; a speed without course, as receivers give when standing, is 0 within that speed).
  /// The filter uses it only with filter.gnss_velocity; the alignment (mounting, heading) uses it
  /// when every fix has one, else differentiates the positions: on the walk of
  /// data/rtklibexplorer/walk_0827 (about 1 m/s) that gave a heading 70 deg off and a diverged run
  /// (config/mems_walk_0827_nmea.yaml, docs/formats.md). none: no velocity.
  enum class Velocity { kNone, kHorizontal } velocity = Velocity::kHorizontal;
  double sigma_v_h_mps = 0.1;
  double sigma_v_d_mps = 1.0;
  /// The UTC date of the sentences before the first RMC or ZDA (none: they are skipped).
  std::optional<CivilDate> date;
};

/// Reads the GGA fixes of an NMEA log, streaming it in blocks. GGA quality 0 (invalid), 6
/// (estimated), 7 (manual) and 8 (simulator) are no fix. Q: 4 -> 1 (fix), 5 -> 2 (float), 2 -> 4
/// (DGPS), 1 and 3 -> 5 (single). Throws InputError naming the file when it gives no usable fix.
ReceiverData read_nmea(const std::filesystem::path& file, const NmeaOptions& opt);

/// The sentence type of an address field: "GGA" of "GNGGA"; proprietary ones ("PUBX") whole.
std::string nmea_sentence_type(std::string_view body);

/// Incremental decoding: sentences of one epoch share a time; a fix is made when the time
/// changes (or at finish).
class NmeaDecoder {
 public:
  explicit NmeaDecoder(const NmeaOptions& opt);
  ~NmeaDecoder();
  NmeaDecoder(const NmeaDecoder&) = delete;
  NmeaDecoder& operator=(const NmeaDecoder&) = delete;
  /// A valid sentence's body (between '$' and '*').
  void sentence(std::string_view body, std::size_t offset, ReceiverData& out);
  /// A valid UBX frame found in the NMEA log: counted only.
  void frame(std::uint8_t cls, std::uint8_t id, ReceiverData& out);
  /// The last epoch.
  void finish(ReceiverData& out);

 private:
  struct State;
  NmeaOptions opt_;
  std::unique_ptr<State> s_;
};

}  // namespace dkf::io
