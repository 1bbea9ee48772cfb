// The file formats as record streams (io/formats/stream_sources.hpp) give the job exactly what the
// whole-file readers give it: the same epochs, the same totals.
#include <gtest/gtest.h>

#include <fstream>

#include "app/config/config.hpp"
#include "app/data/load_dataset.hpp"
#include "io/common/text_reader.hpp"
#include "io/formats/dataset_source.hpp"
#include "io/formats/dkf_csv.hpp"
#include "io/formats/kitti.hpp"
#include "io/formats/stream_sources.hpp"
#include "pipeline/job.hpp"
#include "pipeline/run.hpp"
#include "test_util.hpp"

using namespace dkf;

namespace {

struct Streamed {
  pipeline::SourcePlan plan;
  pipeline::JobResult res;
  std::vector<filter::EpochRecord> records;
  std::vector<pipeline::EpochError> errors;
};

Streamed stream(const io::SourceOpener& open, const pipeline::Options& o,
                const eval::StudyPlan& study) {
  Streamed s;
  s.plan = pipeline::scan_source(*open(true), o);
  auto src = open(false);
  s.res = pipeline::run(*src, s.plan, o, study,
                        [&s](const filter::EpochRecord& r, const pipeline::EpochError& e) {
                          s.records.push_back(r);
                          s.errors.push_back(e);
                        });
  return s;
}

void expect_same(const Streamed& s, const pipeline::JobResult& whole) {
  ASSERT_EQ(s.records.size(), whole.records.size());
  for (std::size_t i = 0; i < s.records.size(); ++i) {
    ASSERT_EQ(s.records[i].t_s, whole.records[i].t_s) << i;
    ASSERT_EQ(s.records[i].nav.lat_rad, whole.records[i].nav.lat_rad) << i;
    ASSERT_EQ(s.records[i].nav.h_m, whole.records[i].nav.h_m) << i;
    ASSERT_EQ(s.errors[i].valid, whole.errors[i].valid) << i;
    ASSERT_EQ(s.errors[i].pos_ned_m, whole.errors[i].pos_ned_m) << i;
  }
  EXPECT_EQ(s.res.stats.gnss_used, whole.stats.gnss_used);
  EXPECT_EQ(s.res.rmse_horiz_with_gnss_m, whole.rmse_horiz_with_gnss_m);
  ASSERT_EQ(s.res.study.size(), whole.study.size());
  for (std::size_t i = 0; i < s.res.study.size(); ++i)
    EXPECT_EQ(s.res.study[i].horiz_end_m, whole.study[i].horiz_end_m);
  EXPECT_EQ(s.res.odometry.has_value(), whole.odometry.has_value());
  if (s.res.odometry && whole.odometry) {
    EXPECT_EQ(s.res.odometry->result.t_rel_pct, whole.odometry->result.t_rel_pct);
  }
}

}  // namespace

TEST(StreamSources, KittiCsvStreamedEqualsTheWholeFile) {
  // The first 90 s of drive 0034's 100 Hz stream (its first backward time tags included).
  const std::string root = dkf::test::source_dir();
  app::RunConfig cfg = app::load_run_config(root + "/config/kitti_0034_100hz.yaml");
  const std::string text = io::read_file(root + "/" + cfg.data.path.string());
  std::size_t pos = 0;
  for (int i = 0; i < 9000 && pos != std::string::npos; ++i) pos = text.find('\n', pos + 1);
  dkf::test::TempDir d;
  const auto file = d.path() / "short.csv";
  std::ofstream(file) << text.substr(0, pos + 1);
  cfg.data.path = file;
  const Dataset ds = app::load_dataset(cfg);
  const eval::StudyPlan study{true, {10.0}, 3, 20.0, 0.0, {}};
  const pipeline::JobResult whole = pipeline::run_in_memory(ds, cfg.run, study);
  const io::SourceOpener open = app::stream_opener(cfg);
  ASSERT_TRUE(open);
  const Streamed s = stream(open, cfg.run, study);
  EXPECT_EQ(s.plan.imu_records, ds.imu.size());
  EXPECT_EQ(s.plan.gnss_fixes, ds.gnss.size());
  EXPECT_EQ(s.plan.reference_states, ds.reference.size());
  EXPECT_EQ(s.plan.time_report.kept_records, whole.time_report.kept_records);
  EXPECT_EQ(open(false)->info().t0_source_s, ds.t0_source_s);
  EXPECT_EQ(s.res.study.size(), 3u);
  expect_same(s, whole);
}

TEST(StreamSources, DkfCsvStreamedEqualsTheWholeFolder) {
  const std::string root = dkf::test::source_dir();
  app::RunConfig cfg = app::load_run_config(root + "/config/kitti_0034_10hz.yaml");
  cfg.data.path = root + "/" + cfg.data.path.string();
  Dataset ds = app::load_dataset(cfg);
  dkf::test::TempDir d;
  io::write_dataset_csv(ds, d.path());
  io::DataConfig dc;
  dc.format = "dkf_csv";
  dc.path = d.path();
  const Dataset back = app::load_dataset(app::default_run_config(), dc);
  const eval::StudyPlan study{true, {10.0, 20.0}, 2, 30.0, 0.0, {}};
  const pipeline::JobResult whole = pipeline::run_in_memory(back, cfg.run, study);
  const io::SourceOpener open = app::stream_opener(app::default_run_config(), dc);
  ASSERT_TRUE(open);
  expect_same(stream(open, cfg.run, study), whole);
  EXPECT_FALSE(whole.study.empty());
}

TEST(StreamSources, FormatsThatNeedTheWholeDataSetAreNotStreamed) {
  app::RunConfig c;
  c.data.format = "kitti_csv";
  c.data.path = "x.csv";
  c.align.mounting = pipeline::PrepareOptions::Mounting::kEstimate;
  EXPECT_FALSE(app::stream_opener(c));
  c.align = {};
  EXPECT_TRUE(app::stream_opener(c));
  c.data.format = "kitti_oxts";
  EXPECT_FALSE(app::stream_opener(c));
}
