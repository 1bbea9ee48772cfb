// data.format files: the sub-maps, paths, one time base for all streams, and its errors.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>

#include "app/config/config.hpp"
#include "app/data/load_dataset.hpp"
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
  const auto c = app::parse_run_config(kDriveYaml, "/some/where/drive.yaml");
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
  const auto abs = app::parse_run_config(
      "data: {format: files, imu: {path: /a/i.csv, format: dkf}, gnss: {path: /b/g.csv, format: "
      "dkf}}\n",
      "rel/c.yaml");
  EXPECT_EQ(abs.data.files.imu.path, "/a/i.csv");
}

TEST(FilesConfig, LoadsTheRealDriveOnOneTimeBase) {
  const auto c = app::parse_run_config(kDriveYaml,
                                       dkf::test::source_dir() + "/data/rtklibexplorer/drive.yaml");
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
  const Dataset ds2 = app::load_dataset(c);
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
  expect_input_error([&] { app::load_dataset(app::parse_run_config(base, yaml)); },
                     {"data.gps_week", "seconds of the GPS week"});
  const auto c = app::parse_run_config(base + "  gps_week: 2374\n", yaml);
  const Dataset ds = app::load_dataset(c);
  EXPECT_DOUBLE_EQ(ds.t0_source_s, 2374 * 604800.0 + 199999.5);
  EXPECT_DOUBLE_EQ(ds.gnss.front().t_s, 0.5);
  EXPECT_DOUBLE_EQ(ds.imu.back().t_s, 2.0);
  EXPECT_TRUE(ds.reference.empty());
  // The wrong week: no overlap.
  expect_input_error(
      [&] { app::load_dataset(app::parse_run_config(base + "  gps_week: 2373\n", yaml)); },
      {"do not overlap", "data.imu", "data.gnss"});
}

TEST(FilesConfigBadInput, KeysUnitsAndCombinations) {
  const auto bad = [](const std::string& yaml, std::initializer_list<std::string> frags) {
    expect_input_error([&] { app::parse_run_config(yaml, "c.yaml"); }, frags);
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
  auto c = app::parse_run_config(
      std::string("data:\n  format: files\n  imu: {path: i.csv, format: dkf}\n"
                  "  gnss: {path: g.pos}\n"),
      "c.yaml");
  c.data.path = "somewhere";
  expect_input_error([&] { app::load_dataset(c); }, {"--data", "data.format files"});
}

TEST(FilesConfig, TheShippedDriveConfigurationLoads) {
  const auto c =
      app::load_run_config(dkf::test::source_dir() + "/data/rtklibexplorer/drive_0708.yaml");
  const Dataset ds = app::load_dataset(c);
  EXPECT_EQ(ds.imu.size(), 54860u);
  EXPECT_EQ(ds.gnss.size(), 2197u);
  EXPECT_EQ(ds.reference.size(), 2189u);
  EXPECT_FALSE(ds.reference_has_attitude);
}

// ---------------------------------------------------------------- KF-GINS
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
  const Dataset ds = app::load_dataset(
      app::parse_run_config(head + "  reference: {path: truth10.nav, format: kfgins_nav}\n", yaml));
  EXPECT_DOUBLE_EQ(ds.t0_source_s, 100.0);
  EXPECT_DOUBLE_EQ(ds.gnss[0].t_s, 0.5);
  EXPECT_DOUBLE_EQ(ds.reference[1].t_s, 1.0);
  EXPECT_TRUE(ds.reference_has_attitude);
  EXPECT_EQ(ds.imu[1].kind, ImuSample::Kind::kIncrement);
  const std::string with11 = head + "  reference: {path: truth11.nav, format: kfgins_nav}\n";
  expect_input_error([&] { app::load_dataset(app::parse_run_config(with11, yaml)); },
                     {"data.gps_week"});
  const Dataset ds2 = app::load_dataset(app::parse_run_config(with11 + "  gps_week: 2017\n", yaml));
  EXPECT_DOUBLE_EQ(ds2.t0_source_s, 2017 * 604800.0 + 100.0);
  EXPECT_DOUBLE_EQ(ds2.reference[0].t_s, 0.0);
}
