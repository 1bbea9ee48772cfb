// A results folder is replaced as a whole (io/common/staged_folder.hpp): a run that fails or is
// killed while writing leaves the earlier run's folder byte for byte; files the writer does not own
// stay.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <map>

#include "io/common/atomic_file.hpp"
#include "io/common/staged_folder.hpp"
#include "io/common/text_reader.hpp"
#include "io/results/results_writer.hpp"
#include "test_util.hpp"

using namespace dkf;
namespace fs = std::filesystem;

namespace {

// A run of n epochs at 100 Hz; tag moves every number, so two runs' files differ.
pipeline::JobResult fake_run(std::size_t n, double tag) {
  pipeline::JobResult r;
  for (std::size_t i = 0; i < n; ++i) {
    filter::EpochRecord e;
    e.t_s = 0.01 * static_cast<double>(i);
    e.nav.lat_rad = 0.85 + 1e-8 * static_cast<double>(i) + tag * 1e-6;
    e.nav.lon_rad = 0.15;
    e.nav.h_m = tag;
    r.records.push_back(e);
    pipeline::EpochError err;
    err.valid = true;
    err.pos_ned_m.x() = tag;
    r.errors.push_back(err);
  }
  r.stats.epochs = n;
  return r;
}

std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::directory_iterator(dir))
    m[e.path().filename().string()] = io::read_file(e.path());
  return m;
}

std::vector<std::string> siblings(const fs::path& dir) {
  std::vector<std::string> v;
  for (const auto& e : fs::directory_iterator(dir.parent_path()))
    if (e.path() != dir) v.push_back(e.path().filename().string());
  return v;
}

}  // namespace

TEST(ResultsFolder, AFailureWhileWritingTheLastFileLeavesTheOldFolderIntact) {
  dkf::test::TempDir d;
  const fs::path out = d.path() / "run";
  io::RunDescription desc;
  desc.dataset = "drive";
  io::write_results(out, fake_run(3000, 1.0), desc);
  const auto before = snapshot(out);
  ASSERT_TRUE(before.count("solution.csv"));
  // summary.json is written last; a data set name that is not UTF-8 makes its JSON dump throw,
  // after every per-epoch file of the new run has been written and committed.
  desc.dataset = "drive \xff";
  EXPECT_ANY_THROW(io::write_results(out, fake_run(3000, 2.0), desc));
  EXPECT_EQ(snapshot(out), before);
  EXPECT_TRUE(siblings(out).empty()) << "temporary folder left behind";
}

TEST(ResultsFolder, AnAbandonedStreamingWriterLeavesTheOldFolderIntact) {
  dkf::test::TempDir d;
  const fs::path out = d.path() / "run";
  io::RunDescription desc;
  io::write_results(out, fake_run(500, 1.0), desc);
  const auto before = snapshot(out);
  {
    // An exception between epochs: the writer is destroyed without finish(), past several chunks.
    io::ResultsWriter w(out, desc, {});
    const auto r = fake_run(5000, 2.0);
    for (std::size_t i = 0; i < r.records.size(); ++i) w.append(r.records[i], r.errors[i]);
  }
  EXPECT_EQ(snapshot(out), before);
  EXPECT_TRUE(siblings(out).empty());
}

TEST(ResultsFolder, AKilledProcessLeavesTheOldFolderAndTheNextRunCleansUp) {
  dkf::test::TempDir d;
  const fs::path out = d.path() / "run";
  io::RunDescription desc;
  io::write_results(out, fake_run(500, 1.0), desc);
  const auto before = snapshot(out);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    // The child dies as kill -9 would have it: no destructors, no finish().
    io::ResultsWriter w(out, desc, {});
    const auto r = fake_run(5000, 2.0);
    for (std::size_t i = 0; i < r.records.size(); ++i) w.append(r.records[i], r.errors[i]);
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(snapshot(out), before);
  ASSERT_EQ(siblings(out).size(), 1u);  // the dead run's temporary folder
  EXPECT_EQ(siblings(out)[0].rfind(".run.tmp", 0), 0u) << siblings(out)[0];
  const auto next = fake_run(500, 3.0);
  io::write_results(out, next, desc);
  EXPECT_NE(snapshot(out).at("solution.csv"), before.at("solution.csv"));
  EXPECT_TRUE(siblings(out).empty()) << "the stale temporary folder was not removed";
}

TEST(ResultsFolder, KeepsFilesItDoesNotOwnAndDropsItsOwnStaleOnes) {
  dkf::test::TempDir d;
  const fs::path out = d.path() / "run";
  io::RunDescription desc;
  pipeline::JobResult with_study = fake_run(100, 1.0);
  with_study.study.resize(1);
  with_study.study[0].window = {10.0, 5.0};
  io::write_results(out, with_study, desc);
  ASSERT_TRUE(fs::exists(out / "outage_study.csv"));
  d.write("run/trajectory.png", "a plot");
  d.write("run/notes/mine.txt", "a user's notes");
  io::write_results(out, fake_run(100, 2.0), desc);  // no study this time
  EXPECT_FALSE(fs::exists(out / "outage_study.csv")) << "an earlier run's file survived";
  EXPECT_EQ(io::read_file(out / "trajectory.png"), "a plot");
  EXPECT_EQ(io::read_file(out / "notes/mine.txt"), "a user's notes");
}

TEST(ResultsFolder, RefusesAFileOrTheCurrentFolder) {
  dkf::test::TempDir d;
  const fs::path f = d.write("taken", "x");
  dkf::test::expect_input_error([&] { io::StagedFolder s(f, {}); }, {f.string(), "not a folder"});
  dkf::test::expect_input_error([&] { io::StagedFolder s(".", {}); }, {"not as '.'"});
  // A trailing separator names the same folder.
  io::RunDescription desc;
  io::write_results(d.path().string() + "/run/", fake_run(10, 1.0), desc);
  EXPECT_TRUE(fs::exists(d.path() / "run" / "solution.csv"));
  EXPECT_EQ(siblings(d.path() / "run").size(), 1u);  // "taken" only
}
