#include <gtest/gtest.h>

#include "common/units.hpp"
#include "io/formats/dkf_csv.hpp"
#include "test_util.hpp"

using namespace dkf;
using dkf::test::expect_input_error;
using dkf::test::TempDir;

TEST(DkfCsv, WriteThenReadRoundTrips) {
  Dataset ds;
  ds.name = "roundtrip";
  for (int i = 0; i < 5; ++i) {
    ds.imu.push_back({0.01 * i, ImuSample::Kind::kIncrement, Vector3d(1e-4, -2e-4, 3e-4) * i,
                      Vector3d(0.01, 0, -0.098)});
    GnssFix f;
    f.t_s = 0.01 * i;
    f.lat_rad = 0.85 + 1e-7 * i;
    f.lon_rad = 0.15;
    f.h_m = 100.0 + i;
    f.sigma_ned_m = Vector3d(0.1, 0.2, 0.3);
    ds.gnss.push_back(f);
    NavState s;
    s.t_s = f.t_s;
    s.lat_rad = f.lat_rad;
    s.lon_rad = f.lon_rad;
    s.h_m = f.h_m;
    s.v_n = Vector3d(1, 2, 3);
    s.q_bn = Quaterniond(dcm_from_euler(Vector3d(0.1, -0.2, 2.5)));
    ds.reference.push_back(s);
  }
  TempDir d;
  io::write_dataset_csv(ds, d.path());
  const Dataset back = io::read_dataset_csv(d.path());
  ASSERT_EQ(back.imu.size(), 5u);
  EXPECT_EQ(back.imu[3].kind, ImuSample::Kind::kIncrement);
  EXPECT_DOUBLE_EQ(back.imu[3].gyro_b.y(), ds.imu[3].gyro_b.y());
  EXPECT_NEAR(back.gnss[4].lat_rad, ds.gnss[4].lat_rad, 1e-15);
  EXPECT_NEAR(back.gnss[4].sigma_ned_m.z(), 0.3, 1e-12);
  EXPECT_NEAR(back.reference[2].rpy().z(), 2.5, 1e-10);
  EXPECT_NEAR(back.reference[2].v_n.y(), 2.0, 1e-12);
}

TEST(DkfCsvBadInput, EachClassNamesFileAndLine) {
  TempDir d;
  const std::string gh = "t_s,lat_deg,lon_deg,h_m,sigma_n_m,sigma_e_m,sigma_d_m\n";
  auto p = d.write("g1.csv", gh + "0,48.9,8.4,100,0.1,0.1,-0.2\n");
  expect_input_error([&] { io::read_gnss_csv(p); }, {"g1.csv:2", "sigma_d_m", "positive"});
  p = d.write("g2.csv", gh + "0,48.9,8.4,100,0.1,0.1,0.2\n0,48.9,8.4,100,0.1,0.1,0.2\n");
  expect_input_error([&] { io::read_gnss_csv(p); }, {"g2.csv:3", "not after"});
  p = d.write("g3.csv", gh + "0,48.9,8.4,100,0.1,0.1\n");
  expect_input_error([&] { io::read_gnss_csv(p); }, {"g3.csv:2", "expected 7 values, found 6"});
  p = d.write("g4.csv", gh + "0,48.9,east,100,0.1,0.1,0.2\n");
  expect_input_error([&] { io::read_gnss_csv(p); }, {"g4.csv:2", "'east' is not a number"});
  p = d.write("i1.csv", "t_s,a,b\n0,1,2\n");
  expect_input_error([&] { io::read_imu_csv(p); }, {"i1.csv", "neither rates"});
  p = d.write("i2.csv",
              "t_s,wx_radps,wy_radps,wz_radps,ax_mps2,ay_mps2,az_mps2\n0,0,0,100,0,0,-9.8\n");
  expect_input_error([&] { io::read_imu_csv(p); }, {"i2.csv:2", "implausible"});
  expect_input_error([&] { io::read_dataset_csv(d.path() / "nothing"); },
                     {"nothing", "no such folder"});
}
