// The results folder of the shipped KITTI configurations, byte for byte, against hashes taken from
// the writer before it streamed (tests/io/golden/results_hashes.txt). A changed file fails with its
// name; DKF_UPDATE_GOLDEN=1 rewrites the hashes (only when a format changes on purpose: say so in
// the commit). The hashes depend on the filter's numbers too: a change to the filter core that
// moves a printed digit moves them (regenerate them from the writer of the commit before).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "io/common/text_reader.hpp"
#include "io/config/config.hpp"
#include "io/results/results_writer.hpp"
#include "pipeline/job.hpp"
#include "test_util.hpp"

using namespace dkf;

namespace {

// FNV-1a, 64 bit (Fowler, Noll, Vo; http://www.isthe.com/chongo/tech/comp/fnv/): enough to tell
// two files apart, no cryptographic claim.
std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

const std::string kGolden = dkf::test::source_dir() + "/tests/io/golden/results_hashes.txt";

std::map<std::string, std::string> read_golden() {
  std::map<std::string, std::string> m;
  std::ifstream in(kGolden);
  std::string key, val;
  while (in >> key >> val) m[key] = val;
  return m;
}

// Runs a shipped configuration and writes its results folder; every file's "<case>/<file>" ->
// "<bytes>:<hash>".
std::map<std::string, std::string> run_case(const std::string& name, const std::string& config,
                                            const eval::StudyPlan& plan) {
  const std::string root = dkf::test::source_dir();
  io::RunConfig cfg = io::load_run_config(root + "/" + config);
  cfg.data.path = root + "/" + cfg.data.path.string();
  const Dataset ds = io::load_dataset(cfg.data);
  pipeline::JobResult res = pipeline::run_in_memory(ds, cfg.run, plan);
  res.run_seconds = 0.25;  // the one number that is not the same from run to run
  io::RunDescription desc;
  desc.dataset = ds.name;
  desc.kfgins = true;
  desc.notes = ds.notes;
  desc.gps_origin_s = io::gps_time_origin(cfg.data, ds);
  desc.config_file = config;
  desc.command_line = "dkf ekf -c " + config;
  dkf::test::TempDir d;
  io::write_results(d.path(), res, desc);
  std::map<std::string, std::string> out;
  for (const auto& f : std::filesystem::directory_iterator(d.path())) {
    const std::string text = io::read_file(f.path());
    std::ostringstream v;
    v << text.size() << ':' << std::hex << fnv1a(text);
    out[name + "/" + f.path().filename().string()] = v.str();
  }
  return out;
}

void check(const std::map<std::string, std::string>& got) {
  if (std::getenv("DKF_UPDATE_GOLDEN")) {
    auto all = read_golden();
    for (const auto& [k, v] : got) all[k] = v;
    std::ofstream out(kGolden);
    for (const auto& [k, v] : all) out << k << ' ' << v << '\n';
    GTEST_SKIP() << "rewrote " << kGolden;
  }
  const auto want = read_golden();
  ASSERT_FALSE(want.empty()) << kGolden << " is missing or empty";
  const std::string prefix = got.begin()->first.substr(0, got.begin()->first.find('/') + 1);
  std::size_t n_want = 0;
  for (const auto& [k, v] : want) {
    if (k.rfind(prefix, 0) != 0) continue;
    ++n_want;
    const auto it = got.find(k);
    if (it == got.end()) {
      ADD_FAILURE() << k << " was not written";
      continue;
    }
    EXPECT_EQ(it->second, v) << k << " differs (bytes:hash)";
  }
  EXPECT_EQ(n_want, got.size()) << "files written beside the golden set";
}

// The hashes are of the Release build (scripts/test.sh): the sanitizer build's -O1 and its
// instruction set (DKF_ARCH=x86-64-v3 in CI) move the last printed digits of some numbers, so
// byte identity is only defined for the build the hashes were taken with.
// GCC defines __SANITIZE_ADDRESS__ under -fsanitize=address; clang 14 only answers __has_feature.
#if defined(__SANITIZE_ADDRESS__)
#define DKF_SANITIZED_BUILD 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define DKF_SANITIZED_BUILD 1
#endif
#endif
#if defined(DKF_SANITIZED_BUILD)
#define DKF_SKIP_OUTSIDE_RELEASE() \
  GTEST_SKIP() << "golden hashes are of the Release build; this is the sanitizer build"
#else
#define DKF_SKIP_OUTSIDE_RELEASE() (void)0
#endif

}  // namespace

TEST(ResultsGolden, Kitti0034TenHertzWithAShortStudyIsByteIdentical) {
  DKF_SKIP_OUTSIDE_RELEASE();
  // A two-outage study (not the shipped 40) keeps the test short and still writes both study files.
  check(
      run_case("kitti_0034_10hz", "config/kitti_0034_10hz.yaml", {true, {10.0}, 2, 30.0, 0.0, {}}));
}

TEST(ResultsGolden, Kitti0034HundredHertzWithoutStudyIsByteIdentical) {
  DKF_SKIP_OUTSIDE_RELEASE();
  // 48k epochs: the GIS track takes every 10th point here.
  check(run_case("kitti_0034_100hz", "config/kitti_0034_100hz.yaml", {false, {}, 0, 0.0, 0.0, {}}));
}
