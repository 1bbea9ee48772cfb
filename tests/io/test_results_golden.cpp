// The results folder of the shipped KITTI configurations against a golden excerpt of each file
// (tests/io/golden/<case>/<file>.rows): its row count, the count and summed magnitude of its
// numbers over every row, and about 45 of its rows in full. Meant to hold across instruction sets
// and builds (DKF_ARCH): text must match exactly, an integer exactly, and a decimal number within
// one unit of its last printed digit or 1e-9 of its size, whichever is larger (the round-trip
// digits of solution.geojson), room for the rounding a changed summation order leaves. A mismatch
// names the file and prints the first kept row that differs, expected and got.
// DKF_UPDATE_GOLDEN=1 rewrites the excerpts (only when a format changes on purpose: say so in the
// commit). A change to the filter core that moves a printed digit by more than that fails here too
// (regenerate the excerpts from the writer of the commit before, and say so).
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "app/config/config.hpp"
#include "app/data/load_dataset.hpp"
#include "io/common/text_reader.hpp"
#include "io/results/results_writer.hpp"
#include "pipeline/job.hpp"
#include "test_util.hpp"

using namespace dkf;

namespace {

const std::string kGoldenDir = dkf::test::source_dir() + "/tests/io/golden";

/// The rows of a file: its lines, and a line longer than kLongRow split after each "]," (the
/// coordinates of solution.geojson, written as one line).
constexpr std::size_t kLongRow = 512;
std::vector<std::string> rows_of(const std::string& text) {
  std::vector<std::string> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.size() <= kLongRow) {
      rows.push_back(line);
      continue;
    }
    std::size_t from = 0;
    for (std::size_t at = line.find("],", from); at != std::string::npos;
         at = line.find("],", from)) {
      rows.push_back(line.substr(from, at + 2 - from));
      from = at + 2;
    }
    rows.push_back(line.substr(from));
  }
  return rows;
}

/// A row as text pieces and numbers: a number is [-]digits[.digits][e[-]digits] not preceded by a
/// letter or digit (so hex colours and names stay text).
struct Token {
  bool number = false;
  std::string text;
  double value = 0.0, tolerance = 0.0;  ///< numbers: one unit of the last printed digit
  bool integer = false;
};

std::vector<Token> tokens_of(const std::string& row) {
  std::vector<Token> out;
  std::string text;
  std::size_t i = 0;
  const auto digit = [&](std::size_t k) {
    return k < row.size() && std::isdigit(static_cast<unsigned char>(row[k]));
  };
  while (i < row.size()) {
    const bool after_word = i > 0 && std::isalnum(static_cast<unsigned char>(row[i - 1]));
    std::size_t k = i + (row[i] == '-' ? 1 : 0);
    if (after_word || !digit(k)) {
      text += row[i++];
      continue;
    }
    while (digit(k)) ++k;
    int decimals = 0;
    bool integer = true;
    if (k < row.size() && row[k] == '.' && digit(k + 1)) {
      integer = false;
      ++k;
      while (digit(k)) ++k, ++decimals;
    }
    int exponent = 0;
    if (k + 1 < row.size() && (row[k] == 'e' || row[k] == 'E') &&
        (digit(k + 1) || (row[k + 1] == '-' && digit(k + 2)) ||
         (row[k + 1] == '+' && digit(k + 2)))) {
      integer = false;
      const std::size_t e0 = ++k;
      if (row[k] == '-' || row[k] == '+') ++k;
      while (digit(k)) ++k;
      exponent = std::stoi(row.substr(e0, k - e0));
    }
    if (!text.empty()) out.push_back({false, std::move(text)}), text.clear();
    Token t;
    t.number = true;
    t.text = row.substr(i, k - i);
    t.value = std::strtod(t.text.c_str(), nullptr);
    t.integer = integer;
    t.tolerance = integer ? 0.0 : std::pow(10.0, exponent - decimals);
    out.push_back(std::move(t));
    i = k;
  }
  if (!text.empty()) out.push_back({false, std::move(text)});
  return out;
}

/// Whether got matches expected within the printed precision (see the file's comment).
bool rows_agree(const std::string& want, const std::string& got) {
  const std::vector<Token> a = tokens_of(want), b = tokens_of(got);
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].number != b[i].number) return false;
    if (!a[i].number || (a[i].integer && b[i].integer)) {
      if (a[i].text != b[i].text) return false;
      continue;
    }
    const double tol = std::max(1.0001 * a[i].tolerance, 1e-9 * std::abs(a[i].value));
    if (!(std::abs(a[i].value - b[i].value) <= tol)) return false;
  }
  return true;
}

/// What is kept of a file: every row's numbers counted and summed by magnitude, and the rows at
/// indices 0-4, every stride-th and the last two (all of a short file).
struct Excerpt {
  std::size_t rows = 0, numbers = 0;
  double magnitude = 0.0;
  std::map<std::size_t, std::string> kept;
};

constexpr std::size_t kKeptRows = 40;

Excerpt excerpt_of(const std::string& text) {
  const std::vector<std::string> rows = rows_of(text);
  Excerpt e;
  e.rows = rows.size();
  const std::size_t stride = std::max<std::size_t>(1, rows.size() / kKeptRows);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (const Token& t : tokens_of(rows[i]))
      if (t.number) ++e.numbers, e.magnitude += std::abs(t.value);
    if (i < 5 || i % stride == 0 || i + 2 >= rows.size()) e.kept[i] = rows[i];
  }
  return e;
}

void write_excerpt(const std::filesystem::path& p, const Excerpt& e) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream out(p);
  char mag[64];
  std::snprintf(mag, sizeof mag, "%.17g", e.magnitude);
  out << "rows " << e.rows << "\nnumbers " << e.numbers << "\nmagnitude " << mag << '\n';
  for (const auto& [i, row] : e.kept) out << "row " << i << ' ' << row << '\n';
}

/// Reads an excerpt; rows == 0 and no kept rows when the file is missing.
Excerpt read_excerpt(const std::filesystem::path& p) {
  Excerpt e;
  std::ifstream in(p);
  std::string key;
  while (in >> key) {
    if (key == "rows") {
      in >> e.rows;
    } else if (key == "numbers") {
      in >> e.numbers;
    } else if (key == "magnitude") {
      in >> e.magnitude;
    } else if (key == "row") {
      std::size_t i = 0;
      in >> i;
      in.get();  // the one space before the row
      std::getline(in, e.kept[i]);
    }
  }
  return e;
}

// Runs a shipped configuration and writes its results folder; every file's "<case>/<file>" -> its
// text.
std::map<std::string, std::string> run_case(const std::string& name, const std::string& config,
                                            const eval::StudyPlan& plan) {
  const std::string root = dkf::test::source_dir();
  app::RunConfig cfg = app::load_run_config(root + "/" + config);
  cfg.data.path = root + "/" + cfg.data.path.string();
  const Dataset ds = app::load_dataset(cfg);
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
  for (const auto& f : std::filesystem::directory_iterator(d.path()))
    out[name + "/" + f.path().filename().string()] = io::read_file(f.path());
  return out;
}

/// case_name: the folder of the case's excerpts under kGoldenDir.
void check(const std::string& case_name, const std::map<std::string, std::string>& got) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(kGoldenDir) / case_name;
  if (std::getenv("DKF_UPDATE_GOLDEN")) {
    fs::remove_all(dir);
    for (const auto& [k, text] : got)
      write_excerpt(fs::path(kGoldenDir) / (k + ".rows"), excerpt_of(text));
    GTEST_SKIP() << "rewrote " << dir;
  }
  ASSERT_TRUE(fs::is_directory(dir)) << dir << " is missing";
  std::size_t n_want = 0;
  for (const auto& f : fs::directory_iterator(dir)) {
    const std::string file = f.path().stem().string();
    const std::string k = case_name + "/" + file;
    ++n_want;
    const auto it = got.find(k);
    if (it == got.end()) {
      ADD_FAILURE() << k << " was not written";
      continue;
    }
    const Excerpt want = read_excerpt(f.path());
    const std::vector<std::string> rows = rows_of(it->second);
    for (const auto& [i, row] : want.kept) {
      const std::string have = i < rows.size() ? rows[i] : std::string("(no such row)");
      if (!rows_agree(row, have)) {
        ADD_FAILURE() << f.path().string() << ": " << k << " differs first at row " << i
                      << " (0-based; of the rows kept)\n  expected: " << row
                      << "\n  got:      " << have;
        break;
      }
    }
    const Excerpt e = excerpt_of(it->second);
    EXPECT_EQ(e.rows, want.rows) << k << ": rows";
    EXPECT_EQ(e.numbers, want.numbers) << k << ": numbers in all rows";
    EXPECT_NEAR(e.magnitude, want.magnitude, 1e-9 * want.magnitude)
        << k << ": summed magnitude of the numbers in all rows";
  }
  EXPECT_EQ(n_want, got.size()) << "files written beside the golden set";
}

// The excerpts were taken from a GCC Release build; the sanitizer build (clang, -O1) is left out:
// its tolerance to them was not measured.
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
  GTEST_SKIP() << "golden excerpts are checked in the Release build; this is the sanitizer build"
#else
#define DKF_SKIP_OUTSIDE_RELEASE() (void)0
#endif

}  // namespace

TEST(ResultsGolden, Kitti0034TenHertzWithAShortStudyMatchesItsExcerpts) {
  DKF_SKIP_OUTSIDE_RELEASE();
  // A two-outage study (not the shipped 40) keeps the test short and still writes both study files.
  check("kitti_0034_10hz", run_case("kitti_0034_10hz", "config/kitti_0034_10hz.yaml",
                                    {true, {10.0}, 2, 30.0, 0.0, {}}));
}

TEST(ResultsGolden, Kitti0034HundredHertzWithoutStudyMatchesItsExcerpts) {
  DKF_SKIP_OUTSIDE_RELEASE();
  // 48k epochs: the GIS track takes every 10th point here.
  check("kitti_0034_100hz",
        run_case("kitti_0034_100hz", "config/kitti_0034_100hz.yaml", {false, {}, 0, 0.0, 0.0, {}}));
}

TEST(ResultsGolden, RowsAgreeWithinTheLastPrintedDigitOnly) {
  EXPECT_TRUE(
      rows_agree("0.100030,48.9876184610,-0.2095,used,3", "0.100030,48.9876184611,-0.2094,used,3"));
  EXPECT_FALSE(rows_agree("0.100030,48.9876184610", "0.100030,48.9876185610"));
  EXPECT_FALSE(rows_agree("a,3", "a,4"));  // integers (counts, flags) exactly
  EXPECT_FALSE(rows_agree("used,1.5", "rejected,1.5"));
  EXPECT_FALSE(rows_agree("1.5,2.5", "1.5"));
  EXPECT_TRUE(rows_agree("1.60585e-08", "1.60586e-08"));
  EXPECT_FALSE(rows_agree("1.60585e-08", "1.60587e-08"));
  EXPECT_TRUE(rows_agree("-0.0000", "0.0000"));
  // Round-trip digits: 1e-9 of the value.
  EXPECT_TRUE(rows_agree("[8.469758880203734,48.987618460958416]",
                         "[8.469758880203735,48.98761846095842]"));
  EXPECT_FALSE(rows_agree("[8.469758880203734]", "[8.469758890203734]"));
  // Text that holds digits (a colour, a name) is text.
  EXPECT_FALSE(rows_agree("<color>ff404040</color>", "<color>ff404041</color>"));
  std::string long_row(600, 'x');
  long_row += "],[1,2],[3]\nb";
  EXPECT_EQ(rows_of(long_row).size(), 4u);
}
