// The outage study's error curves written as each branch closes (pipeline::OutageOutput into
// io::ResultsWriter::outage_closed) give the outage_curves.csv that the curves kept in the
// JobResult to the end give, while the JobResult then holds none of them.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "app/config/config.hpp"
#include "app/data/load_dataset.hpp"
#include "io/common/text_reader.hpp"
#include "io/formats/stream_sources.hpp"
#include "io/results/results_writer.hpp"
#include "pipeline/run.hpp"
#include "test_util.hpp"

using namespace dkf;
namespace fs = std::filesystem;

namespace streamed_curves {

struct Folder {
  pipeline::JobResult res;
  std::vector<std::size_t> closed;  ///< the windows in the order their branches closed
};

Folder run_to_folder(const app::RunConfig& cfg, const eval::StudyPlan& study, const fs::path& out,
                     bool stream_curves) {
  Folder f;
  const io::SourceOpener open = app::stream_opener(cfg);
  const pipeline::SourcePlan sp = pipeline::scan_source(*open(true), cfg.run);
  const auto src = open(false);
  io::RunDescription desc;
  desc.dataset = "0034 first 120 s";
  io::ResultsWriter w(out, desc, io::TrackLayout{});
  pipeline::OutageOutput curves;
  if (stream_curves)
    curves = [&](std::size_t window, const eval::OutageResult* r) {
      f.closed.push_back(window);
      w.outage_closed(window, r);
    };
  f.res = pipeline::run(
      *src, sp, cfg.run, study,
      [&w](const filter::EpochRecord& rec, const pipeline::EpochError& err) { w.append(rec, err); },
      {}, {}, {}, curves);
  w.finish(f.res);
  return f;
}

}  // namespace streamed_curves

TEST(StreamedCurves, WrittenAsBranchesCloseEqualTheCurvesKeptToTheEnd) {
  // The first 120 s of drive 0034's 100 Hz stream; outages of 30 s and of 5 s, so that short
  // ones start after a long one and close before it: their rows must wait for it.
  const fs::path root = dkf::test::source_dir();
  app::RunConfig cfg = app::load_run_config(root / "config" / "kitti_0034_100hz.yaml");
  const std::string text = io::read_file(root / cfg.data.path);
  std::size_t pos = 0;
  for (int i = 0; i < 12000 && pos != std::string::npos; ++i) pos = text.find('\n', pos + 1);
  dkf::test::TempDir d;
  cfg.data.path = d.path() / "short.csv";
  std::ofstream(cfg.data.path) << text.substr(0, pos + 1);
  const eval::StudyPlan study{true, {30.0, 5.0}, 4, 20.0, 0.0, {}};

  const streamed_curves::Folder kept =
      streamed_curves::run_to_folder(cfg, study, d.path() / "kept", false);
  const streamed_curves::Folder streamed =
      streamed_curves::run_to_folder(cfg, study, d.path() / "streamed", true);

  ASSERT_EQ(kept.res.study.size(), 8u);
  ASSERT_EQ(streamed.res.study.size(), kept.res.study.size());
  for (std::size_t i = 0; i < kept.res.study.size(); ++i) {
    EXPECT_FALSE(kept.res.study[i].horiz_m.empty()) << i;
    EXPECT_TRUE(streamed.res.study[i].horiz_m.empty()) << i;
    EXPECT_TRUE(streamed.res.study[i].t_since_start_s.empty()) << i;
    EXPECT_EQ(streamed.res.study[i].horiz_end_m, kept.res.study[i].horiz_end_m) << i;
    EXPECT_EQ(streamed.res.study[i].rmse_horiz_m, kept.res.study[i].rmse_horiz_m) << i;
  }
  // Some branch closed before an earlier window's: the waiting path was taken.
  ASSERT_EQ(streamed.closed.size(), 8u);
  EXPECT_FALSE(std::is_sorted(streamed.closed.begin(), streamed.closed.end()));

  const std::string a = io::read_file(d.path() / "kept" / "outage_curves.csv");
  const std::string b = io::read_file(d.path() / "streamed" / "outage_curves.csv");
  EXPECT_GT(std::count(a.begin(), a.end(), '\n'), 8 * 400);
  EXPECT_EQ(a, b);
  EXPECT_EQ(io::read_file(d.path() / "kept" / "outage_study.csv"),
            io::read_file(d.path() / "streamed" / "outage_study.csv"));
}
