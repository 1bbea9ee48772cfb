// GIS outage features follow the configured outage windows, whatever the IMU and GNSS rates: at
// 100 Hz IMU and 10 Hz GNSS the per-epoch in_outage flag is set only at the epochs where a fix was
// due (one in ten), which once split the track into hundreds of two-point pieces.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "app/config/config.hpp"
#include "app/data/load_dataset.hpp"
#include "io/common/text_reader.hpp"
#include "io/results/results_writer.hpp"
#include "io/results/track_writer.hpp"
#include "pipeline/job.hpp"
#include "test_util.hpp"

using namespace dkf;

namespace {

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

}  // namespace

TEST(TrackOutages, OneFeaturePerConfiguredOutageAtHundredHertzImuAndTenHertzGnss) {
  pipeline::JobResult r;
  const std::vector<filter::Outage> windows{{20.0, 10.0}, {50.0, 5.0}};
  for (int i = 0; i < 8000; ++i) {  // 80 s at 100 Hz
    filter::EpochRecord e;
    e.t_s = 0.01 * i;
    e.nav.lat_rad = 0.85 + 1e-8 * i;
    e.nav.lon_rad = 0.15;
    e.gnss_due = i % 10 == 0;  // 10 Hz GNSS
    bool inside = false;
    for (const auto& w : windows) inside = inside || (e.t_s >= w.start_s && e.t_s < w.end_s());
    e.in_outage = e.gnss_due && inside;  // what the runner sets
    r.records.push_back(e);
  }
  for (const auto& w : windows) r.configured_outages.push_back({w, 0.0, 0.0, 0.0});
  r.errors.resize(r.records.size());
  r.stats.epochs = r.records.size();
  dkf::test::TempDir d;
  io::write_results(d.path(), r, {});
  const auto gj = nlohmann::json::parse(io::read_file(d.path() / "solution.geojson"));
  const auto& f = gj["features"];
  ASSERT_EQ(f.size(), 5u);  // gnss, outage, gnss, outage, gnss
  const std::vector<std::string> kinds{"gnss", "gnss_outage", "gnss", "gnss_outage", "gnss"};
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(f[i]["properties"]["kind"], kinds[i]) << i;
  // The 10 s outage: from the last epoch before it (19.99 s) to its last epoch (29.99 s), 1001
  // points; the 5 s one 501.
  EXPECT_NEAR(f[1]["properties"]["start_s"].get<double>(), 19.99, 1e-9);
  EXPECT_NEAR(f[1]["properties"]["end_s"].get<double>(), 29.99, 1e-9);
  EXPECT_EQ(f[1]["geometry"]["coordinates"].size(), 1001u);
  EXPECT_EQ(f[3]["geometry"]["coordinates"].size(), 501u);
  // Continuous: each feature starts where the one before ended.
  for (std::size_t i = 1; i < 5; ++i)
    EXPECT_EQ(f[i]["geometry"]["coordinates"][0], f[i - 1]["geometry"]["coordinates"].back());
  const std::string kml = io::read_file(d.path() / "solution.kml");
  EXPECT_EQ(count_of(kml, "<Placemark>"), 5u);
  EXPECT_EQ(count_of(kml, "<styleUrl>#outage</styleUrl>"), 2u);
}

TEST(TrackOutages, ShippedHundredHertzKittiRunHasOneFeatureEachWay) {
  const std::string root = dkf::test::source_dir();
  app::RunConfig cfg = app::load_run_config(root + "/config/kitti_0034_100hz.yaml");
  cfg.data.path = root + "/" + cfg.data.path.string();
  const Dataset ds = app::load_dataset(cfg);
  ASSERT_EQ(cfg.run.filter.outages.list.size(), 2u);  // [[100, 30], [250, 30]]
  const auto res = pipeline::run_in_memory(ds, cfg.run, {false, {}, 0, 0.0, 0.0, {}});
  dkf::test::TempDir d;
  io::write_results(d.path(), res, {});
  const auto gj = nlohmann::json::parse(io::read_file(d.path() / "solution.geojson"));
  const auto& f = gj["features"];
  ASSERT_EQ(f.size(), 5u);
  EXPECT_EQ(f[1]["properties"]["kind"], "gnss_outage");
  EXPECT_EQ(f[3]["properties"]["kind"], "gnss_outage");
  EXPECT_NEAR(f[1]["properties"]["start_s"].get<double>(), 100.0, 0.02);
  EXPECT_NEAR(f[1]["properties"]["end_s"].get<double>(), 130.0, 0.02);
  EXPECT_NEAR(f[3]["properties"]["start_s"].get<double>(), 250.0, 0.02);
  EXPECT_NEAR(f[3]["properties"]["end_s"].get<double>(), 280.0, 0.02);
  EXPECT_EQ(count_of(io::read_file(d.path() / "solution.kml"), "<Placemark>"), 5u);
}

TEST(TrackOutages, KmlFeatureLongerThanItsMemoryBufferKeepsEveryPointInOrder) {
  // 40000 points in one feature: about 1.8 MB of coordinates, beyond the writer's 1 MiB in memory
  // (the rest goes through a temporary file). The GeoJSON track holds the same points.
  dkf::test::TempDir d;
  io::KmlTrackWriter kml(d.path() / "t.kml", "EKF", "drive", 1);
  io::GeoJsonTrackWriter gj(d.path() / "t.geojson", "EKF", 1);
  const int n = 40000;
  for (int i = 0; i < n; ++i) {
    filter::EpochRecord e;
    e.t_s = 0.01 * i;
    e.nav.lat_rad = 0.85 + 1e-8 * i;
    e.nav.lon_rad = 0.15 + 1e-8 * i;
    kml.add(e, false);
    gj.add(e, false);
  }
  kml.commit();
  gj.commit();
  const std::string text = io::read_file(d.path() / "t.kml");
  const std::size_t begin = text.find("<coordinates>\n");
  const std::size_t end = text.find("</coordinates>");
  ASSERT_NE(begin, std::string::npos);
  ASSERT_NE(end, std::string::npos);
  const std::string coords = text.substr(begin + 14, end - begin - 14);
  EXPECT_GT(coords.size(), std::size_t{1} << 20);
  EXPECT_EQ(count_of(coords, "\n"), static_cast<std::size_t>(n));
  EXPECT_NE(text.find("<name>GNSS 0.0-400.0 s</name>"), std::string::npos);
  // In order: every 9999th point as the GeoJSON writer (which never spills) has it.
  const auto f = nlohmann::json::parse(io::read_file(d.path() / "t.geojson"))["features"];
  ASSERT_EQ(f.size(), 1u);
  std::vector<std::string> lines;
  for (std::size_t at = 0; at < coords.size();) {
    const std::size_t nl = coords.find('\n', at);
    lines.push_back(coords.substr(at, nl - at));
    at = nl + 1;
  }
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < lines.size(); i += 9999) {
    const double lon = f[0]["geometry"]["coordinates"][i][0].get<double>();
    EXPECT_NEAR(std::stod(lines[i].substr(0, lines[i].find(','))), lon, 1e-9) << i;
  }
}
