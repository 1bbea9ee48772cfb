#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "io/common/text_reader.hpp"
#include "io/results/results_writer.hpp"
#include "test_util.hpp"

using namespace dkf;

TEST(ResultsWriter, WritesEveryFileWithOutagesAsSeparateGisFeatures) {
  pipeline::JobResult r;
  for (int i = 0; i < 50; ++i) {
    filter::EpochRecord e;
    e.t_s = 0.1 * i;
    e.nav.lat_rad = 0.85 + 1e-7 * i;
    e.nav.lon_rad = 0.15;
    e.in_outage = i >= 20 && i < 30;
    r.records.push_back(e);
  }
  r.errors.resize(r.records.size());
  r.stats.epochs = r.records.size();
  r.configured_outages.push_back({{2.0, 1.0}, 0.0, 0.0, 0.0});  // the features follow the windows
  dkf::test::TempDir d;
  io::RunDescription desc;
  desc.dataset = "a & b <drive>";
  desc.notes = {"IMU mounting estimated", "aligned on the GNSS track"};
  io::write_results(d.path(), r, desc);
  const auto sj = nlohmann::json::parse(io::read_file(d.path() / "summary.json"));
  ASSERT_EQ(sj["data_notes"].size(), 2u);
  EXPECT_EQ(sj["data_notes"][1], "aligned on the GNSS track");
  for (const char* f : {"solution.csv", "biases.csv", "errors.csv", "summary.json", "summary.md",
                        "solution.geojson", "solution.kml"})
    EXPECT_TRUE(std::filesystem::exists(d.path() / f)) << f;
  const auto gj = nlohmann::json::parse(io::read_file(d.path() / "solution.geojson"));
  ASSERT_EQ(gj["features"].size(), 3u);
  EXPECT_EQ(gj["features"][1]["properties"]["kind"], "gnss_outage");
  // The outage line starts at the last epoch before it, so the track is continuous: 1 + 10 points.
  EXPECT_EQ(gj["features"][1]["geometry"]["coordinates"].size(), 11u);
  const std::string kml = io::read_file(d.path() / "solution.kml");
  EXPECT_NE(kml.find("a &amp; b &lt;drive&gt;"), std::string::npos);
  EXPECT_EQ(kml.find("a & b"), std::string::npos);
  std::size_t n = 0;
  for (std::size_t p = kml.find("<Placemark>"); p != std::string::npos;
       p = kml.find("<Placemark>", p + 1))
    ++n;
  EXPECT_EQ(n, 3u);
  // solution.csv header names each column with its unit.
  const std::string sol = io::read_file(d.path() / "solution.csv");
  EXPECT_EQ(sol.rfind("time_s,lat_deg,lon_deg,h_m,vn_mps", 0), 0u);
}

#include "app/config/config.hpp"
#include "common/units.hpp"
#include "io/formats/kfgins.hpp"

TEST(ResultsWriter, KfginsLayoutOnRequestReadsBack) {
  pipeline::JobResult r;
  for (int i = 0; i < 5; ++i) {
    filter::EpochRecord e;
    e.t_s = 0.01 * i;
    e.nav.t_s = e.t_s;
    e.nav.lat_rad = 0.7 + 1e-7 * i;
    e.nav.lon_rad = -1.8;
    e.nav.h_m = 1601.5;
    e.nav.v_n = Vector3d(3.0, -4.0, 0.1);
    e.nav.q_bn = Quaterniond(dcm_from_euler(Vector3d(0.02, -0.01, -2.0)));
    e.bias.b_gyro_b = Vector3d(1.0, -2.0, 3.0) * units::kDegToRad / 3600.0;
    e.bias.b_acc_b = Vector3d(100.0, -50.0, 25.0) * 1e-5;
    r.records.push_back(e);
  }
  r.errors.resize(r.records.size());
  dkf::test::TempDir d;
  io::RunDescription desc;
  io::write_results(d.path(), r, desc);
  EXPECT_FALSE(std::filesystem::exists(d.path() / "NavResult.nav"));  // off by default
  desc.kfgins = true;
  desc.gps_origin_s = 2374 * 604800.0 + 243261.854;
  io::write_results(d.path(), r, desc);
  const io::KfginsNav nav = io::read_kfgins_nav(d.path() / "NavResult.nav");
  ASSERT_TRUE(nav.has_week);
  ASSERT_EQ(nav.states.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(nav.states[i].t_s - *desc.gps_origin_s, r.records[i].t_s, 1e-6);
    EXPECT_NEAR(nav.states[i].lat_rad, r.records[i].nav.lat_rad, 1e-10);
    EXPECT_NEAR(nav.states[i].v_n.y(), -4.0, 1e-4);
    EXPECT_NEAR(nav.states[i].q_bn.angularDistance(r.records[i].nav.q_bn), 0.0, 1e-6);
  }
  const std::string err = io::read_file(d.path() / "ImuErr.txt");
  EXPECT_EQ(err.rfind("243261.854000 1.000000 -2.000000 3.000000 100.0000 -50.0000 25.0000\n", 0),
            0u)
      << err;
  // The key that asks for it.
  EXPECT_TRUE(app::parse_run_config("output: {kfgins: true}\n", "c.yaml").output_kfgins);
  EXPECT_FALSE(app::parse_run_config("output: {dir: x}\n", "c.yaml").output_kfgins);
  dkf::test::expect_input_error(
      [] { app::parse_run_config("output: {kfgins: perhaps}\n", "c.yaml"); },
      {"c.yaml:1", "output.kfgins", "true or false"});
}

#include <set>

#include "io/common/csv_table.hpp"

// On GPS time the solution carries the GPS week and time of week, across a week's end too; every
// CSV file names its time column time_s; summary.json lists exactly the files the folder holds.
TEST(ResultsWriter, GpsWeekAndTimeOfWeekAndTheListOfFilesWritten) {
  pipeline::JobResult r;
  for (int i = 0; i < 4; ++i) {
    filter::EpochRecord e;
    e.t_s = 0.25 * i;
    e.nav.lat_rad = 0.7;
    e.gnss_due = e.gnss_used = true;
    r.records.push_back(e);
  }
  r.errors.resize(r.records.size());
  r.stats.epochs = r.records.size();
  dkf::test::TempDir d;
  io::RunDescription desc;
  desc.gps_origin_s = 2374 * 604800.0 + 604799.5;  // half a second before week 2375 starts
  const std::vector<std::string> files = io::write_results(d.path(), r, desc);
  const io::CsvTable sol = io::read_csv_table(d.path() / "solution.csv");
  const std::size_t cw = sol.col("gps_week"), ct = sol.col("gps_tow_s"), cu = sol.col("utc_unix_s");
  ASSERT_EQ(sol.rows.size(), 4u);
  const int weeks[4] = {2374, 2374, 2375, 2375};
  const double tows[4] = {604799.5, 604799.75, 0.0, 0.25};
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(sol.rows[k][cw], weeks[k]) << k;
    EXPECT_NEAR(sol.rows[k][ct], tows[k], 1e-9) << k;
    // Week 2374 began on 2025-07-06, POSIX 1751760000 s; GPS was 18 s ahead of UTC then.
    EXPECT_NEAR(sol.rows[k][cu], 1751760000.0 + 604799.5 + 0.25 * k - 18.0, 1e-3) << k;
  }
  for (const char* f : {"solution.csv", "biases.csv", "gnss_innovations.csv"})
    EXPECT_EQ(io::read_file(d.path() / f).rfind("time_s,", 0), 0u) << f;
  const auto sj = nlohmann::json::parse(io::read_file(d.path() / "summary.json"));
  std::set<std::string> listed(files.begin(), files.end()), on_disk;
  for (const auto& e : std::filesystem::directory_iterator(d.path()))
    on_disk.insert(e.path().filename().string());
  EXPECT_EQ(listed, on_disk);
  EXPECT_EQ(sj["files"].get<std::vector<std::string>>(), files);
  EXPECT_NE(io::read_file(d.path() / "summary.md").find("Files: solution.csv"), std::string::npos);
}
