#pragma once
// Splits a GNSS receiver's byte stream into UBX frames and NMEA 0183 sentences, as a u-blox
// receiver's port or log interleaves them, and counts what is neither. Bytes arrive in chunks of
// any size (feed), so a file is read a block at a time and a serial port can be scanned as it
// comes.
//
// UBX framing (u-blox ZED-F9P Interface Description UBX-18010854, section "UBX frame structure"):
// sync 0xB5 0x62, class, id, a little-endian 16-bit payload length, the payload, then CK_A CK_B,
// the 8-bit Fletcher checksum over class, id, length and payload.
// NMEA framing (NMEA 0183): '$', an address field (two-letter talker + three-letter sentence
// type), comma-separated fields, '*', two hex digits (the XOR of every character between '$' and
// '*'), CR LF. dkf requires the checksum (it is mandatory in NMEA 0183 since version 2.0).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace dkf::io {

/// What the scanner found, in bytes and messages.
struct ScanReport {
  std::size_t ubx_frames = 0;         ///< UBX frames with a correct checksum
  std::size_t nmea_sentences = 0;     ///< NMEA sentences with a correct checksum
  std::size_t ubx_bad_checksum = 0;   ///< UBX frames whose checksum failed (incl. cut-short ones)
  std::size_t nmea_bad_checksum = 0;  ///< complete NMEA sentences whose checksum failed
  /// NMEA sentences that start with '$' and an address but end before "*hh" (cut short, a control
  /// byte, too long: 200 characters at most).
  std::size_t nmea_malformed = 0;
  std::size_t truncated_at_end = 0;  ///< a UBX frame cut short by the end of the stream
  std::size_t garbage_bytes = 0;     ///< bytes outside any message (a failed frame's bytes too)
  std::size_t bytes = 0;             ///< all bytes fed
};

/// The 8-bit Fletcher checksum of the UBX protocol over `bytes` (class .. payload): CK_A, CK_B.
std::uint16_t ubx_checksum(std::string_view bytes);
/// The NMEA checksum: XOR of the characters between '$' and '*'.
std::uint8_t nmea_checksum(std::string_view body);

class ReceiverScanner {
 public:
  /// A UBX frame: class, id, payload; offset = byte offset of its sync in the stream.
  using UbxHandler = std::function<void(std::uint8_t cls, std::uint8_t id, std::string_view payload,
                                        std::size_t offset)>;
  /// An NMEA sentence's body: the characters between '$' and '*' (address and fields).
  using NmeaHandler = std::function<void(std::string_view body, std::size_t offset)>;

  ReceiverScanner(UbxHandler on_ubx, NmeaHandler on_nmea);

  void feed(std::string_view bytes);
  /// The end of the stream: what is left is a cut-short message or garbage.
  void finish();
  const ScanReport& report() const { return report_; }

  static constexpr std::size_t kMaxNmeaLength = 200;

 private:
  enum class Step { kDone, kNeedMore };
  // Handles the message or byte at pos_; kNeedMore when the buffer ends before it can tell.
  Step step(bool at_end);
  Step ubx_step(bool at_end);
  Step nmea_step(bool at_end);
  // Whether a complete, valid message (of either kind) or the end starts at buffer offset p, or
  // nullopt when the buffer ends too soon to tell: a frame whose checksum failed is skipped whole
  // only when one follows it (else its length is not trusted).
  std::optional<bool> message_at(std::size_t p, bool at_end) const;

  UbxHandler on_ubx_;
  NmeaHandler on_nmea_;
  std::string buf_;
  std::size_t pos_ = 0;       ///< next unread byte in buf_
  std::size_t consumed_ = 0;  ///< stream offset of buf_[0]
  ScanReport report_;
};

/// Feeds the file to the scanner in blocks of 64 KiB, then finishes it; throws InputError naming
/// the file when it cannot be read.
void scan_file(const std::filesystem::path& file, ReceiverScanner& scanner);

}  // namespace dkf::io
