#pragma once
// Shared by the tests of the RTKLIB, CSV IMU, KF-GINS and data.format files readers: RTKLIB .pos
// headers, a hand-known GPS epoch, little-endian bytes of a time-tag file, the embedded drive.
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "test_util.hpp"

namespace dkf::test::formats {

inline const std::string kPosHeaderVel =
    "% program   : RTKLIB ver.demo5\n"
    "% (lat/lon/height=WGS84/ellipsoidal,Q=1:fix,2:float,3:sbas,4:dgps,5:single,6:ppp,ns=# of "
    "satellites)\n"
    "%  GPST            latitude(deg) longitude(deg) height(m) Q  ns  sdn(m) sde(m) sdu(m) "
    "sdne(m) sdeu(m) sdun(m) age(s) ratio vn(m/s) ve(m/s) vu(m/s) sdvn sdve sdvu sdvne sdveu "
    "sdvun\n";
inline const std::string kPosHeader =
    "%  GPST            latitude(deg) longitude(deg) height(m) Q  ns  sdn(m) sde(m) sdu(m) "
    "sdne(m) sdeu(m) sdun(m) age(s) ratio\n";

// A GPS epoch known by hand: 2025/07/08 19:34:18.499 GPST. Days 1980-01-06 .. 2025-07-08 = 16620.
inline constexpr double kT0 = 16620.0 * 86400.0 + 19 * 3600.0 + 34 * 60.0 + 18.499;

inline std::string le32(std::uint32_t v) {
  std::string s(4, '\0');
  for (int i = 0; i < 4; ++i) s[i] = static_cast<char>((v >> (8 * i)) & 0xff);
  return s;
}
inline std::string le64(double d) {
  std::uint64_t bits;
  std::memcpy(&bits, &d, 8);
  std::string s(8, '\0');
  for (int i = 0; i < 8; ++i) s[i] = static_cast<char>((bits >> (8 * i)) & 0xff);
  return s;
}
inline std::string tag_bytes(std::uint32_t time, double frac,
                             const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs) {
  std::string h = "TIMETAG RTKLIB demo5";
  h.resize(60, '\0');
  h += le32(1234) + le32(time) + le64(frac);
  for (const auto& [t, p] : pairs) h += le32(t) + le32(p);
  return h;
}

inline std::string real_dir() {
  return dkf::test::source_dir() + "/data/rtklibexplorer/drive_0708/";
}

}  // namespace dkf::test::formats
