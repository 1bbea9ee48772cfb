// The receiver readers: UBX NAV-PVT and NMEA 0183 (framing, epochs, time, sigmas, bad input) on
// hand-made logs and on the rtklibexplorer walk's real u-blox log.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "app/config/config.hpp"
#include "common/units.hpp"
#include "geodesy/wgs84.hpp"
#include "io/formats/gps_time.hpp"
#include "io/formats/nmea.hpp"
#include "io/formats/receiver_scanner.hpp"
#include "io/formats/receiver_writer.hpp"
#include "io/formats/rtklib_pos.hpp"
#include "io/formats/stream_receiver.hpp"
#include "io/formats/ubx.hpp"
#include "test_util.hpp"

using namespace dkf;
using dkf::test::expect_input_error;
using dkf::test::TempDir;

namespace {

std::string sentence(const std::string& body) {
  return fmt::format("${}*{:02X}\r\n", body, io::nmea_checksum(body));
}

std::string walk_dir() {
  return dkf::test::source_dir() + "/data/rtklibexplorer/walk_0827/";
}

}  // namespace

// ---------------------------------------------------------------- time
TEST(GpsTime, LeapSecondsAndCalendar) {
  // 2017-01-01 introduced the 18th leap second; the day before still had 17.
  EXPECT_EQ(io::gps_minus_utc_s({2016, 12, 31}), 17);
  EXPECT_EQ(io::gps_minus_utc_s({2017, 1, 1}), 18);
  EXPECT_EQ(io::gps_minus_utc_s({1980, 1, 6}), 0);
  EXPECT_EQ(io::days_since_gps_epoch({1980, 1, 6}), 0);
  EXPECT_EQ(io::days_since_gps_epoch({1980, 1, 13}), 7);
  // 2025/07/08 is day 16620 (counted by hand in tests/io/formats_util.hpp).
  EXPECT_EQ(io::days_since_gps_epoch({2025, 7, 8}), 16620);
  for (long d : {0L, 1L, 54L, 55L, 365L, 7000L, 16620L, 20000L})
    EXPECT_EQ(io::days_since_gps_epoch(io::date_from_gps_days(d)), d);
  EXPECT_TRUE(io::valid_date({2024, 2, 29}));
  EXPECT_FALSE(io::valid_date({2025, 2, 29}));
  EXPECT_FALSE(io::valid_date({2025, 13, 1}));
}

// ---------------------------------------------------------------- framing
TEST(ReceiverScanner, ChecksumsOfPublishedExamples) {
  // The first frame of the walk's log (an RXM-RAWX of 2320 bytes) with the checksum the
  // receiver wrote after it.
  std::ifstream in(walk_dir() + "gnss_1730.ubx", std::ios::binary);
  std::string frame(2328, '\0');
  in.read(frame.data(), 2328);
  ASSERT_EQ(frame.substr(0, 6), std::string("\xB5\x62\x02\x15\x10\x09", 6));
  const std::uint16_t ck = io::ubx_checksum(std::string_view(frame).substr(2, 2324));
  EXPECT_EQ(ck >> 8, static_cast<unsigned char>(frame[2326]));
  EXPECT_EQ(ck & 0xff, static_cast<unsigned char>(frame[2327]));
  // A sentence of the walk's log, with the checksum the receiver wrote.
  EXPECT_EQ(io::nmea_checksum("GNGLL,4005.8014957,N,10508.8299894,W,173021.75,A,D"), 0x60);
}

TEST(ReceiverScanner, CountsEveryKindOfBadInputWhateverTheChunks) {
  const std::string good =
      sentence("GPGGA,120000.00,4000.0,N,10500.0,W,1,08,1.0,1600.0,M,-21.0,M,,");
  std::string bad = good;
  bad[bad.size() - 3] = bad[bad.size() - 3] == '0' ? '1' : '0';  // checksum digit
  const std::string cut = good.substr(0, 20);                    // no "*hh"
  const std::string ubx_body("\x01\x07\x02\x00\xAA\xBB", 6);
  const std::uint16_t ck = io::ubx_checksum(ubx_body);
  const std::string frame = std::string("\xB5\x62", 2) + ubx_body + static_cast<char>(ck >> 8) +
                            static_cast<char>(ck & 0xff);
  std::string frame_bad = frame;
  frame_bad.back() ^= 0x5A;
  const std::string garbage = "xyz\x01\x02";
  const std::string log =
      garbage + good + bad + frame + cut + frame_bad + good + frame.substr(0, 7);
  for (const std::size_t chunk : {std::size_t{1}, std::size_t{3}, std::size_t{7}, log.size()}) {
    std::size_t ubx = 0, nmea = 0;
    io::ReceiverScanner s(
        [&](std::uint8_t, std::uint8_t, std::string_view p, std::size_t) { ubx += p.size() == 2; },
        [&](std::string_view, std::size_t) { ++nmea; });
    for (std::size_t i = 0; i < log.size(); i += chunk)
      s.feed(std::string_view(log).substr(i, chunk));
    s.finish();
    const io::ScanReport& r = s.report();
    SCOPED_TRACE(chunk);
    EXPECT_EQ(ubx, 1u);
    EXPECT_EQ(nmea, 2u);
    EXPECT_EQ(r.ubx_frames, 1u);
    EXPECT_EQ(r.nmea_sentences, 2u);
    EXPECT_EQ(r.nmea_bad_checksum, 1u);
    EXPECT_EQ(r.nmea_malformed, 1u);
    EXPECT_EQ(r.ubx_bad_checksum, 1u);  // followed by a valid sentence: skipped whole
    EXPECT_EQ(r.truncated_at_end, 1u);
    // The garbage, the failed frame (skipped whole) and the frame cut short at the end.
    EXPECT_EQ(r.garbage_bytes, garbage.size() + frame_bad.size() + 7u);
    EXPECT_EQ(r.bytes, log.size());
  }
}

// ---------------------------------------------------------------- NMEA
TEST(Nmea, EpochsFromGgaRmcVtgGstWithDateAndLeapSeconds) {
  TempDir d;
  const std::string log =
      sentence("GNRMC,235959.50,A,4005.80,N,10508.83,W,10.0,90.0,311224,,,R,V") +
      sentence("GNGGA,235959.50,4005.80,N,10508.83,W,4,12,0.8,1601.4,M,-21.4,M,1.0,0000") +
      sentence("GNGST,235959.50,0.1,0.02,0.01,0,0.03,0.05,0.07") +
      sentence("GNVTG,0.0,T,,M,5.0,N,9.26,K,R") +
      // Past midnight without an RMC: the next day.
      sentence("GPGGA,000000.00,4005.80,N,10508.83,W,5,12,0.5,1601.4,M,-21.4,M,1.0,0000") +
      sentence("GPGGA,000000.25,4005.80,N,10508.83,W,0,00,,,M,,M,,") +  // no fix
      sentence("GPGSV,1,1,01,01,40,083,46");
  const auto p = d.write("a.nmea", log);
  io::NmeaOptions opt;
  opt.velocity = io::NmeaOptions::Velocity::kHorizontal;
  const io::ReceiverData r = io::read_nmea(p, opt);
  ASSERT_EQ(r.fixes.size(), 2u);
  // 2024-12-31 23:59:59.5 UTC + 18 s.
  const double t0 = io::days_since_gps_epoch({2024, 12, 31}) * 86400.0 + 86399.5 + 18.0;
  EXPECT_DOUBLE_EQ(r.fixes[0].t_s, t0);
  EXPECT_DOUBLE_EQ(r.fixes[1].t_s, t0 + 0.5);
  EXPECT_NEAR(r.fixes[0].lat_rad * units::kRadToDeg, 40.0 + 5.80 / 60.0, 1e-12);
  EXPECT_NEAR(r.fixes[0].lon_rad * units::kRadToDeg, -(105.0 + 8.83 / 60.0), 1e-12);
  EXPECT_NEAR(r.fixes[0].h_m, 1601.4 - 21.4, 1e-9);
  EXPECT_EQ(r.fixes[0].quality, 1);
  EXPECT_EQ(r.fixes[1].quality, 2);
  // GST sigmas (above the floors) with the fix's factor 1.
  EXPECT_NEAR(r.fixes[0].sigma_ned_m.x(), 0.03, 1e-12);
  EXPECT_NEAR(r.fixes[0].sigma_ned_m.y(), 0.05, 1e-12);
  EXPECT_NEAR(r.fixes[0].sigma_ned_m.z(), 0.07, 1e-12);
  // HDOP 0.5 * UERE 0.2 m, vertical twice that, float factor 3.
  EXPECT_NEAR(r.fixes[1].sigma_ned_m.x(), 0.5 * 0.2 * 3.0, 1e-12);
  EXPECT_NEAR(r.fixes[1].sigma_ned_m.z(), 0.5 * 0.2 * 2.0 * 3.0, 1e-12);
  // VTG (north, 9.26 km/h) wins over RMC (east, 10 knots): its speed in km/h has more digits.
  EXPECT_NEAR(r.fixes[0].v_n.x(), 9.26 / 3.6, 1e-9);
  EXPECT_NEAR(r.fixes[0].v_n.y(), 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(r.fixes[0].v_n.z(), 0.0);
  EXPECT_TRUE(r.fixes[0].has_velocity());
  EXPECT_FALSE(r.fixes[1].has_velocity());
  EXPECT_EQ(r.report.epochs, 3u);
  EXPECT_EQ(r.report.no_fix, 1u);
  EXPECT_EQ(r.report.messages.at("GGA"), 3u);
  EXPECT_EQ(r.report.messages.at("GSV"), 1u);
}

TEST(Nmea, UndatedEpochsAreSkippedAndCountedUnlessADateIsGiven) {
  TempDir d;
  const std::string log =
      sentence("GPGGA,120000.00,4000.0,N,10500.0,W,1,08,1.0,1600.0,M,-21.0,M,,") +
      sentence("GPGGA,120001.00,4000.0,N,10500.0,W,1,08,1.0,1600.0,M,-21.0,M,,") +
      sentence("GPRMC,120002.00,A,4000.0,N,10500.0,W,0.0,,010125,,,A") +
      sentence("GPGGA,120002.00,4000.0,N,10500.0,W,1,08,1.0,1600.0,M,-21.0,M,,");
  const auto p = d.write("b.nmea", log);
  const io::ReceiverData r = io::read_nmea(p, {});
  EXPECT_EQ(r.fixes.size(), 1u);
  EXPECT_EQ(r.report.no_time, 2u);
  io::NmeaOptions opt;
  opt.date = io::CivilDate{2025, 1, 1};
  const io::ReceiverData r2 = io::read_nmea(p, opt);
  ASSERT_EQ(r2.fixes.size(), 3u);
  EXPECT_DOUBLE_EQ(r2.fixes[2].t_s - r2.fixes[0].t_s, 2.0);
  // No GGA usable at all: an error naming the file.
  const auto q = d.write("c.nmea", sentence("GPGGA,120000.00,,,,,0,00,,,M,,M,,") + "junk\n");
  expect_input_error([&] { (void)io::read_nmea(q, {}); }, {"c.nmea", "no usable NMEA GGA fix"});
  expect_input_error([&] { (void)io::read_nmea(d.path() / "none.nmea", {}); }, {"none.nmea"});
}

TEST(Nmea, BadFieldsAreCountedNotFatal) {
  TempDir d;
  const std::string log =
      sentence("GPRMC,120000.00,A,4000.0,N,10500.0,W,0.0,,010125,,,A") +
      sentence("GPGGA,120000.00,40x0.0,N,10500.0,W,1,08,1.0,1600.0,M,-21.0,M,,") +  // bad lat
      sentence("GPGGA,1201,4000.0,N,10500.0,W,1,08,1.0,1600.0,M,-21.0,M,,") +       // bad time
      sentence("GPGGA,120100.00,4000.0,Q,10500.0,W,1,08,1.0,1600.0,M,-21.0,M,,") +  // hemisphere
      sentence("GPGGA,120200.00,4000.0,N,10500.0,W,1,08,1.0,1600.0,M,-21.0,M,,");
  const io::ReceiverData r = io::read_nmea(d.write("e.nmea", log), {});
  EXPECT_EQ(r.fixes.size(), 1u);
  EXPECT_EQ(r.report.bad_fields, 3u);
}

// ---------------------------------------------------------------- the walk's real log
TEST(ReceiverRealLog, CountsOfTheWalksUbloxLog) {
  const io::ReceiverData ubx = io::read_ubx(walk_dir() + "gnss_1730.ubx", {});
  const io::ReceiverData nmea = io::read_nmea(walk_dir() + "gnss_1730.ubx", {});
  // Counted independently (a Python scan of the same file, 2026-12-23): every frame and sentence
  // is valid; NAV-PVT and NMEA share the 536 epochs at 4 Hz.
  for (const auto* r : {&ubx.report, &nmea.report}) {
    EXPECT_EQ(r->messages.at("NAV-PVT"), 536u);
    EXPECT_EQ(r->messages.at("RXM-RAWX"), 536u);
    EXPECT_EQ(r->messages.at("RXM-SFRBX"), 2328u);
    EXPECT_EQ(r->messages.at("GGA"), 536u);
    EXPECT_EQ(r->messages.at("RMC"), 536u);
    EXPECT_EQ(r->messages.at("GLL"), 536u);
    EXPECT_EQ(r->messages.at("TXT"), 402u);
    EXPECT_EQ(r->scan.garbage_bytes, 0u);
    EXPECT_EQ(io::skipped_total(*r), 0u);
  }
  EXPECT_EQ(ubx.fixes.size(), 536u);
  EXPECT_EQ(nmea.fixes.size(), 536u);
  // The .pos beside it: Q=1 fix 349, Q=2 float 187 (SOURCE.txt of the data).
  EXPECT_EQ(ubx.report.count_by_quality[1], 349u);
  EXPECT_EQ(ubx.report.count_by_quality[2], 187u);
  EXPECT_EQ(nmea.report.count_by_quality[1], 349u);
  EXPECT_EQ(nmea.report.count_by_quality[2], 187u);
}

TEST(ReceiverRealLog, FixesAgreeWithTheNmeaAndThePosBesideIt) {
  const io::ReceiverData ubx = io::read_ubx(walk_dir() + "gnss_1730.ubx", {});
  const io::ReceiverData nmea = io::read_nmea(walk_dir() + "gnss_1730.ubx", {});
  const io::RtklibPosData pos = io::read_rtklib_pos(walk_dir() + "gnss_1730_sf.pos", {});
  ASSERT_EQ(ubx.fixes.size(), nmea.fixes.size());
  ASSERT_EQ(ubx.fixes.size(), pos.fixes.size());
  double max_dt_nmea = 0, max_h_nmea = 0, max_v_nmea = 0;
  double max_dt_pos = 0, max_h_pos = 0, max_dv_pos = 0, sep_min = 1e9, sep_max = -1e9;
  for (std::size_t i = 0; i < ubx.fixes.size(); ++i) {
    const GnssFix& u = ubx.fixes[i];
    const GnssFix& n = nmea.fixes[i];
    const GnssFix& p = pos.fixes[i];
    EXPECT_EQ(u.quality, n.quality);
    EXPECT_EQ(u.quality, p.quality);
    max_dt_nmea = std::max(max_dt_nmea, std::abs(u.t_s - n.t_s));
    max_dt_pos = std::max(max_dt_pos, std::abs(u.t_s - p.t_s));
    const Eigen::Vector3d dn =
        geodesy::ned_offset_exact(u.lat_rad, u.lon_rad, u.h_m, n.lat_rad, n.lon_rad, n.h_m);
    const Eigen::Vector3d dp =
        geodesy::ned_offset_exact(u.lat_rad, u.lon_rad, u.h_m, p.lat_rad, p.lon_rad, u.h_m);
    max_h_nmea = std::max(max_h_nmea, dn.head<2>().norm());
    max_v_nmea = std::max(max_v_nmea, std::abs(dn.z()));
    max_h_pos = std::max(max_h_pos, dp.head<2>().norm());
    sep_min = std::min(sep_min, p.h_m - u.h_m);
    sep_max = std::max(sep_max, p.h_m - u.h_m);
    max_dv_pos = std::max(max_dv_pos, (u.v_n - p.v_n).norm());
  }
  // Measured 2026-12-23: NMEA against UBX 0 s, 6.7 mm horizontally, 1.0 mm vertically; the
  // .pos against UBX 1 ms, 0 m horizontally, heights 21.387..21.388 m above UBX's.
  // The same receiver solution: the same times; positions within NAV-PVT's rounding (1e-7 deg:
  // 11 mm of latitude) and mm heights.
  EXPECT_LT(max_dt_nmea, 1e-6);
  EXPECT_LT(max_h_nmea, 0.015);
  EXPECT_LT(max_v_nmea, 0.002);
  // The .pos beside the log is not RTKLIB's own solution but NAV-PVT converted: times truncated
  // to the ms (so up to 1 ms early), the same 1e-7 deg, and heights above mean sea level (hMSL),
  // not the ellipsoid: they exceed NAV-PVT's ellipsoidal heights by minus the geoid separation
  // the log's GGA gives (-21.387 m).
  EXPECT_LT(max_dt_pos, 0.0015);
  EXPECT_LT(max_h_pos, 0.01);
  EXPECT_NEAR(sep_min, 21.387, 0.0015);
  EXPECT_NEAR(sep_max, 21.387, 0.0015);
  EXPECT_LT(max_dv_pos, 0.002);
}

// ---------------------------------------------------------------- data.format files
namespace {
std::string walk_yaml(const std::string& gnss) {
  return R"(
data:
  format: files
  imu:
    path: imu_1730.csv
    format: csv
    csv:
      columns: {accel: [0, 1, 2], gyro: [3, 4, 5], time: 6}
      accel_unit: g
      gyro_unit: dps
      time_unit: ms
      time_source: rtklib_tag
      skip_malformed_lines: true
      axes: [-x, y, -z]
  gnss:
    path: gnss_1730.ubx
)" + gnss;
}
}  // namespace

TEST(ReceiverConfig, OptionsUnderTheirFormatWithUnknownKeyErrors) {
  const auto c = app::parse_run_config(walk_yaml(R"(    format: nmea
    nmea: {uere_m: 0.5, vertical_ratio: 1.5, velocity: horizontal, date: 2025-08-28,
           quality_factor: {float: 4}, keep_quality: [fix, float]}
)"),
                                       "/w/x.yaml");
  const io::NmeaOptions& n = c.data.files.gnss.nmea;
  EXPECT_EQ(c.data.files.gnss.format, "nmea");
  EXPECT_DOUBLE_EQ(n.uere_m, 0.5);
  EXPECT_DOUBLE_EQ(n.vertical_ratio, 1.5);
  EXPECT_EQ(n.velocity, io::NmeaOptions::Velocity::kHorizontal);
  ASSERT_TRUE(n.date.has_value());
  EXPECT_EQ(*n.date, (io::CivilDate{2025, 8, 28}));
  EXPECT_DOUBLE_EQ(n.weights.quality_factor[2], 4.0);
  EXPECT_FALSE(n.weights.keep[5]);
  const auto u = app::parse_run_config(walk_yaml("    format: ubx\n    ubx: {gps_week: 2381, "
                                                 "velocity: false}\n"),
                                       "/w/x.yaml");
  EXPECT_EQ(u.data.files.gnss.ubx.gps_week, 2381);
  EXPECT_FALSE(u.data.files.gnss.ubx.velocity);
  expect_input_error(
      [] {
        (void)app::parse_run_config(walk_yaml("    format: ubx\n    ubx: {uere_m: 1}\n"), "x.yaml");
      },
      {"data.gnss.ubx.uere_m", "unknown key"});
  expect_input_error(
      [] {
        (void)app::parse_run_config(walk_yaml("    format: ubx\n    nmea: {uere_m: 1}\n"),
                                    "x.yaml");
      },
      {"data.gnss.nmea", "only with data.gnss.format nmea"});
  expect_input_error(
      [] {
        (void)app::parse_run_config(walk_yaml("    format: nmea\n    nmea: {date: 2025-02-30}\n"),
                                    "x.yaml");
      },
      {"data.gnss.nmea.date", "YYYY-MM-DD"});
}

TEST(ReceiverConfig, TheWalkLoadsWithItsReceiverCountsInTheNotes) {
  TempDir d;
  const auto yaml = d.write("walk.yaml", walk_yaml("    format: ubx\n"));
  // The paths are relative to the YAML's folder: point them at the data.
  auto c = app::load_run_config(yaml);
  c.data.files.imu.path = walk_dir() + "imu_1730.csv";
  c.data.files.gnss.path = walk_dir() + "gnss_1730.ubx";
  const Dataset ds = io::read_dataset(c.data);
  EXPECT_EQ(ds.gnss.size(), 536u);
  bool noted = false;
  for (const auto& n : ds.notes)
    noted |=
        n.find("gnss_1730.ubx: 536 fixes of 536 epochs (usable by quality: fix 349, float 187)") !=
        std::string::npos;
  EXPECT_TRUE(noted);
}

// ---------------------------------------------------------------- writer -> reader
namespace {
// A simulated walk of fixes at 4 Hz: a circle of 20 m radius at 1.5 m/s, qualities cycling.
std::vector<GnssFix> simulated_fixes(std::size_t n) {
  std::vector<GnssFix> out;
  const double t0 = io::days_since_gps_epoch({2025, 8, 28}) * 86400.0 + 63000.0;
  const double lat0 = 40.0966916 * units::kDegToRad, lon0 = -105.1471665 * units::kDegToRad;
  const geodesy::Radii R = geodesy::radii(lat0);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 0.25 * static_cast<double>(i), w = 1.5 / 20.0;
    GnssFix f;
    f.t_s = t0 + t;
    const double north = 20.0 * std::sin(w * t), east = 20.0 * (1.0 - std::cos(w * t));
    f.lat_rad = lat0 + north / (R.R_M_m + 1580.0);
    f.lon_rad = lon0 + east / ((R.R_N_m + 1580.0) * std::cos(lat0));
    f.h_m = 1580.0 + 0.1 * std::sin(0.05 * t);
    f.v_n =
        Eigen::Vector3d(1.5 * std::cos(w * t), 1.5 * std::sin(w * t), -0.005 * std::cos(0.05 * t));
    f.quality = i % 7 == 3 ? 2 : i % 11 == 5 ? 5 : 1;
    f.sigma_ned_m = Eigen::Vector3d(0.03, 0.03, 0.06) * (f.quality == 1 ? 1.0 : 10.0);
    f.sigma_v_mps = Eigen::Vector3d::Constant(0.06);
    out.push_back(f);
  }
  return out;
}
}  // namespace

TEST(ReceiverWriter, RoundTripCountsEveryInjectedFaultExactly) {
  TempDir d;
  const auto fixes = simulated_fixes(400);
  for (const auto format : {io::ReceiverFormat::kUbx, io::ReceiverFormat::kNmea}) {
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
      const bool ubx = format == io::ReceiverFormat::kUbx;
      SCOPED_TRACE(fmt::format("{} seed {}", ubx ? "ubx" : "nmea", seed));
      io::ReceiverFaults faults;
      faults.bad_checksum = 7;
      faults.truncated = 5;
      faults.garbage = 9;
      faults.foreign = 11;
      faults.seed = seed;
      const auto p = d.write("log.bin", "");
      const io::ReceiverWriteReport w = io::write_receiver_log(p, fixes, format, faults);
      EXPECT_EQ(w.bad_checksum, 7u);
      EXPECT_EQ(w.truncated, 5u);
      EXPECT_EQ(w.garbage_runs, 9u);
      EXPECT_EQ(w.foreign_ubx + w.foreign_nmea, 11u);
      io::NmeaOptions nopt;
      nopt.velocity = io::NmeaOptions::Velocity::kHorizontal;
      const io::ReceiverData r = ubx ? io::read_ubx(p, {}) : io::read_nmea(p, nopt);
      const io::ReceiverReport& rep = r.report;
      if (ubx) {
        EXPECT_EQ(rep.scan.ubx_bad_checksum, 12u);  // a cut-short frame fails its checksum too
        EXPECT_EQ(rep.scan.nmea_bad_checksum + rep.scan.nmea_malformed, 0u);
        EXPECT_EQ(rep.messages.at("NAV-PVT"), 400u - 12u);
        EXPECT_EQ(r.fixes.size(), 400u - 12u);
        EXPECT_EQ(w.position_lost, 12u);
      } else {
        EXPECT_EQ(rep.scan.nmea_bad_checksum, 7u);
        EXPECT_EQ(rep.scan.nmea_malformed, 5u);
        EXPECT_EQ(rep.scan.ubx_bad_checksum, 0u);
        EXPECT_EQ(rep.without_position, w.position_lost);
        EXPECT_EQ(r.fixes.size(), 400u - w.position_lost);
      }
      EXPECT_EQ(rep.scan.truncated_at_end, 0u);
      EXPECT_EQ(rep.scan.garbage_bytes, w.expected_garbage_bytes);
      const auto count = [&](const char* name) {
        const auto it = rep.messages.find(name);
        return it == rep.messages.end() ? std::size_t{0} : it->second;
      };
      EXPECT_EQ(count("RXM-SFRBX"), w.foreign_ubx);
      EXPECT_EQ(count(ubx ? "TXT" : "GSV"), w.foreign_nmea);
      EXPECT_EQ(rep.no_fix + rep.no_time + rep.bad_fields + rep.not_after_previous, 0u);
      // The fixes that remain are the written ones, to the formats' resolution.
      std::size_t j = 0;
      double max_dt = 0, max_dpos = 0, max_dv = 0, max_dsig = 0;
      std::size_t sigma_changed = 0;
      for (const GnssFix& f : r.fixes) {
        while (j < fixes.size() && fixes[j].t_s < f.t_s - 1e-4) ++j;
        ASSERT_LT(j, fixes.size());
        const GnssFix& g = fixes[j];
        max_dt = std::max(max_dt, std::abs(f.t_s - g.t_s));
        max_dpos = std::max(max_dpos, geodesy::ned_offset_exact(g.lat_rad, g.lon_rad, g.h_m,
                                                                f.lat_rad, f.lon_rad, f.h_m)
                                          .norm());
        EXPECT_EQ(f.quality, g.quality);
        if (f.has_velocity()) max_dv = std::max(max_dv, (f.v_n - g.v_n).head<2>().norm());
        // With GST / hAcc the sigmas come back (the fix factor 1; others weighted).
        // (An NMEA epoch whose GST was damaged falls back to HDOP: at most the damaged ones.)
        if (g.quality == 1) {
          const double e = (f.sigma_ned_m - g.sigma_ned_m).cwiseAbs().maxCoeff();
          if (e < 0.001)
            max_dsig = std::max(max_dsig, e);
          else
            ++sigma_changed;
        }
      }
      EXPECT_LT(max_dt, 1e-6);
      EXPECT_LT(max_dpos, ubx ? 0.012 : 0.001);  // 1e-7 deg and 1 mm; 1e-8 minutes and 0.1 mm
      EXPECT_LT(max_dv, ubx ? 0.002 : 0.001);
      EXPECT_LT(max_dsig, 0.001);
      EXPECT_LE(sigma_changed, ubx ? 0u : 12u);
    }
  }
}

// ---------------------------------------------------------------- dkf stream's receiver input
TEST(StreamReceiver, NmeaLinesAndUbxFramesGiveFixesOnTheStreamTimeBase) {
  const auto fixes = simulated_fixes(6);
  const double t0 = fixes[0].t_s - 10.0;
  io::StreamReceiverInput in({}, {}, t0);
  // NMEA only: an epoch's fix is made when another kind of record arrives.
  for (const auto& s : io::nmea_epoch_sentences(fixes[0])) in.nmea_line(s.substr(0, s.size() - 2));
  EXPECT_TRUE(in.take_fixes().empty());
  in.close_epoch();
  auto got = in.take_fixes();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_NEAR(got[0].t_s, 10.0, 1e-6);
  // A bad sentence is counted, not fatal.
  in.nmea_line("$GNGGA,garbage*00");
  in.close_epoch();
  EXPECT_TRUE(in.take_fixes().empty());
  // A NAV-PVT frame: at once; from then on NMEA fixes (the same solution) are not used.
  in.ubx_frame(io::ubx_nav_pvt_frame(fixes[1]));
  got = in.take_fixes();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_NEAR(got[0].t_s, 10.25, 1e-6);
  for (const auto& s : io::nmea_epoch_sentences(fixes[2])) in.nmea_line(s.substr(0, s.size() - 2));
  in.close_epoch();
  EXPECT_TRUE(in.take_fixes().empty());
  EXPECT_EQ(in.nmea_duplicates(), 1u);
  std::string bad = io::ubx_nav_pvt_frame(fixes[3]);
  bad[bad.size() - 1] ^= 0x11;
  in.ubx_frame(bad);
  in.ubx_frame(io::ubx_nav_pvt_frame(fixes[4]));
  in.finish();
  got = in.take_fixes();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_NEAR(got[0].t_s, 11.0, 1e-6);
  const io::ReceiverReport r = in.report();
  EXPECT_EQ(r.scan.nmea_bad_checksum, 1u);
  EXPECT_EQ(r.scan.ubx_bad_checksum, 1u);
  EXPECT_EQ(r.messages.at("NAV-PVT"), 2u);
  EXPECT_EQ(r.messages.at("GGA"), 2u);
  EXPECT_EQ(r.fixes, 3u);
}

// ---------------------------------------------------------------- UBX bad input
namespace {
// The NAV-PVT frame of a fix with payload bytes changed (checksum recomputed).
std::string changed_pvt(const GnssFix& f, const std::vector<std::pair<std::size_t, int>>& bytes,
                        std::size_t length = io::kNavPvtLength) {
  const std::string frame = io::ubx_nav_pvt_frame(f);
  std::string payload = frame.substr(6, io::kNavPvtLength);
  for (const auto& [offset, value] : bytes) payload[offset] = static_cast<char>(value);
  payload.resize(length);
  return io::ubx_frame(0x01, 0x07, payload);
}
}  // namespace

TEST(Ubx, NoFixWrongLengthAndUndatedEpochsAreCountedNotUsed) {
  TempDir d;
  const auto fixes = simulated_fixes(8);
  const std::string log = changed_pvt(fixes[0], {{11, 0x00}}) +  // no valid date: no week yet
                          changed_pvt(fixes[1], {{21, 0x00}}) +  // gnssFixOK 0
                          changed_pvt(fixes[2], {{20, 2}}) +     // 2D fix
                          changed_pvt(fixes[3], {}, 84) +        // u-blox 6 length
                          io::ubx_nav_pvt_frame(fixes[4]) +
                          changed_pvt(fixes[5], {{11, 0x00}}) +  // no valid date: week carried on
                          changed_pvt(fixes[6], {{28, 0xFF}, {29, 0xFF}, {30, 0xFF}, {31, 0x7F}}) +
                          io::ubx_nav_pvt_frame(fixes[7]);
  const auto p = d.write("a.ubx", log);
  const io::ReceiverData r = io::read_ubx(p, {});
  ASSERT_EQ(r.fixes.size(), 3u);
  EXPECT_NEAR(r.fixes[0].t_s, fixes[4].t_s, 1e-6);
  EXPECT_NEAR(r.fixes[1].t_s, fixes[5].t_s, 1e-6);
  EXPECT_EQ(r.report.epochs, 8u);
  EXPECT_EQ(r.report.no_time, 1u);
  EXPECT_EQ(r.report.no_fix, 2u);
  EXPECT_EQ(r.report.bad_fields, 2u);  // the 84-byte message and the latitude beyond 90 deg
  // With the week given, the first message is used too.
  io::UbxOptions opt;
  opt.gps_week = static_cast<int>(std::floor(fixes[0].t_s / 604800.0));
  EXPECT_EQ(io::read_ubx(p, opt).fixes.size(), 4u);
  // Nothing usable: an error naming the file.
  const auto q = d.write("b.ubx", changed_pvt(fixes[1], {{21, 0x00}}) + "garbage");
  expect_input_error([&] { (void)io::read_ubx(q, {}); }, {"b.ubx", "no usable UBX-NAV-PVT fix"});
}
