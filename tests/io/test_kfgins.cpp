// The KF-GINS text formats: IMU increments, GNSS, navigation results (and the written layout).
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
