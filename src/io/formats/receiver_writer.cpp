#include "io/formats/receiver_writer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>

#include "common/error.hpp"
#include "common/gps_time.hpp"
#include "common/units.hpp"
#include "io/formats/gps_time.hpp"
#include "io/formats/receiver_scanner.hpp"

namespace dkf::io {

namespace {

// UTC of a GPS time: the date and the seconds of the UTC day.
struct Utc {
  CivilDate date;
  double second_of_day = 0.0;
};

Utc utc_of(double t_gps_s) {
  // The leap seconds of the UTC date, found from the GPS date (they differ only in the seconds
  // after a UTC midnight, which the second pass settles).
  double t = t_gps_s -
             gps_minus_utc_s(date_from_gps_days(static_cast<long>(std::floor(t_gps_s / 86400.0))));
  t = t_gps_s - gps_minus_utc_s(date_from_gps_days(static_cast<long>(std::floor(t / 86400.0))));
  const long days = static_cast<long>(std::floor(t / 86400.0));
  return {date_from_gps_days(days), t - days * 86400.0};
}

std::string sentence(const std::string& body) {
  return fmt::format("${}*{:02X}\r\n", body, nmea_checksum(body));
}

std::string hhmmss(double second_of_day) {
  // Rounded to the ms first so that 59.9996 s does not print as 60.000.
  const long ms = std::lround(second_of_day * 1000.0);
  return fmt::format("{:02d}{:02d}{:02d}.{:03d}", ms / 3600000, ms / 60000 % 60, ms / 1000 % 60,
                     ms % 1000);
}

std::string angle(double deg, int degree_digits) {
  const double a = std::abs(deg);
  double d = std::floor(a);
  double min = (a - d) * 60.0;
  if (std::round(min * 1e7) >= 60.0 * 1e7) d += 1.0, min = 0.0;
  return fmt::format("{:0{}d}{:011.8f}", static_cast<int>(d), degree_digits, min);
}

int gga_quality(int q) {
  switch (q) {
    case 1:
      return 4;
    case 2:
      return 5;
    case 3:
    case 4:
      return 2;
    default:
      return 1;
  }
}

void put32(std::string& p, std::size_t o, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[o + i] = static_cast<char>((v >> (8 * i)) & 0xffu);
}
void put_i32(std::string& p, std::size_t o, double v) {
  put32(p, o, static_cast<std::uint32_t>(static_cast<std::int32_t>(std::lround(v))));
}

std::string random_bytes(std::mt19937_64& rng, std::size_t n, bool no_sync) {
  std::string s(n, '\0');
  std::uniform_int_distribution<int> byte(0, 255);
  for (auto& c : s) {
    int b = byte(rng);
    while (no_sync && (b == 0xB5 || b == '$')) b = byte(rng);
    c = static_cast<char>(b);
  }
  return s;
}

}  // namespace

std::vector<std::string> nmea_epoch_sentences(const GnssFix& f) {
  const Utc u = utc_of(f.t_s);
  const std::string time = hhmmss(u.second_of_day);
  const double lat = f.lat_rad * units::kRadToDeg, lon = f.lon_rad * units::kRadToDeg;
  const std::string pos = fmt::format("{},{},{},{}", angle(lat, 2), lat < 0 ? 'S' : 'N',
                                      angle(lon, 3), lon < 0 ? 'W' : 'E');
  const std::string date =
      fmt::format("{:02d}{:02d}{:02d}", u.date.day, u.date.month, u.date.year % 100);
  std::vector<std::string> out;
  out.push_back(sentence(fmt::format("GNGGA,{},{},{},12,1.0,{:.4f},M,0.000,M,,", time, pos,
                                     gga_quality(f.quality), f.h_m)));
  std::string speed_course = ",";
  double speed_mps = 0.0, course_deg = 0.0;
  if (f.has_velocity()) {
    speed_mps = std::hypot(f.v_n.x(), f.v_n.y());
    course_deg = std::atan2(f.v_n.y(), f.v_n.x()) * units::kRadToDeg;
    if (course_deg < 0.0) course_deg += 360.0;
    speed_course = fmt::format("{:.4f},{:.3f}", speed_mps / units::kKnotToMps, course_deg);
  }
  out.push_back(sentence(fmt::format("GNRMC,{},A,{},{},{},,,A,V", time, pos, speed_course, date)));
  if (f.has_velocity())
    out.push_back(sentence(fmt::format("GNVTG,{:.3f},T,,M,{:.4f},N,{:.4f},K,A", course_deg,
                                       speed_mps / units::kKnotToMps, speed_mps * 3.6)));
  out.push_back(sentence(fmt::format("GNGST,{},{:.4f},,,,{:.4f},{:.4f},{:.4f}", time,
                                     f.sigma_ned_m.head<2>().norm(), f.sigma_ned_m.x(),
                                     f.sigma_ned_m.y(), f.sigma_ned_m.z())));
  return out;
}

std::string ubx_frame(std::uint8_t cls, std::uint8_t id, const std::string& payload) {
  std::string body;
  body += static_cast<char>(cls);
  body += static_cast<char>(id);
  body += static_cast<char>(payload.size() & 0xffu);
  body += static_cast<char>((payload.size() >> 8) & 0xffu);
  body += payload;
  const std::uint16_t ck = ubx_checksum(body);
  return std::string("\xB5\x62", 2) + body + static_cast<char>(ck >> 8) +
         static_cast<char>(ck & 0xffu);
}

std::string ubx_nav_pvt_frame(const GnssFix& f) {
  // Offsets: ubx.hpp (u-blox ZED-F9P Interface Description, UBX-NAV-PVT).
  std::string p(92, '\0');
  const double week = std::floor(f.t_s / kGpsSecondsPerWeek);
  put32(p, 0,
        static_cast<std::uint32_t>(std::lround((f.t_s - week * kGpsSecondsPerWeek) * 1000.0)));
  const Utc u = utc_of(f.t_s);
  const double sec_floor = std::floor(u.second_of_day);
  const long sod = static_cast<long>(sec_floor);
  p[4] = static_cast<char>(u.date.year & 0xff);
  p[5] = static_cast<char>(u.date.year >> 8);
  p[6] = static_cast<char>(u.date.month);
  p[7] = static_cast<char>(u.date.day);
  p[8] = static_cast<char>(sod / 3600);
  p[9] = static_cast<char>(sod / 60 % 60);
  p[10] = static_cast<char>(sod % 60);
  p[11] = 0x07;      // validDate, validTime, fullyResolved
  put32(p, 12, 20);  // tAcc [ns]
  put_i32(p, 16, (u.second_of_day - sec_floor) * 1e9);
  p[20] = 3;  // 3D
  const unsigned carr = f.quality == 1 ? 2u : f.quality == 2 ? 1u : 0u;
  const bool diff = f.quality >= 1 && f.quality <= 4;
  p[21] = static_cast<char>(0x01u | (diff ? 0x02u : 0u) | (carr << 6));
  p[23] = 12;
  put_i32(p, 24, f.lon_rad * units::kRadToDeg * 1e7);
  put_i32(p, 28, f.lat_rad * units::kRadToDeg * 1e7);
  put_i32(p, 32, f.h_m * 1e3);
  put_i32(p, 36, f.h_m * 1e3);  // hMSL: no geoid model
  put32(p, 40, static_cast<std::uint32_t>(std::lround(f.sigma_ned_m.head<2>().norm() * 1e3)));
  put32(p, 44, static_cast<std::uint32_t>(std::lround(f.sigma_ned_m.z() * 1e3)));
  if (f.has_velocity()) {
    put_i32(p, 48, f.v_n.x() * 1e3);
    put_i32(p, 52, f.v_n.y() * 1e3);
    put_i32(p, 56, f.v_n.z() * 1e3);
    put_i32(p, 60, std::hypot(f.v_n.x(), f.v_n.y()) * 1e3);
    put_i32(p, 64, std::atan2(f.v_n.y(), f.v_n.x()) * units::kRadToDeg * 1e5);
    put32(p, 68, static_cast<std::uint32_t>(std::lround(f.sigma_v_mps.norm() * 1e3)));
  }
  p[76] = 100;  // pDOP 1.00
  return ubx_frame(0x01, 0x07, p);
}

ReceiverWriteReport write_receiver_log(const std::filesystem::path& file,
                                       const std::vector<GnssFix>& fixes, ReceiverFormat format,
                                       const ReceiverFaults& faults) {
  const std::size_t n = fixes.size();
  const std::size_t damaged = faults.bad_checksum + faults.truncated;
  // Each damaged epoch needs a clean one after it; garbage needs a clean epoch before it.
  if (n < 2 || 2 * damaged + faults.garbage + 2 > n)
    throw InputError(
        fmt::format("{}: {} epochs are too few for {} damaged messages and {} garbage "
                    "runs (each needs epochs of its own)",
                    file.string(), n, damaged, faults.garbage));
  std::mt19937_64 rng(faults.seed);
  // kind per epoch: 0 clean, 1 bad checksum, 2 truncated; garbage / foreign before an epoch.
  std::vector<int> kind(n, 0);
  std::vector<bool> garbage_before(n, false);
  std::vector<std::size_t> foreign_before(n, 0);
  std::uniform_int_distribution<std::size_t> pick(1, n - 2);
  auto place = [&](int k) {
    for (int tries = 0; tries < 100000; ++tries) {
      const std::size_t i = pick(rng);
      if (kind[i] != 0 || kind[i - 1] != 0 || kind[i + 1] != 0 || garbage_before[i] ||
          garbage_before[i + 1])
        continue;
      kind[i] = k;
      return;
    }
    throw InputError(fmt::format("{}: could not place the faults apart", file.string()));
  };
  for (std::size_t k = 0; k < faults.bad_checksum; ++k) place(1);
  for (std::size_t k = 0; k < faults.truncated; ++k) place(2);
  for (std::size_t k = 0; k < faults.garbage; ++k) {
    for (int tries = 0;; ++tries) {
      if (tries > 100000)
        throw InputError(fmt::format("{}: could not place the garbage", file.string()));
      const std::size_t i = pick(rng);
      if (garbage_before[i] || kind[i - 1] != 0) continue;
      garbage_before[i] = true;
      break;
    }
  }
  for (std::size_t k = 0; k < faults.foreign; ++k) {
    // Not right after a cut-short UBX frame: the frame's claimed end could then fall exactly on
    // the next NAV-PVT and the reader would skip the foreign message with it.
    std::size_t i = pick(rng);
    if (kind[i - 1] == 2) --i;
    ++foreign_before[i];
  }

  ReceiverWriteReport rep;
  rep.epochs = n;
  std::string out;
  std::uniform_int_distribution<int> run_length(1, 32);
  for (std::size_t i = 0; i < n; ++i) {
    if (garbage_before[i]) {
      const std::string g = random_bytes(rng, static_cast<std::size_t>(run_length(rng)), true);
      out += g;
      ++rep.garbage_runs;
      rep.expected_garbage_bytes += g.size();
    }
    for (std::size_t k = 0; k < foreign_before[i]; ++k) {
      // A receiver's other output: raw-data frames and text sentences, both kinds in either log.
      if ((k + i) % 2 == 0) {
        out += ubx_frame(0x02, 0x13, random_bytes(rng, 24, false));  // RXM-SFRBX-like
        ++rep.foreign_ubx;
      } else {
        out += sentence(format == ReceiverFormat::kUbx ? "GNTXT,01,01,02,dkf foreign"
                                                       : "GPGSV,1,1,01,01,40,083,46");
        ++rep.foreign_nmea;
      }
    }
    std::vector<std::string> msgs = format == ReceiverFormat::kNmea
                                        ? nmea_epoch_sentences(fixes[i])
                                        : std::vector<std::string>{ubx_nav_pvt_frame(fixes[i])};
    if (kind[i] != 0) {
      std::uniform_int_distribution<std::size_t> which(0, msgs.size() - 1);
      const std::size_t m = which(rng);
      std::string& s = msgs[m];
      if (m == 0) ++rep.position_lost;
      if (kind[i] == 1) {
        ++rep.bad_checksum;
        if (format == ReceiverFormat::kUbx) {
          s[s.size() - 2] = static_cast<char>(s[s.size() - 2] ^ (1 + (rng() % 255)));
          rep.expected_garbage_bytes += s.size();  // skipped whole: a valid message follows
        } else {
          char& digit = s[s.size() - 3];  // "*hh\r\n": the second hex digit
          digit = digit == '0' ? '1' : '0';
        }
      } else {
        ++rep.truncated;
        if (format == ReceiverFormat::kUbx) {
          // Cut after the header; the part after the sync is scanned as garbage, so it is cut
          // where it holds no sync byte (else the reader would find a second, false frame there).
          std::uniform_int_distribution<std::size_t> cut(8, s.size() - 1);
          std::size_t k = cut(rng);
          while (k > 8 &&
                 s.substr(2, k - 2).find_first_of(std::string("\xB5$", 2)) != std::string::npos)
            --k;
          s.resize(k);
          rep.expected_garbage_bytes += k;  // the sync is skipped as garbage too
        } else {
          // Cut before the '*': the sentence ends without its checksum.
          const std::size_t star = s.find('*');
          std::uniform_int_distribution<std::size_t> cut(7, star - 1);
          s.resize(cut(rng));
        }
      }
    }
    for (const auto& s : msgs) out += s;
  }
  std::ofstream f(file, std::ios::binary | std::ios::trunc);
  if (!f) throw InputError(fmt::format("{}: cannot write the file", file.string()));
  f.write(out.data(), static_cast<std::streamsize>(out.size()));
  if (!f) throw InputError(fmt::format("{}: write failed", file.string()));
  rep.bytes = out.size();
  return rep;
}

}  // namespace dkf::io
