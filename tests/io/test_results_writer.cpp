#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "io/results_writer.hpp"
#include "io/text_reader.hpp"
#include "test_util.hpp"

using namespace dkf;

TEST(ResultsWriter, WritesEveryFileWithOutagesAsSeparateGisFeatures) {
  eval::JobResult r;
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
  dkf::test::TempDir d;
  io::RunDescription desc;
  desc.dataset = "a & b <drive>";
  io::write_results(d.path(), r, desc);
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
