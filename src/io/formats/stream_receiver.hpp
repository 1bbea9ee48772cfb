#pragma once
// Receiver messages mixed into the record stream of `dkf stream` (docs/formats.md, "Record
// stream"), as a receiver's port mixes them: NMEA sentences as lines starting with '$', UBX frames
// (sync 0xB5 0x62) between lines. Their fixes go to the filter like gnss records, on the stream's
// time base: the receiver's GPS time minus `t0_gps_s`. A u-blox port usually carries the same
// solution twice, as NAV-PVT and as NMEA: once a NAV-PVT fix has come, NMEA fixes are counted
// (nmea_duplicates) and not used.
#include <string_view>
#include <vector>

#include "io/formats/nmea.hpp"
#include "io/formats/receiver_scanner.hpp"
#include "io/formats/ubx.hpp"

namespace dkf::io {

class StreamReceiverInput {
 public:
  /// t0_gps_s: GPS seconds (since 1980-01-06) of the stream's t_s = 0.
  StreamReceiverInput(const NmeaOptions& nmea, const UbxOptions& ubx, double t0_gps_s);

  /// A UBX frame as it came (sync to checksum; a cut-short one at the end of the input too).
  void ubx_frame(std::string_view bytes);
  /// An NMEA sentence line without its line end.
  void nmea_line(std::string_view line);
  /// Another kind of record arrived: the NMEA epoch in progress is complete (a receiver writes an
  /// epoch's sentences together), its fix is made.
  void close_epoch();
  /// The end of the input.
  void finish();

  /// The fixes made since the last call, in stream time, oldest first.
  std::vector<GnssFix> take_fixes();
  /// Counts of both readers over everything fed (messages, skipped input).
  ReceiverReport report() const;
  bool seen_any() const { return scanner_.report().bytes > 0; }
  /// NMEA fixes not used because NAV-PVT gives the same solution.
  std::size_t nmea_duplicates() const { return nmea_duplicates_; }

 private:
  void collect(ReceiverData& d, std::size_t& used);
  NmeaDecoder nmea_;
  UbxDecoder ubx_;
  ReceiverData nmea_out_, ubx_out_;
  std::size_t nmea_used_ = 0, ubx_used_ = 0;
  ReceiverScanner scanner_;
  double t0_gps_s_;
  bool nmea_open_ = false;
  bool ubx_fix_seen_ = false;
  std::size_t nmea_duplicates_ = 0, fixes_ = 0;
  std::vector<GnssFix> ready_;
};

}  // namespace dkf::io
