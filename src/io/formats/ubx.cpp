#include "io/formats/ubx.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <cstring>

#include "common/error.hpp"
#include "common/gps_time.hpp"
#include "common/units.hpp"
#include "io/formats/gps_time.hpp"
#include "io/formats/nmea.hpp"

namespace dkf::io {

namespace {

constexpr long kMsPerWeek = 604800000;

std::uint32_t u32(std::string_view p, std::size_t o) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(p[o + i]);
  return v;
}
std::int32_t i32(std::string_view p, std::size_t o) {
  const std::uint32_t u = u32(p, o);
  std::int32_t v;
  std::memcpy(&v, &u, 4);
  return v;
}
unsigned u16(std::string_view p, std::size_t o) {
  return static_cast<unsigned char>(p[o]) |
         (static_cast<unsigned>(static_cast<unsigned char>(p[o + 1])) << 8);
}
unsigned u8(std::string_view p, std::size_t o) {
  return static_cast<unsigned char>(p[o]);
}

}  // namespace

std::string ubx_message_name(std::uint8_t cls, std::uint8_t id) {
  struct Known {
    std::uint8_t cls, id;
    const char* name;
  };
  // Those a u-blox RTK log usually holds (same interface description).
  static constexpr Known kKnown[] = {{0x01, 0x07, "NAV-PVT"},      {0x01, 0x03, "NAV-STATUS"},
                                     {0x01, 0x35, "NAV-SAT"},      {0x01, 0x3C, "NAV-RELPOSNED"},
                                     {0x01, 0x14, "NAV-HPPOSLLH"}, {0x02, 0x15, "RXM-RAWX"},
                                     {0x02, 0x13, "RXM-SFRBX"},    {0x0A, 0x04, "MON-VER"},
                                     {0x05, 0x01, "ACK-ACK"},      {0x05, 0x00, "ACK-NAK"}};
  for (const Known& k : kKnown)
    if (k.cls == cls && k.id == id) return k.name;
  return fmt::format("UBX-{:02X}-{:02X}", cls, id);
}

void UbxDecoder::sentence(std::string_view body, ReceiverData& out) {
  ++out.report.messages[nmea_sentence_type(body)];
}

void UbxDecoder::frame(std::uint8_t cls, std::uint8_t id, std::string_view p, std::size_t offset,
                       ReceiverData& out) {
  ReceiverReport& rep = out.report;
  ++rep.messages[ubx_message_name(cls, id)];
  if (cls != 0x01 || id != 0x07) return;
  ++rep.epochs;
  // u-blox 6 (protocol 12 and older) wrote an 84-byte NAV-PVT: not this layout.
  if (p.size() != kNavPvtLength) {
    ++rep.bad_fields;
    return;
  }
  const long itow_ms = static_cast<long>(u32(p, 0));
  if (itow_ms >= kMsPerWeek) {
    ++rep.bad_fields;
    return;
  }
  // The week: from the UTC date when the receiver says it is valid (rounded: the leap seconds
  // and nano only move the UTC time by seconds, the week is 604800 s), else carried on from the
  // last known week across iTOW's roll-over.
  const unsigned valid = u8(p, 11);
  const CivilDate date{static_cast<int>(u16(p, 4)), static_cast<int>(u8(p, 6)),
                       static_cast<int>(u8(p, 7))};
  const unsigned hour = u8(p, 8), minute = u8(p, 9), sec = u8(p, 10);
  long week = -1;
  if ((valid & 0x3u) == 0x3u && valid_date(date) && hour < 24 && minute < 60 && sec <= 60) {
    const auto t_utc =
        gps_seconds_from_utc(date, hour * 3600.0 + minute * 60.0 + sec + i32(p, 16) * 1e-9);
    if (t_utc) week = std::lround((*t_utc - itow_ms * 1e-3) / kGpsSecondsPerWeek);
  }
  if (week < 0) {
    if (week_ < 0 && opt_.gps_week >= 0) week_ = opt_.gps_week, last_itow_ms_ = itow_ms;
    if (week_ >= 0) week = week_ + (itow_ms < last_itow_ms_ - kMsPerWeek / 2 ? 1 : 0);
  }
  if (week >= 0) week_ = week, last_itow_ms_ = itow_ms;
  const unsigned fix_type = u8(p, 20), flags = u8(p, 21);
  if ((flags & 0x1u) == 0 || (fix_type != 3 && fix_type != 4)) {
    ++rep.no_fix;
    return;
  }
  if (week < 0) {
    ++rep.no_time;
    return;
  }
  const double lat_deg = i32(p, 28) * 1e-7, lon_deg = i32(p, 24) * 1e-7;
  const double h_m = i32(p, 32) * 1e-3;
  if (std::abs(lat_deg) > 90.0 || std::abs(lon_deg) > 180.0 || std::abs(h_m) > 1e5) {
    ++rep.bad_fields;
    return;
  }
  const unsigned carr = (flags >> 6) & 0x3u;
  const int q = carr == 2 ? 1 : carr == 1 ? 2 : (flags & 0x2u) ? 4 : 5;
  ++rep.count_by_quality[q];
  GnssFix fix;
  fix.t_s = static_cast<double>(week) * kGpsSecondsPerWeek + itow_ms * 1e-3;
  if (!out.fixes.empty() && !(fix.t_s > out.fixes.back().t_s)) {
    ++rep.not_after_previous;
    return;
  }
  if (!opt_.weights.keep[q]) {
    ++rep.dropped_by_quality;
    return;
  }
  fix.lat_rad = lat_deg * units::kDegToRad;
  fix.lon_rad = lon_deg * units::kDegToRad;
  fix.h_m = h_m;
  fix.quality = q;
  const double factor = opt_.weights.quality_factor[q];
  // hAcc is the horizontal (2D) accuracy: sqrt(sigma_n^2 + sigma_e^2), split evenly.
  const double h_acc = u32(p, 40) * 1e-3, v_acc = u32(p, 44) * 1e-3;
  fix.sigma_ned_m = Eigen::Vector3d(h_acc / std::sqrt(2.0), h_acc / std::sqrt(2.0), v_acc)
                        .cwiseMax(opt_.weights.floor_m) *
                    factor;
  if (opt_.velocity) {
    fix.v_n = Eigen::Vector3d(i32(p, 48), i32(p, 52), i32(p, 56)) * 1e-3;
    // sAcc is the 3D speed accuracy: split evenly over the three axes.
    const double s_acc = u32(p, 68) * 1e-3;
    fix.sigma_v_mps =
        Eigen::Vector3d::Constant(s_acc / std::sqrt(3.0)).cwiseMax(opt_.weights.floor_v_mps) *
        factor;
  }
  out.fixes.push_back(fix);
  out.info.push_back({q, static_cast<int>(u8(p, 23)), offset});
}

ReceiverData read_ubx(const std::filesystem::path& file, const UbxOptions& opt) {
  ReceiverData out;
  UbxDecoder dec(opt);
  ReceiverScanner scanner([&](std::uint8_t cls, std::uint8_t id, std::string_view payload,
                              std::size_t offset) { dec.frame(cls, id, payload, offset, out); },
                          [&](std::string_view body, std::size_t) { dec.sentence(body, out); });
  scan_file(file, scanner);
  out.report.scan = scanner.report();
  out.report.fixes = out.fixes.size();
  if (out.fixes.empty())
    throw InputError(fmt::format("{}: no usable UBX-NAV-PVT fix ({})", file.string(),
                                 describe_receiver_report(out.report, "read")));
  return out;
}

}  // namespace dkf::io
