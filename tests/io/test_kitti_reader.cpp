#include <fmt/format.h>
#include <gtest/gtest.h>

#include "common/units.hpp"
#include "io/common/text_reader.hpp"
#include "io/formats/kitti.hpp"
#include "test_util.hpp"

using namespace dkf;
using dkf::test::expect_input_error;
using dkf::test::TempDir;

namespace {

const std::string kDrive =
    dkf::test::source_dir() + "/data/kitti/raw_sync/2011_10_03_drive_0034_oxts";

/// A copy of the first n frames of drive 0034 into a temporary oxts folder.
void copy_frames(const TempDir& d, int n) {
  const std::string ts = io::read_file(kDrive + "/timestamps.txt");
  const auto lines = io::split_lines(ts);
  std::string head;
  for (int i = 0; i < n; ++i) head += std::string(lines[static_cast<std::size_t>(i)]) + "\n";
  d.write("oxts/timestamps.txt", head);
  for (int i = 0; i < n; ++i) {
    const std::string name = fmt::format("{:010d}.txt", i);
    d.write("oxts/data/" + name, io::read_file(kDrive + "/data/" + name));
  }
}

}  // namespace

TEST(KittiOxts, ReadsTheEmbeddedDriveWithFramesConverted) {
  const Dataset ds = io::read_kitti_oxts(kDrive, {});
  ASSERT_EQ(ds.imu.size(), 4663u);
  ASSERT_EQ(ds.gnss.size(), 4663u);
  EXPECT_NEAR(ds.reference[0].lat_rad * units::kRadToDeg, 48.987607723096, 1e-12);
  // First frame: az = +10.31 m/s^2 up in KITTI's FLU body frame is -10.31 in FRD.
  EXPECT_NEAR(ds.imu[0].accel_b.z(), -10.309924997089, 1e-12);
  EXPECT_NEAR(ds.imu[0].gyro_b.y(), -0.0052797472821115, 1e-15);
  // KITTI yaw 0.94 rad counter-clockwise from east is a NED heading of 90 - 53.9 = 36.1 deg.
  EXPECT_NEAR(ds.reference[0].rpy().z(), M_PI / 2 - 0.9414393267949, 1e-9);
  // Velocity: vn = 12.009, ve = 8.73, vu = 0.198 -> NED (12.009, 8.73, -0.198).
  EXPECT_NEAR(ds.reference[0].v_n.z(), -0.1984222027189, 1e-12);
  EXPECT_NEAR(ds.imu[2].t_s, 0.210006358, 1e-6);
  EXPECT_NEAR(ds.gnss[0].sigma_ned_m.x(), 0.3, 1e-12);  // pos_accuracy 0.156 floored at 0.3
}

TEST(KittiOxts, AcceptsTheDriveFolderAboveOxts) {
  TempDir d;
  copy_frames(d, 3);
  EXPECT_EQ(io::read_kitti_oxts(d.path(), {}).imu.size(), 3u);
  EXPECT_EQ(io::read_kitti_oxts(d.path() / "oxts", {}).imu.size(), 3u);
}

TEST(KittiOxts, AttitudeConversionMatchesAHandWorkedCase) {
  // Level, KITTI yaw = 0 (facing east): FRD x points east, y south, z down.
  const Matrix3d C = io::kitti_attitude_to_q_bn(0, 0, 0).toRotationMatrix();
  EXPECT_NEAR((C * Vector3d::UnitX() - Vector3d(0, 1, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((C * Vector3d::UnitY() - Vector3d(-1, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((C * Vector3d::UnitZ() - Vector3d(0, 0, 1)).norm(), 0.0, 1e-15);
  // KITTI pitch positive = front down is NED pitch negative (nose down).
  EXPECT_NEAR(euler_from_dcm(io::kitti_attitude_to_q_bn(0, 0.1, 0).toRotationMatrix()).y(), -0.1,
              1e-12);
  // KITTI roll positive = left side up is NED roll positive (right wing down).
  EXPECT_NEAR(euler_from_dcm(io::kitti_attitude_to_q_bn(0.1, 0, 0).toRotationMatrix()).x(), 0.1,
              1e-12);
}

TEST(KittiOxts, WindowsLineEndingsAreAccepted) {
  TempDir d;
  copy_frames(d, 2);
  std::string ts = io::read_file(d.path() / "oxts/timestamps.txt");
  std::string crlf;
  for (char c : ts) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  d.write("oxts/timestamps.txt", crlf);
  const std::string f0 = io::read_file(d.path() / "oxts/data/0000000000.txt");
  d.write("oxts/data/0000000000.txt", f0.substr(0, f0.size() - 1) + "\r\n");
  const Dataset ds = io::read_kitti_oxts(d.path() / "oxts", {});
  EXPECT_EQ(ds.imu.size(), 2u);
  EXPECT_NEAR(ds.imu[0].accel_b.z(), -10.309924997089, 1e-12);
}

TEST(KittiOxtsBadInput, MissingFolder) {
  expect_input_error([] { io::read_kitti_oxts("/nonexistent/drive", {}); },
                     {"/nonexistent/drive", "no such folder"});
}

TEST(KittiOxtsBadInput, FolderWithoutOxtsLayout) {
  TempDir d;
  d.write("readme.txt", "x");
  expect_input_error([&] { io::read_kitti_oxts(d.path(), {}); },
                     {d.path().string(), "not a KITTI oxts folder"});
}

TEST(KittiOxtsBadInput, EmptyTimestamps) {
  TempDir d;
  d.write("oxts/timestamps.txt", "");
  d.write("oxts/data/.keep", "");
  expect_input_error([&] { io::read_kitti_oxts(d.path(), {}); }, {"timestamps.txt", "empty file"});
}

TEST(KittiOxtsBadInput, MalformedTimestampNamesLine) {
  TempDir d;
  copy_frames(d, 3);
  d.write("oxts/timestamps.txt",
          "2011-10-03 13:55:41.717862376\n2011-10-03 13:5x:41.817892176\n2011-10-03 13:55:41.9\n");
  expect_input_error([&] { io::read_kitti_oxts(d.path(), {}); }, {"timestamps.txt:2", "minute"});
}

TEST(KittiOxtsBadInput, WrongNumberOfValuesNamesFileAndCount) {
  TempDir d;
  copy_frames(d, 3);
  std::string f1 = io::read_file(d.path() / "oxts/data/0000000001.txt");
  f1 = f1.substr(0, f1.rfind(' '));  // truncated line: 29 values
  d.write("oxts/data/0000000001.txt", f1);
  expect_input_error([&] { io::read_kitti_oxts(d.path(), {}); },
                     {"0000000001.txt:1", "expected 30 values, found 29"});
}

TEST(KittiOxtsBadInput, NonNumericNaNAndInf) {
  for (const std::string bad : {"abc", "nan", "inf", "1.2.3"}) {
    TempDir d;
    copy_frames(d, 2);
    std::string f = io::read_file(d.path() / "oxts/data/0000000001.txt");
    f.replace(0, f.find(' '), bad);
    d.write("oxts/data/0000000001.txt", f);
    expect_input_error([&] { io::read_kitti_oxts(d.path(), {}); },
                       {"0000000001.txt:1", "column '#1'"});
  }
}

TEST(KittiOxtsBadInput, LatitudeOutOfRange) {
  TempDir d;
  copy_frames(d, 2);
  std::string f = io::read_file(d.path() / "oxts/data/0000000001.txt");
  f.replace(0, f.find(' '), "95.0");
  d.write("oxts/data/0000000001.txt", f);
  expect_input_error([&] { io::read_kitti_oxts(d.path(), {}); },
                     {"0000000001.txt:1", "latitude 95"});
}

TEST(KittiOxtsBadInput, NegativePosAccuracy) {
  TempDir d;
  copy_frames(d, 2);
  std::string f = io::read_file(d.path() / "oxts/data/0000000001.txt");
  auto fields = io::split_fields(f, ' ');
  std::string out;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    // Appended piecewise: GCC 12's -Wrestrict misfires on const char* + std::string&& here.
    if (i > 0) out += ' ';
    out += i == 23 ? std::string("-0.2") : std::string(fields[i]);
  }
  d.write("oxts/data/0000000001.txt", out + "\n");
  expect_input_error([&] { io::read_kitti_oxts(d.path(), {}); },
                     {"0000000001.txt:1", "pos_accuracy"});
}

TEST(KittiOxtsBadInput, MissingAndSurplusDataFiles) {
  {
    TempDir d;
    copy_frames(d, 3);
    std::filesystem::remove(d.path() / "oxts/data/0000000002.txt");
    expect_input_error([&] { io::read_kitti_oxts(d.path(), {}); }, {"0000000002.txt", "missing"});
  }
  {
    TempDir d;
    copy_frames(d, 3);
    d.write("oxts/data/0000000003.txt", io::read_file(d.path() / "oxts/data/0000000002.txt"));
    expect_input_error([&] { io::read_kitti_oxts(d.path(), {}); },
                       {"more data files than the 3 lines"});
  }
}

// A timestamp going backwards is screened, not refused (tests/io/test_kitti_screening.cpp).
TEST(KittiOxts, TimestampGoingBackwardsIsKeptForTheScreen) {
  TempDir d;
  copy_frames(d, 3);
  d.write("oxts/timestamps.txt",
          "2011-10-03 13:55:41.717862376\n2011-10-03 13:55:41.817892176\n2011-10-03 13:55:41.8\n");
  const Dataset ds = io::read_kitti_oxts(d.path(), {});
  EXPECT_EQ(ds.imu.size(), 3u);
  EXPECT_EQ(ds.reference.size(), 2u);
  EXPECT_EQ(ds.gnss.size(), 2u);
}

TEST(KittiCsv, ReadsThe100HzStreamAndKeepsItsGlitchesForTheScreen) {
  const Dataset ds = io::read_kitti_csv(
      dkf::test::source_dir() + "/data/kitti/extract_100hz/2011_10_03_drive_0034_extract.csv", {});
  EXPECT_EQ(ds.imu.size(), 47945u);  // every row, duplicates and backward steps included
  // Reference and GNSS are strictly increasing (out-of-order duplicates skipped there).
  for (std::size_t i = 1; i < ds.reference.size(); ++i)
    ASSERT_GT(ds.reference[i].t_s, ds.reference[i - 1].t_s);
  // About 10 Hz GNSS over 484 s.
  EXPECT_NEAR(static_cast<double>(ds.gnss.size()), 4840.0, 60.0);
}

TEST(KittiCsvBadInput, MissingColumnWrongFieldCountAndEmpty) {
  TempDir d;
  const std::string header =
      "t_s,time_of_day_s,wx,wy,wz,ax,ay,az,lat_deg,lon_deg,alt_m,roll,pitch,yaw,ve,vn,vu\n";
  const std::string row = "0,50141.28,0,0,0,0,0,9.8,48.98,8.46,120,0,0,0,0,0,0\n";
  auto p = d.write("a.csv", "t_s,wx\n0,1\n");
  expect_input_error([&] { io::read_kitti_csv(p, {}); },
                     {"a.csv", "missing column 'time_of_day_s'"});
  p = d.write("b.csv", "# comment\n" + header + row +
                           "0.01,50141.29,0,0,0,0,0,9.8,48.98,8.46,120,0,0,0,0,0\n");
  expect_input_error([&] { io::read_kitti_csv(p, {}); },
                     {"b.csv:4", "expected 17 values, found 16"});
  p = d.write("c.csv", "");
  expect_input_error([&] { io::read_kitti_csv(p, {}); }, {"c.csv", "empty file"});
  p = d.write("d.csv", header);
  expect_input_error([&] { io::read_kitti_csv(p, {}); }, {"d.csv", "no data rows"});
  p = d.write("e.csv", header + "0,50141.28,0,0,0,0,0,9.8,-91,8.46,120,0,0,0,0,0,0\n");
  expect_input_error([&] { io::read_kitti_csv(p, {}); }, {"e.csv:2", "latitude -91"});
  p = d.write("f.csv", header + "0,50141.28,0,0,0,0,0,9.8,48.98,8.46,120,0,0,0,0,inf,0\n");
  expect_input_error([&] { io::read_kitti_csv(p, {}); }, {"f.csv:2", "not"});
  expect_input_error([&] { io::read_kitti_csv(d.path() / "none.csv", {}); },
                     {"none.csv", "no such file"});
}
