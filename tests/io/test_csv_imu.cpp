// The YAML-described CSV IMU reader: units, axes, time bases, the RTKLIB tag-time fit.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>

#include "app/config/config.hpp"
#include "common/units.hpp"
#include "formats_util.hpp"
#include "io/common/text_reader.hpp"
#include "io/formats/csv_imu.hpp"
#include "io/formats/kfgins.hpp"
#include "io/formats/rtklib_pos.hpp"
#include "io/formats/rtklib_timetag.hpp"
#include "test_util.hpp"

using namespace dkf;
using namespace dkf::test::formats;
using dkf::test::expect_input_error;
using dkf::test::TempDir;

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
