// The RTKLIB readers: position solutions (.pos) and binary time-tag files.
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
  // Found by fuzzing (CI, session 5): a count past int's range was cast before it was checked.
  for (const char* ns : {"2.16e9", "1e300", "-3", "10.5"}) {
    const std::string name = fmt::format("ns{}.pos", ns);
    expect_input_error(
        [&] {
          io::read_rtklib_pos(
              d.write(name, kPosHeader + fmt::format("2025/07/08 19:34:18.499 40.1 -105 1600 1 {} "
                                                     "0.5 0.5 1 0 0 0 0 0\n",
                                                     ns)),
              {});
        },
        {name + ":2", "number of satellites"});
  }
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
