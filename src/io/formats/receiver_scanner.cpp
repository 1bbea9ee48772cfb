#include "io/formats/receiver_scanner.hpp"

#include <fmt/format.h>

#include <fstream>
#include <optional>
#include <utility>

#include "common/error.hpp"

namespace dkf::io {

namespace {

constexpr unsigned char kSync1 = 0xB5;
constexpr unsigned char kSync2 = 0x62;
constexpr std::size_t kUbxOverhead = 8;  // sync (2), class, id, length (2), checksum (2)

unsigned char byte_at(const std::string& b, std::size_t i) {
  return static_cast<unsigned char>(b[i]);
}

bool address_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
}
bool printable(char c) {
  return c >= 0x20 && c <= 0x7E;
}
int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

// What starts at p of a complete buffer: the length of a valid UBX frame or NMEA sentence, or 0.
std::size_t valid_length(const std::string& b, std::size_t p) {
  const std::size_t n = b.size();
  if (p + 1 < n && byte_at(b, p) == kSync1 && byte_at(b, p + 1) == kSync2) {
    if (p + 6 > n) return 0;
    const std::size_t len = byte_at(b, p + 4) | (std::size_t{byte_at(b, p + 5)} << 8);
    if (p + kUbxOverhead + len > n) return 0;
    const std::uint16_t ck = ubx_checksum(std::string_view(b).substr(p + 2, 4 + len));
    const std::size_t c = p + 6 + len;
    return byte_at(b, c) == (ck >> 8) && byte_at(b, c + 1) == (ck & 0xff) ? kUbxOverhead + len : 0;
  }
  if (p < n && b[p] == '$') {
    std::size_t i = p + 1;
    while (i < n && i - p < ReceiverScanner::kMaxNmeaLength && b[i] != '*' && printable(b[i]) &&
           b[i] != '$')
      ++i;
    if (i + 2 >= n || b[i] != '*') return 0;
    const int h = hex_value(b[i + 1]), l = hex_value(b[i + 2]);
    if (h < 0 || l < 0) return 0;
    return nmea_checksum(std::string_view(b).substr(p + 1, i - p - 1)) == h * 16 + l ? i + 3 - p
                                                                                     : 0;
  }
  return 0;
}

}  // namespace

std::uint16_t ubx_checksum(std::string_view bytes) {
  // 8-bit Fletcher (RFC 1145), as the u-blox interface description defines it: both sums mod 256.
  unsigned a = 0, b = 0;
  for (const char c : bytes) {
    a = (a + static_cast<unsigned char>(c)) & 0xffu;
    b = (b + a) & 0xffu;
  }
  return static_cast<std::uint16_t>((a << 8) | b);
}

std::uint8_t nmea_checksum(std::string_view body) {
  unsigned x = 0;
  for (const char c : body) x ^= static_cast<unsigned char>(c);
  return static_cast<std::uint8_t>(x);
}

ReceiverScanner::ReceiverScanner(UbxHandler on_ubx, NmeaHandler on_nmea)
    : on_ubx_(std::move(on_ubx)), on_nmea_(std::move(on_nmea)) {}

void ReceiverScanner::feed(std::string_view bytes) {
  report_.bytes += bytes.size();
  buf_.append(bytes);
  while (pos_ < buf_.size())
    if (step(false) == Step::kNeedMore) break;
  buf_.erase(0, pos_);
  consumed_ += pos_;
  pos_ = 0;
}

void ReceiverScanner::finish() {
  while (pos_ < buf_.size()) step(true);
  consumed_ += buf_.size();
  buf_.clear();
  pos_ = 0;
}

ReceiverScanner::Step ReceiverScanner::step(bool at_end) {
  const unsigned char c = byte_at(buf_, pos_);
  if (c == kSync1) return ubx_step(at_end);
  if (c == '$') return nmea_step(at_end);
  ++report_.garbage_bytes;
  ++pos_;
  return Step::kDone;
}

ReceiverScanner::Step ReceiverScanner::ubx_step(bool at_end) {
  const std::size_t n = buf_.size();
  auto garbage = [&](std::size_t k) {
    report_.garbage_bytes += k;
    pos_ += k;
    return Step::kDone;
  };
  if (pos_ + 1 >= n) return at_end ? garbage(1) : Step::kNeedMore;
  if (byte_at(buf_, pos_ + 1) != kSync2) return garbage(1);
  if (pos_ + 6 > n) {
    if (!at_end) return Step::kNeedMore;
    ++report_.truncated_at_end;
    return garbage(n - pos_);
  }
  const std::size_t len = byte_at(buf_, pos_ + 4) | (std::size_t{byte_at(buf_, pos_ + 5)} << 8);
  const std::size_t total = kUbxOverhead + len;
  if (pos_ + total > n) {
    if (!at_end) return Step::kNeedMore;
    // A frame cut short by the end, or a false sync in garbage: the bytes after the sync are
    // scanned on, since whole messages may follow inside the claimed length.
    ++report_.truncated_at_end;
    return garbage(2);
  }
  const std::string_view body = std::string_view(buf_).substr(pos_ + 2, 4 + len);
  const std::uint16_t ck = ubx_checksum(body);
  const std::size_t c = pos_ + 6 + len;
  if (byte_at(buf_, c) == (ck >> 8) && byte_at(buf_, c + 1) == (ck & 0xff)) {
    ++report_.ubx_frames;
    const std::size_t offset = consumed_ + pos_;
    pos_ += total;
    on_ubx_(static_cast<std::uint8_t>(body[0]), static_cast<std::uint8_t>(body[1]),
            body.substr(4, len), offset);
    return Step::kDone;
  }
  // The checksum failed. With a valid message (or the end) right after the claimed length, the
  // length was right and the frame is skipped whole; otherwise the frame was cut short (or the
  // sync was false) and what follows the sync is scanned on, so that nothing valid is lost.
  const std::size_t after = pos_ + total;
  const std::optional<bool> next = message_at(after, at_end);
  if (!next) return Step::kNeedMore;
  ++report_.ubx_bad_checksum;
  return *next ? garbage(total) : garbage(2);
}

std::optional<bool> ReceiverScanner::message_at(std::size_t p, bool at_end) const {
  const std::size_t n = buf_.size();
  if (p >= n) return at_end ? std::optional<bool>(true) : std::nullopt;
  const unsigned char c = byte_at(buf_, p);
  if (c != kSync1 && c != '$') return false;
  if (valid_length(buf_, p) > 0) return true;
  if (at_end) return false;
  if (c == kSync1) {
    if (p + 6 > n) return std::nullopt;
    const std::size_t len = byte_at(buf_, p + 4) | (std::size_t{byte_at(buf_, p + 5)} << 8);
    return p + kUbxOverhead + len > n ? std::nullopt : std::optional<bool>(false);
  }
  // An NMEA sentence not yet ended within the buffer may still be valid.
  const std::size_t star = buf_.find('*', p);
  const bool ended = (star != std::string::npos && star + 2 < n) || n - p >= kMaxNmeaLength + 3;
  return ended ? std::optional<bool>(false) : std::nullopt;
}

ReceiverScanner::Step ReceiverScanner::nmea_step(bool at_end) {
  const std::size_t n = buf_.size();
  std::size_t i = pos_ + 1;
  // The address field: talker and sentence type (GPGGA, GNRMC) or a proprietary one (PUBX).
  while (i < n && address_char(buf_[i]) && i - pos_ <= 7) ++i;
  if (i >= n && !at_end) return Step::kNeedMore;
  const std::size_t address_len = i - pos_ - 1;
  if (i >= n || address_len < 2 || address_len > 6 || (buf_[i] != ',' && buf_[i] != '*')) {
    ++report_.garbage_bytes;
    ++pos_;
    return Step::kDone;
  }
  while (i < n && i - pos_ < kMaxNmeaLength && buf_[i] != '*' && printable(buf_[i]) &&
         buf_[i] != '$')
    ++i;
  if (i >= n) {
    if (!at_end) return Step::kNeedMore;
    ++report_.nmea_malformed;
    pos_ = n;
    return Step::kDone;
  }
  if (buf_[i] != '*') {  // cut short, a control byte, or longer than any sentence
    ++report_.nmea_malformed;
    pos_ = i;
    return Step::kDone;
  }
  if (i + 2 >= n && !at_end) return Step::kNeedMore;
  if (i + 2 >= n || hex_value(buf_[i + 1]) < 0 || hex_value(buf_[i + 2]) < 0) {
    ++report_.nmea_malformed;
    pos_ = i + 1;
    return Step::kDone;
  }
  std::size_t end = i + 3;
  if (end < n && buf_[end] == '\r') ++end;
  if (end >= n && !at_end) return Step::kNeedMore;  // the LF may follow in the next chunk
  if (end < n && buf_[end] == '\n') ++end;
  const std::string_view body = std::string_view(buf_).substr(pos_ + 1, i - pos_ - 1);
  const int sum = hex_value(buf_[i + 1]) * 16 + hex_value(buf_[i + 2]);
  const std::size_t offset = consumed_ + pos_;
  pos_ = end;
  if (nmea_checksum(body) != sum) {
    ++report_.nmea_bad_checksum;
    return Step::kDone;
  }
  ++report_.nmea_sentences;
  on_nmea_(body, offset);
  return Step::kDone;
}

void scan_file(const std::filesystem::path& file, ReceiverScanner& scanner) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the file", file.string()));
  std::string block(std::size_t{1} << 16, '\0');
  while (in) {
    in.read(block.data(), static_cast<std::streamsize>(block.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    if (got > 0) scanner.feed(std::string_view(block).substr(0, got));
  }
  if (in.bad()) throw InputError(fmt::format("{}: read error", file.string()));
  scanner.finish();
}

}  // namespace dkf::io
