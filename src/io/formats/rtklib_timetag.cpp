#include "io/formats/rtklib_timetag.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstring>

#include "common/error.hpp"
#include "io/common/text_reader.hpp"

namespace dkf::io {

namespace {

constexpr std::size_t kHeaderBytes = 60;
constexpr std::size_t kPreambleBytes = kHeaderBytes + 4 + 4 + 8;
constexpr std::size_t kPairBytes = 8;

// Explicit little-endian decoding: independent of the host's byte order and alignment.
std::uint32_t u32_le(const std::string& b, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b[at + i]);
  return v;
}

double f64_le(const std::string& b, std::size_t at) {
  std::uint64_t bits = 0;
  for (int i = 7; i >= 0; --i) bits = (bits << 8) | static_cast<unsigned char>(b[at + i]);
  double v = 0.0;
  static_assert(sizeof(v) == sizeof(bits));
  std::memcpy(&v, &bits, sizeof(v));  // IEEE-754 binary64 bit pattern to double
  return v;
}

[[noreturn]] void fail_at_byte(const std::string& name, std::size_t offset, std::string_view msg) {
  throw InputError(fmt::format("{}: byte {}: {}", name, offset, msg));
}

}  // namespace

RtklibTimeTag parse_rtklib_timetag(const std::string& bytes, const std::string& name) {
  if (bytes.empty()) throw InputError(fmt::format("{}: empty file (no time-tag header)", name));
  const std::string_view magic = "TIMETAG RTKLIB";
  if (bytes.compare(0, magic.size(), magic) != 0)
    fail_at_byte(name, 0,
                 "not an RTKLIB time-tag file (header does not start with 'TIMETAG RTKLIB')");
  if (bytes.size() < kPreambleBytes)
    fail_at_byte(name, bytes.size(),
                 fmt::format("truncated: the header and start time take {} bytes, the file has {}",
                             kPreambleBytes, bytes.size()));
  RtklibTimeTag tag;
  const std::size_t nul = bytes.find('\0');
  tag.header_text = bytes.substr(0, std::min(nul, kHeaderBytes));
  tag.tick_f = u32_le(bytes, kHeaderBytes);
  tag.start_time_s = u32_le(bytes, kHeaderBytes + 4);
  tag.start_frac_s = f64_le(bytes, kHeaderBytes + 8);
  if (!(tag.start_frac_s >= 0.0 && tag.start_frac_s < 1.0))
    fail_at_byte(name, kHeaderBytes + 8,
                 fmt::format("fraction of the start second {} is not in [0, 1)", tag.start_frac_s));
  const std::size_t body = bytes.size() - kPreambleBytes;
  if (body % kPairBytes != 0)
    fail_at_byte(name, kPreambleBytes + body / kPairBytes * kPairBytes,
                 fmt::format("truncated: {} bytes left after the last whole (tick, file_pos) pair",
                             body % kPairBytes));
  const std::size_t n = body / kPairBytes;
  if (n == 0) fail_at_byte(name, kPreambleBytes, "no (tick, file_pos) pairs after the header");
  tag.pairs.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t at = kPreambleBytes + k * kPairBytes;
    const TimeTagPair p{u32_le(bytes, at), u32_le(bytes, at + 4)};
    if (!tag.pairs.empty()) {
      if (p.tick_ms < tag.pairs.back().tick_ms)
        fail_at_byte(name, at,
                     fmt::format("pair {}: tick {} ms goes back from the previous {} ms", k,
                                 p.tick_ms, tag.pairs.back().tick_ms));
      if (p.file_pos < tag.pairs.back().file_pos)
        fail_at_byte(name, at + 4,
                     fmt::format("pair {}: file position {} goes back from the previous {}", k,
                                 p.file_pos, tag.pairs.back().file_pos));
    }
    tag.pairs.push_back(p);
  }
  return tag;
}

RtklibTimeTag read_rtklib_timetag(const std::filesystem::path& file) {
  return parse_rtklib_timetag(read_file(file), file.string());
}

}  // namespace dkf::io
