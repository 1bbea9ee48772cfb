// Readers of the formats around RTKLIB (solution .pos, binary time tags), the YAML-described CSV
// IMU reader, and the data.format files composition.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>

#include "common/units.hpp"
#include "io/config.hpp"
#include "io/csv_imu.hpp"
#include "io/kfgins.hpp"
#include "io/rtklib_pos.hpp"
#include "io/rtklib_timetag.hpp"
#include "io/text_reader.hpp"
#include "test_util.hpp"

using namespace dkf;
using dkf::test::expect_input_error;
using dkf::test::TempDir;

namespace {

const std::string kPosHeaderVel =
    "% program   : RTKLIB ver.demo5\n"
    "% (lat/lon/height=WGS84/ellipsoidal,Q=1:fix,2:float,3:sbas,4:dgps,5:single,6:ppp,ns=# of "
    "satellites)\n"
    "%  GPST            latitude(deg) longitude(deg) height(m) Q  ns  sdn(m) sde(m) sdu(m) "
    "sdne(m) sdeu(m) sdun(m) age(s) ratio vn(m/s) ve(m/s) vu(m/s) sdvn sdve sdvu sdvne sdveu "
    "sdvun\n";
const std::string kPosHeader =
    "%  GPST            latitude(deg) longitude(deg) height(m) Q  ns  sdn(m) sde(m) sdu(m) "
    "sdne(m) sdeu(m) sdun(m) age(s) ratio\n";

// A GPS epoch known by hand: 2025/07/08 19:34:18.499 GPST. Days 1980-01-06 .. 2025-07-08 = 16620.
constexpr double kT0 = 16620.0 * 86400.0 + 19 * 3600.0 + 34 * 60.0 + 18.499;

std::string le32(std::uint32_t v) {
  std::string s(4, '\0');
  for (int i = 0; i < 4; ++i) s[i] = static_cast<char>((v >> (8 * i)) & 0xff);
  return s;
}
std::string le64(double d) {
  std::uint64_t bits;
  std::memcpy(&bits, &d, 8);
  std::string s(8, '\0');
  for (int i = 0; i < 8; ++i) s[i] = static_cast<char>((bits >> (8 * i)) & 0xff);
  return s;
}
std::string tag_bytes(std::uint32_t time, double frac,
                      const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs) {
  std::string h = "TIMETAG RTKLIB demo5";
  h.resize(60, '\0');
  h += le32(1234) + le32(time) + le64(frac);
  for (const auto& [t, p] : pairs) h += le32(t) + le32(p);
  return h;
}

std::string real_dir() {
  return dkf::test::source_dir() + "/data/rtklibexplorer/drive_0708/";
}

}  // namespace

// ---------------------------------------------------------------- RTKLIB .pos
TEST(RtklibPos, ReadsDatedEpochsWithVelocityAndQualityWeights) {
  TempDir d;
  const auto p = d.write(
      "a.pos",
      kPosHeaderVel +
          "2025/07/08 19:34:18.499 40.0966268 -105.1474483 1601.4740000 1 21 0.0098995 0.0098995 "
          "0.0100000 0 0 0 0.0 9.9 0.5 -0.25 0.125 0.0586899 0.06 0.07 0 0 0\n"
          "2025/07/08 19:34:18.749 40.0966300 -105.1474400 1601.5 2 20 0.2 0.3 0.5 0 0 0 1.0 "
          "0.0 0.0 0.0 -1.0 0.01 0.01 0.01 0 0 0\n");
  const io::RtklibPosData pos = io::read_rtklib_pos(p, {});
  ASSERT_EQ(pos.fixes.size(), 2u);
  EXPECT_TRUE(pos.has_velocity);
  EXPECT_FALSE(pos.week_tow_time);
  EXPECT_NEAR(pos.fixes[0].t_s, kT0, 1e-6);
  EXPECT_NEAR(pos.fixes[1].t_s - pos.fixes[0].t_s, 0.25, 1e-6);
  EXPECT_NEAR(pos.fixes[0].lat_rad, 40.0966268 * units::kDegToRad, 1e-15);
  EXPECT_NEAR(pos.fixes[0].lon_rad, -105.1474483 * units::kDegToRad, 1e-15);
  EXPECT_DOUBLE_EQ(pos.fixes[0].h_m, 1601.474);
  // Fix: factor 1, file sigmas below the default floors (0.02, 0.02, 0.04) are floored.
  EXPECT_DOUBLE_EQ(pos.fixes[0].sigma_ned_m.x(), 0.02);
  EXPECT_DOUBLE_EQ(pos.fixes[0].sigma_ned_m.z(), 0.04);
  // Float: factor 3 on the file's sigmas.
  EXPECT_NEAR(pos.fixes[1].sigma_ned_m.x(), 0.6, 1e-12);
  EXPECT_NEAR(pos.fixes[1].sigma_ned_m.y(), 0.9, 1e-12);
  EXPECT_NEAR(pos.fixes[1].sigma_ned_m.z(), 1.5, 1e-12);
  // Velocity north/east/up -> NED.
  EXPECT_DOUBLE_EQ(pos.fixes[0].v_n.x(), 0.5);
  EXPECT_DOUBLE_EQ(pos.fixes[0].v_n.y(), -0.25);
  EXPECT_DOUBLE_EQ(pos.fixes[0].v_n.z(), -0.125);
  EXPECT_DOUBLE_EQ(pos.fixes[1].v_n.z(), 1.0);
  EXPECT_TRUE(pos.fixes[0].has_velocity());
  EXPECT_DOUBLE_EQ(pos.fixes[0].sigma_v_mps.x(), 0.0586899);
  EXPECT_DOUBLE_EQ(pos.fixes[0].sigma_v_mps.z(), 0.1);     // floor
  EXPECT_NEAR(pos.fixes[1].sigma_v_mps.x(), 0.15, 1e-12);  // floor 0.05 * float factor 3
  EXPECT_EQ(pos.info[0].quality, 1);
  EXPECT_EQ(pos.info[1].quality, 2);
  EXPECT_EQ(pos.info[0].num_sats, 21);
  EXPECT_DOUBLE_EQ(pos.info[0].ratio, 9.9);
  EXPECT_EQ(pos.info[1].line, 5u);
  EXPECT_EQ(pos.count_by_quality[1], 1u);

  const auto track = io::rtklib_reference_track(pos);
  ASSERT_EQ(track.size(), 2u);
  EXPECT_DOUBLE_EQ(track[0].v_n.y(), -0.25);
  EXPECT_TRUE(track[0].q_bn.isApprox(Quaterniond::Identity()));
}

TEST(RtklibPos, WeekTowFormWithoutVelocityAndQualityOptions) {
  TempDir d;
  const auto p =
      d.write("b.pos", kPosHeader +
                           "2374 200000.000 40.1 -105.1 1600 1 10 0.5 0.5 1 0 0 0 0 0\n"
                           "2374 200001.000 40.1 -105.1 1600 5 10 0.5 0.5 1 0 0 0 0 0\n"
                           "2374 200002.000 40.1 -105.1 1600 2 10 0.5 0.5 1 0 0 0 0 0\n");
  io::RtklibPosOptions opt;
  opt.keep.fill(false);
  opt.keep[1] = opt.keep[2] = true;
  opt.quality_factor[2] = 4.0;
  opt.floor_m = Vector3d(1.0, 0.1, 0.1);
  const auto pos = io::read_rtklib_pos(p, opt);
  EXPECT_TRUE(pos.week_tow_time);
  EXPECT_FALSE(pos.has_velocity);
  ASSERT_EQ(pos.fixes.size(), 2u);
  EXPECT_EQ(pos.dropped_by_quality, 1u);
  EXPECT_EQ(pos.count_by_quality[5], 1u);
  EXPECT_DOUBLE_EQ(pos.fixes[0].t_s, 2374 * 604800.0 + 200000.0);
  EXPECT_DOUBLE_EQ(pos.fixes[1].t_s, 2374 * 604800.0 + 200002.0);
  EXPECT_DOUBLE_EQ(pos.fixes[0].sigma_ned_m.x(), 1.0);  // floored
  EXPECT_DOUBLE_EQ(pos.fixes[1].sigma_ned_m.x(), 4.0);  // floor 1 * factor 4
  EXPECT_FALSE(pos.fixes[0].has_velocity());
}

TEST(RtklibPos, ReadsTheRealDrive) {
  const auto pos = io::read_rtklib_pos(real_dir() + "gnss_1934_sf.pos", {});
  EXPECT_EQ(pos.fixes.size(), 2197u);
  EXPECT_EQ(pos.count_by_quality[1], 2189u);
  EXPECT_EQ(pos.count_by_quality[2], 8u);
  EXPECT_TRUE(pos.has_velocity);
  EXPECT_NEAR(pos.fixes.front().t_s, kT0, 1e-6);
  EXPECT_NEAR(pos.fixes.back().t_s - pos.fixes.front().t_s, 549.0, 1e-6);
}

TEST(RtklibPosBadInput, EveryKindOfBadFile) {
  TempDir d;
  const std::string good = "2025/07/08 19:34:18.499 40.1 -105.1 1600 1 10 0.5 0.5 1 0 0 0 0 0\n";
  expect_input_error([&] { io::read_rtklib_pos(d.path() / "none.pos", {}); },
                     {"none.pos", "no such file"});
  expect_input_error([&] { io::read_rtklib_pos(d.write("e.pos", ""), {}); },
                     {"e.pos", "no solution epochs"});
  expect_input_error([&] { io::read_rtklib_pos(d.write("h.pos", kPosHeader), {}); },
                     {"h.pos", "no solution epochs"});
  expect_input_error([&] { io::read_rtklib_pos(d.write("nh.pos", good), {}); },
                     {"nh.pos:1", "column header"});
  expect_input_error(
      [&] {
        io::read_rtklib_pos(
            d.write("f.pos", kPosHeader + good + "2025/07/08 19:34:19.499 40.1 -105.1 1600 1 10\n"),
            {});
      },
      {"f.pos:3", "expected 15 fields", "found 7"});
  expect_input_error(
      [&] {
        io::read_rtklib_pos(
            d.write(
                "n.pos",
                kPosHeader + "2025/07/08 19:34:18.499 40.1 abc 1600 1 10 0.5 0.5 1 0 0 0 0 0\n"),
            {});
      },
      {"n.pos:2", "longitude(deg)", "'abc' is not a number"});
  expect_input_error(
      [&] {
        io::read_rtklib_pos(
            d.write(
                "nan.pos",
                kPosHeader + "2025/07/08 19:34:18.499 40.1 -105 nan 1 10 0.5 0.5 1 0 0 0 0 0\n"),
            {});
      },
      {"nan.pos:2", "height(m)"});
  expect_input_error(
      [&] {
        io::read_rtklib_pos(
            d.write(
                "lat.pos",
                kPosHeader + "2025/07/08 19:34:18.499 91.5 -105 1600 1 10 0.5 0.5 1 0 0 0 0 0\n"),
            {});
      },
      {"lat.pos:2", "latitude 91.5"});
  expect_input_error(
      [&] {
        io::read_rtklib_pos(
            d.write(
                "q.pos",
                kPosHeader + "2025/07/08 19:34:18.499 40.1 -105 1600 7 10 0.5 0.5 1 0 0 0 0 0\n"),
            {});
      },
      {"q.pos:2", "quality flag Q = 7"});
  expect_input_error(
      [&] {
        io::read_rtklib_pos(
            d.write(
                "sd.pos",
                kPosHeader + "2025/07/08 19:34:18.499 40.1 -105 1600 1 10 -0.5 0.5 1 0 0 0 0 0\n"),
            {});
      },
      {"sd.pos:2", "sdn"});
  expect_input_error(
      [&] {
        io::read_rtklib_pos(
            d.write(
                "date.pos",
                kPosHeader + "2025-07-08 19:34:18.499 40.1 -105 1600 1 10 0.5 0.5 1 0 0 0 0 0\n"),
            {});
      },
      {"date.pos:2"});
  expect_input_error([&] { io::read_rtklib_pos(d.write("dup.pos", kPosHeader + good + good), {}); },
                     {"dup.pos:3", "not after"});
  std::string utc = kPosHeader;
  utc.replace(utc.find("GPST"), 4, "UTC ");
  expect_input_error([&] { io::read_rtklib_pos(d.write("utc.pos", utc + good), {}); },
                     {"utc.pos:1", "UTC", "GPST"});
  expect_input_error(
      [&] {
        io::read_rtklib_pos(
            d.write("xyz.pos", "%  GPST   x-ecef(m) y-ecef(m) z-ecef(m) Q ns\n" + good), {});
      },
      {"xyz.pos:1", "lat/lon/height"});
  io::RtklibPosOptions only_float;
  only_float.keep.fill(false);
  only_float.keep[2] = true;
  expect_input_error([&] { io::read_rtklib_pos(d.write("g.pos", kPosHeader + good), only_float); },
                     {"g.pos", "dropped by their quality"});
}

// ---------------------------------------------------------------- time tags
TEST(RtklibTimeTag, DecodesHeaderStartAndPairs) {
  TempDir d;
  const auto p =
      d.write("x.tag", tag_bytes(1752003261u, 0.854, {{131, 37}, {146, 99}, {146, 180}}));
  const auto tag = io::read_rtklib_timetag(p);
  EXPECT_EQ(tag.header_text, "TIMETAG RTKLIB demo5");
  EXPECT_EQ(tag.tick_f, 1234u);
  EXPECT_EQ(tag.start_time_s, 1752003261u);
  // 2025-07-08 19:34:21.854 GPST.
  EXPECT_NEAR(tag.start_gps_s(), kT0 + 3.355, 1e-6);
  ASSERT_EQ(tag.pairs.size(), 3u);
  EXPECT_EQ(tag.pairs[1].tick_ms, 146u);
  EXPECT_EQ(tag.pairs[2].file_pos, 180u);
  EXPECT_NEAR(tag.pair_gps_s(0), tag.start_gps_s() + 0.131, 1e-9);
}

TEST(RtklibTimeTag, ReadsTheRealTagFile) {
  const auto tag = io::read_rtklib_timetag(real_dir() + "imu_1934.csv.tag");
  EXPECT_EQ(tag.pairs.size(), 37632u);
  EXPECT_NEAR(tag.start_gps_s(), kT0 + 3.355, 1e-6);
  EXPECT_EQ(tag.pairs.back().file_pos, 2530622u);
}

TEST(RtklibTimeTagBadInput, TruncatedHeaderOrderAndEmpty) {
  TempDir d;
  const std::string good = tag_bytes(1752003261u, 0.5, {{1, 10}, {2, 20}});
  expect_input_error([&] { io::read_rtklib_timetag(d.path() / "none.tag"); },
                     {"none.tag", "no such file"});
  expect_input_error([&] { io::read_rtklib_timetag(d.write("e.tag", "")); }, {"e.tag", "empty"});
  std::string bad = good;
  bad[0] = 'X';
  expect_input_error([&] { io::read_rtklib_timetag(d.write("h.tag", bad)); },
                     {"h.tag: byte 0", "TIMETAG RTKLIB"});
  expect_input_error([&] { io::read_rtklib_timetag(d.write("t1.tag", good.substr(0, 70))); },
                     {"t1.tag: byte 70", "truncated"});
  expect_input_error(
      [&] { io::read_rtklib_timetag(d.write("t2.tag", good.substr(0, good.size() - 3))); },
      {"t2.tag: byte 84", "truncated", "5 bytes"});
  expect_input_error([&] { io::read_rtklib_timetag(d.write("z.tag", tag_bytes(1, 0.5, {}))); },
                     {"z.tag: byte 76", "no (tick, file_pos) pairs"});
  expect_input_error(
      [&] {
        io::read_rtklib_timetag(d.write("b.tag", tag_bytes(1, 0.5, {{5, 1}, {4, 2}})));
      },
      {"b.tag: byte 84", "tick 4 ms goes back"});
  expect_input_error(
      [&] {
        io::read_rtklib_timetag(d.write("p.tag", tag_bytes(1, 0.5, {{5, 9}, {6, 2}})));
      },
      {"p.tag: byte 88", "file position 2 goes back"});
  expect_input_error(
      [&] {
        io::read_rtklib_timetag(d.write("f.tag", tag_bytes(1, 1.5, {{5, 9}})));
      },
      {"f.tag: byte 68", "fraction"});
}

// ---------------------------------------------------------------- CSV IMU
namespace {
io::CsvImuFormat rtklibexplorer_format() {
  io::CsvImuFormat f;
  f.accel_columns = {0, 1, 2};
  f.gyro_columns = {3, 4, 5};
  f.time_column = 6;
  f.accel_unit = io::CsvImuFormat::AccelUnit::kG;
  f.gyro_unit = io::CsvImuFormat::GyroUnit::kDps;
  f.time_unit_s = 1e-3;
  f.axes = {-1, 2, -3};  // file x back, y right, z up (checked on the drive)
  return f;
}
}  // namespace

TEST(CsvImu, UnitsAxesAndColumnTime) {
  TempDir d;
  const auto p = d.write("i.csv",
                         "# a comment\n"
                         "0.1,0.2,1.0,10,-20,30,1000\n"
                         "\n"
                         "0.1,0.2,1.0,10,-20,30,1010\n");
  auto f = rtklibexplorer_format();
  f.time_offset_s = 5.0;
  const auto data = io::read_csv_imu(p, f);
  ASSERT_EQ(data.samples.size(), 2u);
  const auto& s = data.samples[0];
  EXPECT_EQ(s.kind, ImuSample::Kind::kRate);
  EXPECT_DOUBLE_EQ(s.t_s, 6.0);
  EXPECT_NEAR(data.samples[1].t_s, 6.01, 1e-12);
  EXPECT_NEAR(s.accel_b.x(), -0.1 * 9.80665, 1e-12);
  EXPECT_NEAR(s.accel_b.y(), 0.2 * 9.80665, 1e-12);
  EXPECT_NEAR(s.accel_b.z(), -9.80665, 1e-12);
  EXPECT_NEAR(s.gyro_b.x(), -10 * units::kDegToRad, 1e-12);
  EXPECT_NEAR(s.gyro_b.y(), -20 * units::kDegToRad, 1e-12);
  EXPECT_NEAR(s.gyro_b.z(), -30 * units::kDegToRad, 1e-12);
  EXPECT_FALSE(data.report.tag.used);
}

TEST(CsvImu, PermutedAxesIncrementsHeaderAndDelimiter) {
  TempDir d;
  const auto p =
      d.write("i.txt", "time gx gy gz ax ay az\nunits...\n1.5 0.01 0.02 0.03 0.1 0.2 0.3\n");
  io::CsvImuFormat f;
  f.delimiter = ' ';
  f.header_lines = 2;
  f.kind = ImuSample::Kind::kIncrement;
  f.gyro_unit = io::CsvImuFormat::GyroUnit::kDeg;
  f.accel_unit = io::CsvImuFormat::AccelUnit::kMps;
  f.axes = {2, -1, 3};  // body x = file y, body y = -file x
  f.time_base = io::CsvImuFormat::TimeBase::kGpsSow;
  const auto data = io::read_csv_imu(p, f);
  ASSERT_EQ(data.samples.size(), 1u);
  EXPECT_TRUE(data.report.seconds_of_week);
  EXPECT_EQ(data.samples[0].kind, ImuSample::Kind::kIncrement);
  EXPECT_NEAR(data.samples[0].gyro_b.x(), 0.02 * units::kDegToRad, 1e-15);
  EXPECT_NEAR(data.samples[0].gyro_b.y(), -0.01 * units::kDegToRad, 1e-15);
  EXPECT_DOUBLE_EQ(data.samples[0].accel_b.x(), 0.2);
  EXPECT_DOUBLE_EQ(data.samples[0].accel_b.y(), -0.1);
  EXPECT_DOUBLE_EQ(data.samples[0].accel_b.z(), 0.3);
}

TEST(CsvImu, UnixGpstTimeBase) {
  TempDir d;
  const auto p = d.write("u.csv", "1752003261.854,0,0,0,0,0,-9.8\n");
  io::CsvImuFormat f;
  f.time_base = io::CsvImuFormat::TimeBase::kUnixGpst;
  const auto data = io::read_csv_imu(p, f);
  EXPECT_NEAR(data.samples[0].t_s, kT0 + 3.355, 1e-6);
}

TEST(CsvImu, TagTimeFitRecoversTheSensorClock) {
  // 20 s of records with 10 ms ticks; the sensor clock runs 100 ppm fast. Each record is tagged
  // exactly when it ends, plus one stale pair (no new record) and one pair in the middle of a
  // record.
  TempDir d;
  std::string text;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  const double rate = 1.0 / 1.0001;  // GPST s per sensor s
  for (int k = 0; k < 2000; ++k) {
    const int tick = 5000 + 10 * k;
    text += fmt::format("0.0,0.0,-1.0,0.0,0.0,0.0,{}\n", tick);
    const double gps = 2.0 + rate * (tick - 5000) * 1e-3;  // s after the tag start
    pairs.push_back({static_cast<std::uint32_t>(std::lround(gps * 1e3)),
                     static_cast<std::uint32_t>(text.size())});
    if (k == 10) pairs.push_back({pairs.back().first + 1, static_cast<std::uint32_t>(text.size())});
  }
  const auto p = d.write("t.csv", text);
  d.write("t.csv.tag", tag_bytes(1752003261u, 0.5, pairs));
  auto f = rtklibexplorer_format();
  f.time_source = io::CsvImuFormat::TimeSource::kRtklibTag;
  const auto data = io::read_csv_imu(p, f);
  const auto& rep = data.report.tag;
  EXPECT_TRUE(rep.used);
  EXPECT_FALSE(rep.crlf_assumed);
  EXPECT_EQ(rep.pairs, 2001u);
  EXPECT_EQ(rep.pairs_used, 2000u);
  EXPECT_NEAR(rep.rate, rate, 2e-5);  // the tags are whole ms
  EXPECT_LT(rep.max_residual_s, 0.0006);
  const double start = io::RtklibTimeTag{"", 0, 1752003261u, 0.5, {}}.start_gps_s();
  EXPECT_NEAR(data.samples.front().t_s, start + 2.0, 1e-3);
  EXPECT_NEAR(data.samples.back().t_s, start + 2.0 + rate * 19.99, 1e-3);
}

TEST(CsvImu, ReadsTheRealDriveWithTagTime) {
  auto f = rtklibexplorer_format();
  f.time_source = io::CsvImuFormat::TimeSource::kRtklibTag;
  const auto data = io::read_csv_imu(real_dir() + "imu_1934.csv", f);
  const auto& rep = data.report.tag;
  EXPECT_EQ(data.samples.size(), 54860u);
  EXPECT_TRUE(rep.crlf_assumed);
  EXPECT_GT(rep.pairs_used, 30000u);
  EXPECT_NEAR(rep.rate, 1.0, 1e-3);
  EXPECT_LT(rep.rms_residual_s, 0.01);
  // The log starts 0.1 s or so after the tag start, and 548.6 s of ticks.
  const double start = kT0 + 3.355;
  EXPECT_NEAR(data.samples.front().t_s - start, 0.1, 0.1);
  EXPECT_NEAR(data.samples.back().t_s - data.samples.front().t_s, 548.6, 0.5);
  // At rest at the start: gravity on body z, specific force about -1 g in FRD.
  EXPECT_NEAR(data.samples.front().accel_b.z(), -1.013 * 9.80665, 1e-9);
  std::printf(
      "drive_0708 tag fit: %zu of %zu pairs used, rate %.9f (%.1f ppm), offset at tick 0 "
      "%.6f s, rms %.3f ms, max %.3f ms, CR LF assumed %d\n",
      rep.pairs_used, rep.pairs, rep.rate, (rep.rate - 1.0) * 1e6, rep.offset_s - start,
      rep.rms_residual_s * 1e3, rep.max_residual_s * 1e3, rep.crlf_assumed ? 1 : 0);
}

TEST(CsvImu, SkipsAndCountsCutRecordsWhenAsked) {
  TempDir d;
  const auto p = d.write("w.csv",
                         "0.007,1.011,0.038,-0.160,0.160,3326339\n"
                         "-0.017,-0.007,1.011,0.038,-0.160,0.160,3326345\n"
                         "-0.017,-0.007,1.012,0.114,-0.122,0.153,3326351\n"
                         "-0.017,-0.007\n");
  auto f = rtklibexplorer_format();
  expect_input_error([&] { io::read_csv_imu(p, f); }, {"w.csv:1", "expected 7 fields, found 6"});
  f.skip_malformed_lines = true;
  const auto data = io::read_csv_imu(p, f);
  EXPECT_EQ(data.samples.size(), 2u);
  EXPECT_EQ(data.report.skipped_lines, 2u);
  EXPECT_EQ(data.report.skipped_line_numbers, (std::vector<std::size_t>{1, 4}));
}

TEST(CsvImuBadInput, FilesFormatsAndValues) {
  TempDir d;
  const auto f = rtklibexplorer_format();
  expect_input_error([&] { io::read_csv_imu(d.path() / "none.csv", f); },
                     {"none.csv", "no such file"});
  expect_input_error([&] { io::read_csv_imu(d.write("e.csv", ""), f); },
                     {"e.csv", "no IMU records"});
  expect_input_error([&] { io::read_csv_imu(d.write("n.csv", "0,0,1,x,0,0,5\n"), f); },
                     {"n.csv:1", "gyro x", "'x' is not a number"});
  expect_input_error(
      [&] { io::read_csv_imu(d.write("nan.csv", "0,0,1,0,0,0,5\n0,nan,1,0,0,0,6\n"), f); },
      {"nan.csv:2", "accel y"});
  // 3000 deg/s read as rad/s.
  auto rad = f;
  rad.gyro_unit = io::CsvImuFormat::GyroUnit::kRadps;
  expect_input_error([&] { io::read_csv_imu(d.write("r.csv", "0,0,1,0,60,0,5\n"), rad); },
                     {"r.csv:1", "implausible", "gyro_unit 'radps'"});
  auto mps2 = f;
  mps2.accel_unit = io::CsvImuFormat::AccelUnit::kG;
  expect_input_error([&] { io::read_csv_imu(d.write("a.csv", "0,0,60,0,0,0,5\n"), mps2); },
                     {"a.csv:1", "implausible", "accel_unit 'g'"});
  auto perm = f;
  perm.axes = {1, -1, 3};
  expect_input_error([&] { io::read_csv_imu(d.write("p.csv", "0,0,1,0,0,0,5\n"), perm); },
                     {"p.csv", "axes", "permutation"});
  auto kind = f;
  kind.kind = ImuSample::Kind::kIncrement;
  expect_input_error([&] { io::read_csv_imu(d.write("k.csv", "0,0,1,0,0,0,5\n"), kind); },
                     {"k.csv", "increment"});
  auto same = f;
  same.time_column = 0;
  expect_input_error([&] { io::read_csv_imu(d.write("c.csv", "0,0,1,0,0,0,5\n"), same); },
                     {"c.csv", "7 different columns"});
  auto tag = f;
  tag.time_source = io::CsvImuFormat::TimeSource::kRtklibTag;
  expect_input_error([&] { io::read_csv_imu(d.write("t.csv", "0,0,1,0,0,0,5\n"), tag); },
                     {"t.csv.tag", "no such file"});
  d.write("big.csv.tag", tag_bytes(1, 0.0, {{1, 10}, {2, 5000}}));
  expect_input_error([&] { io::read_csv_imu(d.write("big.csv", "0,0,1,0,0,0,5\n"), tag); },
                     {"big.csv.tag", "byte 5000", "not this file's tag file"});
  d.write("one.csv.tag", tag_bytes(1, 0.0, {{1, 14}}));
  expect_input_error([&] { io::read_csv_imu(d.write("one.csv", "0,0,1,0,0,0,5\n"), tag); },
                     {"one.csv.tag", "cannot fit"});
  // Ticks in us configured as ms: a clock 1000 times too fast.
  d.write("us.csv.tag", tag_bytes(1, 0.0, {{10, 15}, {20, 30}, {30, 45}}));
  expect_input_error(
      [&] {
        io::read_csv_imu(
            d.write("us.csv", "0,0,1,0,0,0,10000\n0,0,1,0,0,0,20000\n0,0,1,0,0,0,30000\n"), tag);
      },
      {"us.csv", "time_unit"});
}

// ---------------------------------------------------------------- axes tokens
TEST(CsvImu, AxisTokens) {
  EXPECT_EQ(io::parse_axis_token("-x"), -1);
  EXPECT_EQ(io::parse_axis_token("+y"), 2);
  EXPECT_EQ(io::parse_axis_token("z"), 3);
  EXPECT_EQ(io::parse_axis_token("w"), 0);
  EXPECT_EQ(io::parse_axis_token("--x"), 0);
  EXPECT_TRUE(io::check_axes({-1, 2, -3}).empty());
  EXPECT_FALSE(io::check_axes({1, 1, 3}).empty());
}

// ---------------------------------------------------------------- data.format files
namespace {
const char* kDriveYaml = R"(
data:
  format: files
  imu:
    path: drive_0708/imu_1934.csv
    format: csv
    csv:
      columns: {accel: [0, 1, 2], gyro: [3, 4, 5], time: 6}
      accel_unit: g
      gyro_unit: dps
      time_unit: ms
      time_source: rtklib_tag
      axes: [-x, y, -z]
  gnss:
    path: drive_0708/gnss_1934_sf.pos
    format: rtklib_pos
    rtklib: {quality_factor: {float: 4}, floor_m: [0.02, 0.02, 0.05]}
  reference:
    path: drive_0708/gnss_1934_sf.pos
    format: rtklib_pos
    rtklib: {keep_quality: [fix]}
)";
}  // namespace

TEST(FilesConfig, ParsesTheSubMapsAndResolvesPathsAgainstTheYamlFolder) {
  const auto c = io::parse_run_config(kDriveYaml, "/some/where/drive.yaml");
  EXPECT_EQ(c.data.format, "files");
  const auto& fc = c.data.files;
  EXPECT_EQ(fc.imu.path, "/some/where/drive_0708/imu_1934.csv");
  EXPECT_EQ(fc.gnss.path, "/some/where/drive_0708/gnss_1934_sf.pos");
  EXPECT_EQ(fc.imu.csv.time_column, 6u);
  EXPECT_EQ(fc.imu.csv.gyro_columns[2], 5u);
  EXPECT_EQ(fc.imu.csv.accel_unit, io::CsvImuFormat::AccelUnit::kG);
  EXPECT_EQ(fc.imu.csv.gyro_unit, io::CsvImuFormat::GyroUnit::kDps);
  EXPECT_DOUBLE_EQ(fc.imu.csv.time_unit_s, 1e-3);
  EXPECT_EQ(fc.imu.csv.time_source, io::CsvImuFormat::TimeSource::kRtklibTag);
  EXPECT_EQ(fc.imu.csv.axes, (std::array<int, 3>{-1, 2, -3}));
  EXPECT_DOUBLE_EQ(fc.gnss.rtklib.quality_factor[2], 4.0);
  EXPECT_DOUBLE_EQ(fc.gnss.rtklib.quality_factor[1], 1.0);
  EXPECT_DOUBLE_EQ(fc.gnss.rtklib.floor_m.z(), 0.05);
  EXPECT_TRUE(fc.reference.rtklib.keep[1]);
  EXPECT_FALSE(fc.reference.rtklib.keep[2]);
  EXPECT_EQ(fc.gps_week, -1);
  // Absolute paths stay as they are.
  const auto abs = io::parse_run_config(
      "data: {format: files, imu: {path: /a/i.csv, format: dkf}, gnss: {path: /b/g.csv, format: "
      "dkf}}\n",
      "rel/c.yaml");
  EXPECT_EQ(abs.data.files.imu.path, "/a/i.csv");
}

TEST(FilesConfig, LoadsTheRealDriveOnOneTimeBase) {
  const auto c =
      io::parse_run_config(kDriveYaml, dkf::test::source_dir() + "/data/rtklibexplorer/drive.yaml");
  io::FilesReport rep;
  const Dataset ds = io::load_files_dataset(c.data.files, &rep);
  EXPECT_EQ(ds.imu.size(), 54860u);
  EXPECT_EQ(ds.gnss.size(), 2197u);
  EXPECT_EQ(ds.reference.size(), 2189u);  // fixes only
  EXPECT_TRUE(ds.reference_has_velocity);
  EXPECT_FALSE(ds.reference_has_attitude);
  EXPECT_DOUBLE_EQ(ds.imu.front().t_s, 0.0);
  EXPECT_DOUBLE_EQ(ds.t0_source_s, rep.t0_gps_s);
  EXPECT_TRUE(rep.imu.tag.used);
  // The GNSS starts 3.4 s before the IMU log (the .pos starts at 19:34:18.499).
  EXPECT_NEAR(ds.gnss.front().t_s, kT0 - ds.t0_source_s, 1e-6);
  EXPECT_NEAR(ds.gnss.front().t_s, -3.4, 0.3);
  // Same result through load_dataset.
  const Dataset ds2 = io::load_dataset(c.data);
  EXPECT_EQ(ds2.imu.size(), ds.imu.size());
}

TEST(FilesConfig, MixesSecondsOfWeekWithDatedTimesWithGpsWeek) {
  TempDir d;
  // The GNSS is dated (week 2374, sow 200000..200002), the IMU gives seconds of week.
  d.write("g.pos", kPosHeader +
                       "2374 200000.000 40.1 -105.1 1600 1 10 0.5 0.5 1 0 0 0 0 0\n"
                       "2374 200002.000 40.1 -105.1 1600 1 10 0.5 0.5 1 0 0 0 0 0\n");
  d.write("i.csv", "199999.5,0,0,0,0,0,-9.8\n200001.5,0,0,0,0,0,-9.8\n");
  const std::string base =
      "data:\n  format: files\n  imu: {path: i.csv, format: csv, csv: {time_base: gps_sow}}\n"
      "  gnss: {path: g.pos}\n";
  const auto yaml = (d.path() / "c.yaml").string();
  expect_input_error([&] { io::load_dataset(io::parse_run_config(base, yaml).data); },
                     {"data.gps_week", "seconds of the GPS week"});
  const auto c = io::parse_run_config(base + "  gps_week: 2374\n", yaml);
  const Dataset ds = io::load_dataset(c.data);
  EXPECT_DOUBLE_EQ(ds.t0_source_s, 2374 * 604800.0 + 199999.5);
  EXPECT_DOUBLE_EQ(ds.gnss.front().t_s, 0.5);
  EXPECT_DOUBLE_EQ(ds.imu.back().t_s, 2.0);
  EXPECT_TRUE(ds.reference.empty());
  // The wrong week: no overlap.
  expect_input_error(
      [&] { io::load_dataset(io::parse_run_config(base + "  gps_week: 2373\n", yaml).data); },
      {"do not overlap", "data.imu", "data.gnss"});
}

TEST(FilesConfigBadInput, KeysUnitsAndCombinations) {
  const auto bad = [](const std::string& yaml, std::initializer_list<std::string> frags) {
    expect_input_error([&] { io::parse_run_config(yaml, "c.yaml"); }, frags);
  };
  const std::string head = "data:\n  format: files\n  gnss: {path: g.pos}\n";
  bad(head + "  imu: {path: i.csv, format: csv, csv: {colums: {}}}\n",
      {"c.yaml:4", "data.imu.csv.colums", "unknown key"});
  bad(head + "  imu: {path: i.csv, format: csv, csv: {accel_unit: gal}}\n",
      {"c.yaml:4", "data.imu.csv.accel_unit", "'gal'"});
  bad(head + "  imu: {path: i.csv, format: csv, csv: {gyro_unit: rpm}}\n",
      {"data.imu.csv.gyro_unit", "'rpm'"});
  bad(head + "  imu: {path: i.csv, format: csv, csv: {time_unit: min}}\n",
      {"data.imu.csv.time_unit", "'min'"});
  bad(head + "  imu: {path: i.csv, format: csv, csv: {axes: [x, x, z]}}\n",
      {"data.imu.csv.axes", "permutation"});
  bad(head + "  imu: {path: i.csv, format: csv, csv: {axes: [x, w, z]}}\n",
      {"data.imu.csv.axes", "'w'"});
  bad(head + "  imu: {path: i.csv, format: csv, csv: {axes: [x, y]}}\n", {"data.imu.csv.axes"});
  bad(head + "  imu: {path: i.csv, format: csv, csv: {kind: increment, accel_unit: g}}\n",
      {"data.imu.csv", "increment"});
  bad(head + "  imu: {path: i.csv, format: csv, csv: {columns: {gyro: [1, 2]}}}\n",
      {"data.imu.csv.columns.gyro", "three"});
  bad(head + "  imu: {path: i.csv, format: csv, csv: {columns: {time: -1}}}\n",
      {"data.imu.csv.columns.time", "whole number"});
  bad(head + "  imu: {path: i.csv, format: csv, csv: {tag_path: x.tag}}\n",
      {"data.imu.csv.tag_path", "rtklib_tag"});
  bad(head + "  imu: {path: i.csv, format: csv, csv: {delimiter: '#'}}\n",
      {"data.imu.csv.delimiter", "'#'"});
  bad(head + "  imu: {path: i.csv, format: csv}\n", {"data.imu.csv", "needs the csv map"});
  bad(head + "  imu: {path: i.csv, format: xsens}\n", {"data.imu.format", "'xsens'"});
  bad(head + "  imu: {format: dkf}\n", {"data.imu.path", "missing"});
  bad("data:\n  format: files\n  imu: {path: i.csv, format: dkf}\n", {"data.gnss"});
  bad("data:\n  format: files\n  imu: {path: i.csv, format: dkf}\n  gnss: {path: g.pos, rtklib: "
      "{quality_factor: {fixed: 2}}}\n",
      {"c.yaml:4", "data.gnss.rtklib.quality_factor.fixed", "unknown key"});
  bad("data:\n  format: files\n  imu: {path: i.csv, format: dkf}\n  gnss: {path: g.pos, rtklib: "
      "{quality_factor: {float: -2}}}\n",
      {"data.gnss.rtklib.quality_factor.float", "positive"});
  bad("data:\n  format: files\n  imu: {path: i.csv, format: dkf}\n  gnss: {path: g.pos, rtklib: "
      "{keep_quality: [fix, best]}}\n",
      {"data.gnss.rtklib.keep_quality", "'best'"});
  bad("data:\n  format: files\n  imu: {path: i.csv, format: dkf}\n  gnss: {path: g.pos, format: "
      "dkf, rtklib: {}}\n",
      {"data.gnss.rtklib", "only with"});
  bad("data:\n  format: files\n  imu: {path: i.csv, format: dkf}\n  gnss: {path: g.pos}\n  "
      "reference: {path: r.pos, format: sbet}\n",
      {"data.reference.format", "'sbet'"});
  bad("data:\n  format: files\n  path: x\n  imu: {path: i.csv, format: dkf}\n  gnss: {path: g}\n",
      {"c.yaml:3", "data.path", "not used with data.format files"});
  bad("data:\n  format: kitti_csv\n  imu: {path: i.csv}\n",
      {"data.imu", "only with data.format files"});
  bad(head + "  imu: {path: i.csv, format: dkf}\n  gps_week: 23.5\n", {"data.gps_week", "whole"});
}

TEST(FilesConfigBadInput, DataOptionWithFilesIsAnError) {
  auto c =
      io::parse_run_config(std::string("data:\n  format: files\n  imu: {path: i.csv, format: dkf}\n"
                                       "  gnss: {path: g.pos}\n"),
                           "c.yaml");
  c.data.path = "somewhere";
  expect_input_error([&] { io::load_dataset(c.data); }, {"--data", "data.format files"});
}

TEST(FilesConfig, TheShippedDriveConfigurationLoads) {
  const auto c =
      io::load_run_config(dkf::test::source_dir() + "/data/rtklibexplorer/drive_0708.yaml");
  const Dataset ds = io::load_dataset(c.data);
  EXPECT_EQ(ds.imu.size(), 54860u);
  EXPECT_EQ(ds.gnss.size(), 2197u);
  EXPECT_EQ(ds.reference.size(), 2189u);
  EXPECT_FALSE(ds.reference_has_attitude);
}

// ---------------------------------------------------------------- KF-GINS
TEST(Kfgins, ReadsImuIncrementsGnssWithAndWithoutVelocity) {
  TempDir d;
  const auto imu = d.write("imu.txt",
                           "456300.000 1e-4 -2e-4 3e-4 0.01 -0.02 -0.098\n"
                           "456300.005 1.5e-4 -2e-4 3e-4 0.01 -0.02 -0.098\n");
  const auto s = io::read_kfgins_imu(imu);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].kind, ImuSample::Kind::kIncrement);
  EXPECT_DOUBLE_EQ(s[1].t_s, 456300.005);
  EXPECT_DOUBLE_EQ(s[1].gyro_b.x(), 1.5e-4);
  EXPECT_DOUBLE_EQ(s[1].accel_b.z(), -0.098);

  const auto g7 =
      io::read_kfgins_gnss(d.write("g7.txt",
                                   "456300.0 30.4447 114.4718 20.5 0.005 0.004 0.008\n"
                                   "456301.0 30.4448 114.4718 20.6 0.005 0.004 0.008\n"));
  ASSERT_EQ(g7.size(), 2u);
  EXPECT_NEAR(g7[0].lat_rad, 30.4447 * units::kDegToRad, 1e-15);
  EXPECT_DOUBLE_EQ(g7[0].sigma_ned_m.y(), 0.004);
  EXPECT_FALSE(g7[0].has_velocity());
  const auto g13 = io::read_kfgins_gnss(d.write(
      "g13.txt", "456300.0 30.4447 114.4718 20.5 0.005 0.004 0.008 1 2 -0.5 0.1 0.1 0.2\n"));
  EXPECT_TRUE(g13[0].has_velocity());
  EXPECT_DOUBLE_EQ(g13[0].v_n.z(), -0.5);
  EXPECT_DOUBLE_EQ(g13[0].sigma_v_mps.z(), 0.2);
}

TEST(Kfgins, NavWithAndWithoutWeekAndAttitude) {
  TempDir d;
  const auto n11 = io::read_kfgins_nav(
      d.write("n11.nav", "2017 456300.000 30.444 114.471 20.5 1 2 3 1.5 -2.5 170.0\n"));
  EXPECT_TRUE(n11.has_week);
  EXPECT_DOUBLE_EQ(n11.states[0].t_s, 2017 * 604800.0 + 456300.0);
  EXPECT_DOUBLE_EQ(n11.states[0].v_n.z(), 3.0);
  const Matrix3d C = dcm_from_euler(Vector3d(1.5, -2.5, 170.0) * units::kDegToRad);
  EXPECT_TRUE(n11.states[0].C_bn().isApprox(C, 1e-12));
  const Vector3d rpy = n11.states[0].rpy() * units::kRadToDeg;
  EXPECT_NEAR(rpy.x(), 1.5, 1e-9);
  EXPECT_NEAR(rpy.y(), -2.5, 1e-9);
  EXPECT_NEAR(rpy.z(), 170.0, 1e-9);
  const auto n10 =
      io::read_kfgins_nav(d.write("n10.nav",
                                  "# truth\n456300.000 30.444 114.471 20.5 1 2 3 1.5 -2.5 -170.0\n"
                                  "456300.005 30.444 114.471 20.5 1 2 3 1.5 -2.5 -170.0\n"));
  EXPECT_FALSE(n10.has_week);
  EXPECT_DOUBLE_EQ(n10.states[1].t_s, 456300.005);
}

TEST(Kfgins, NavTextRoundTrips) {
  std::vector<NavState> st;
  for (int i = 0; i < 3; ++i) {
    NavState s;
    s.t_s = 0.5 * i;
    s.lat_rad = 0.5313 + 1e-8 * i;
    s.lon_rad = 1.9979;
    s.h_m = 20.123456;
    s.v_n = Vector3d(10.12345, -3.5, 0.25);
    s.q_bn = Quaterniond(dcm_from_euler(Vector3d(0.01, -0.02, 2.9)));
    st.push_back(s);
  }
  TempDir d;
  // Origin on GPST: week 2017, sow 604799.75: the records cross into week 2018.
  const double origin = 2017 * 604800.0 + 604799.75;
  const auto p = d.write("r.nav", io::kfgins_nav_text(st, origin));
  const auto back = io::read_kfgins_nav(p);
  ASSERT_TRUE(back.has_week);
  ASSERT_EQ(back.states.size(), 3u);
  const std::string text = io::read_file(p);
  EXPECT_EQ(text.rfind("2017 604799.750000 30.", 0), 0u);
  EXPECT_NE(text.find("\n2018 0.250000 "), std::string::npos);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(back.states[i].t_s - origin, st[i].t_s, 1e-6);
    EXPECT_NEAR(back.states[i].lat_rad, st[i].lat_rad, 1e-9 * units::kDegToRad);
    EXPECT_NEAR(back.states[i].h_m, st[i].h_m, 1e-4);
    EXPECT_NEAR(back.states[i].v_n.x(), st[i].v_n.x(), 1e-4);
    EXPECT_NEAR(back.states[i].q_bn.angularDistance(st[i].q_bn), 0.0, 2e-5 * units::kDegToRad);
  }
  // No GPST: week 0 and the data set's own t.
  const std::string local = io::kfgins_nav_text(st, std::nullopt);
  EXPECT_EQ(local.rfind("0 0.000000 ", 0), 0u);
}

TEST(KfginsBadInput, EveryReader) {
  TempDir d;
  expect_input_error([&] { io::read_kfgins_imu(d.path() / "none.txt"); },
                     {"none.txt", "no such file"});
  expect_input_error([&] { io::read_kfgins_imu(d.write("e.txt", "")); },
                     {"e.txt", "no IMU records"});
  expect_input_error([&] { io::read_kfgins_imu(d.write("f.txt", "1 0 0 0 0 0 0\n2 0 0 0 0 0\n")); },
                     {"f.txt:2", "expected 7 values, found 6"});
  expect_input_error([&] { io::read_kfgins_imu(d.write("n.txt", "1 0 0 x 0 0 0\n")); },
                     {"n.txt:1", "'x' is not a number"});
  expect_input_error([&] { io::read_kfgins_imu(d.write("nan.txt", "1 0 0 nan 0 0 0\n")); },
                     {"nan.txt:1"});
  expect_input_error([&] { io::read_kfgins_imu(d.write("w.txt", "604800 0 0 0 0 0 0\n")); },
                     {"w.txt:1", "second of the GPS week"});
  // Rates in deg/s given as increments: 30 rad over 5 ms.
  expect_input_error(
      [&] { io::read_kfgins_imu(d.write("r.txt", "1 0 0 0 0 0 0\n1.005 0.3 0 0 0 0 0\n")); },
      {"r.txt:2", "implausible"});
  expect_input_error([&] { io::read_kfgins_gnss(d.write("ge.txt", "\n")); }, {"ge.txt", "no GNSS"});
  expect_input_error([&] { io::read_kfgins_gnss(d.write("gf.txt", "1 30 114 20 0.1 0.1\n")); },
                     {"gf.txt:1", "expected 7 values, found 6"});
  expect_input_error([&] { io::read_kfgins_gnss(d.write("gl.txt", "1 95 114 20 0.1 0.1 0.1\n")); },
                     {"gl.txt:1", "latitude 95"});
  expect_input_error([&] { io::read_kfgins_gnss(d.write("gs.txt", "1 30 114 20 0.1 0 0.1\n")); },
                     {"gs.txt:1", "std_e"});
  expect_input_error(
      [&] {
        io::read_kfgins_gnss(
            d.write("gt.txt", "2 30 114 20 0.1 0.1 0.1\n1 30 114 20 0.1 0.1 0.1\n"));
      },
      {"gt.txt:2", "not after"});
  expect_input_error([&] { io::read_kfgins_nav(d.write("ne.txt", "")); },
                     {"ne.txt", "no navigation"});
  expect_input_error([&] { io::read_kfgins_nav(d.write("nf.txt", "1 30 114 20 0 0 0 0 0\n")); },
                     {"nf.txt:1", "expected 11 values", "found 9"});
  expect_input_error(
      [&] {
        io::read_kfgins_nav(
            d.write("nm.txt", "1 30 114 20 0 0 0 0 0 0\n2 2 30 114 20 0 0 0 0 0 0\n"));
      },
      {"nm.txt:2", "expected 10 values, found 11"});
  expect_input_error(
      [&] { io::read_kfgins_nav(d.write("nw.txt", "20.5 1 30 114 20 0 0 0 0 0 0\n")); },
      {"nw.txt:1", "GPS week 20.5"});
  expect_input_error([&] { io::read_kfgins_nav(d.write("na.txt", "1 30 114 20 0 0 0 0 0 400\n")); },
                     {"na.txt:1", "360 deg"});
  expect_input_error([&] { io::read_kfgins_nav(d.write("nl.txt", "1 30 514 20 0 0 0 0 0 0\n")); },
                     {"nl.txt:1", "longitude 514"});
}

TEST(FilesConfig, KfginsStreamsOnSecondsOfWeekAndMixedWithAWeek) {
  TempDir d;
  d.write("imu.txt",
          "100.000 0 0 0 0 0 -0.049\n100.005 0 0 0 0 0 -0.049\n101.0 0 0 0 0 0 -0.049\n");
  d.write("gnss.txt", "100.5 30.4 114.4 20 0.1 0.1 0.2\n");
  d.write("truth10.nav", "100.0 30.4 114.4 20 0 0 0 0 0 10\n101.0 30.4 114.4 20 0 0 0 0 0 10\n");
  d.write("truth11.nav", "2017 100.0 30.4 114.4 20 0 0 0 0 0 10\n");
  const auto yaml = (d.path() / "k.yaml").string();
  const std::string head =
      "data:\n  format: files\n  imu: {path: imu.txt, format: kfgins}\n  gnss: {path: gnss.txt, "
      "format: kfgins}\n";
  const Dataset ds = io::load_dataset(
      io::parse_run_config(head + "  reference: {path: truth10.nav, format: kfgins_nav}\n", yaml)
          .data);
  EXPECT_DOUBLE_EQ(ds.t0_source_s, 100.0);
  EXPECT_DOUBLE_EQ(ds.gnss[0].t_s, 0.5);
  EXPECT_DOUBLE_EQ(ds.reference[1].t_s, 1.0);
  EXPECT_TRUE(ds.reference_has_attitude);
  EXPECT_EQ(ds.imu[1].kind, ImuSample::Kind::kIncrement);
  const std::string with11 = head + "  reference: {path: truth11.nav, format: kfgins_nav}\n";
  expect_input_error([&] { io::load_dataset(io::parse_run_config(with11, yaml).data); },
                     {"data.gps_week"});
  const Dataset ds2 =
      io::load_dataset(io::parse_run_config(with11 + "  gps_week: 2017\n", yaml).data);
  EXPECT_DOUBLE_EQ(ds2.t0_source_s, 2017 * 604800.0 + 100.0);
  EXPECT_DOUBLE_EQ(ds2.reference[0].t_s, 0.0);
}
