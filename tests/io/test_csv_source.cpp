// Records read in chunks (io/common/csv_source.hpp) give what the whole-file table gave: across
// chunk boundaries, with \r\n endings, comments, blank lines and a last line without a newline, and
// with errors that name the right line far into the file.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <random>

#include "io/common/csv_source.hpp"
#include "io/common/csv_table.hpp"
#include "io/formats/dkf_csv.hpp"
#include "test_util.hpp"

using namespace dkf;
using dkf::test::expect_input_error;
using dkf::test::TempDir;

namespace {

// n records of imu.csv, about 3 MB at n = 40000: many 64 KiB chunks, lines cut at their borders.
std::string imu_text(std::size_t n, const char* eol) {
  std::string s = fmt::format(
      "# a comment{}t_s,wx_radps,wy_radps,wz_radps,ax_mps2,ay_mps2,az_mps2{}", eol, eol);
  for (std::size_t i = 0; i < n; ++i) {
    if (i % 997 == 0) s += fmt::format("{}# another comment{}", eol, eol);
    s +=
        fmt::format("{:.2f},{:.17g},-0.001,0.002,0.1,-0.2,{:.17g}{}", 0.01 * static_cast<double>(i),
                    1e-3 * static_cast<double>(i % 13), -9.8 + 1e-6 * static_cast<double>(i), eol);
  }
  return s;
}

}  // namespace

TEST(CsvSource, ChunkedRecordsEqualTheWholeFileTable) {
  TempDir d;
  for (const char* eol : {"\n", "\r\n"}) {
    std::string text = imu_text(40000, eol);
    text.resize(text.size() - std::string(eol).size());  // no newline after the last line
    const auto p = d.write("imu.csv", text);
    const io::CsvTable table = io::parse_csv_table(text, p.string());
    io::CsvRecordSource src(p);
    EXPECT_EQ(src.columns(), table.columns);
    std::size_t k = 0;
    while (src.next()) {
      ASSERT_LT(k, table.rows.size());
      ASSERT_EQ(src.values(), table.rows[k]) << "record " << k;
      ASSERT_EQ(src.line(), table.line_of_row[k]) << "record " << k;
      ++k;
    }
    EXPECT_EQ(k, 40000u);
    const auto imu = io::read_imu_csv(p);
    ASSERT_EQ(imu.size(), 40000u);
    EXPECT_DOUBLE_EQ(imu.back().t_s, 399.99);
    EXPECT_DOUBLE_EQ(imu.back().accel_b.z(), -9.8 + 1e-6 * 39999.0);
  }
}

TEST(CsvSource, ABadLineFarIntoTheFileIsNamedByItsNumber) {
  TempDir d;
  std::string text = imu_text(30000, "\n");
  // Break the 25000th record: count its line from the text itself.
  std::size_t line = 0, pos = 0, seen = 0;
  while (true) {
    const std::size_t end = text.find('\n', pos);
    ++line;
    if (text[pos] != '#' && text[pos] != 't' && end > pos && ++seen == 25000) {
      text.replace(pos, end - pos, "249.99,1,2,3,4,5");  // six values
      break;
    }
    pos = end + 1;
  }
  const auto p = d.write("imu.csv", text);
  expect_input_error([&] { io::read_imu_csv(p); },
                     {fmt::format("imu.csv:{}", line), "expected 7 values, found 6"});
  io::ImuCsvSource src(p);
  ImuSample s;
  std::size_t n = 0;
  try {
    while (src.next(s)) ++n;
    ADD_FAILURE() << "no error";
  } catch (const InputError&) {
    EXPECT_EQ(n, 24999u);  // every record before the bad one came out
  }
}

TEST(CsvSource, ALineLongerThanAChunkIsReadWhole) {
  TempDir d;
  const std::string pad(200000, ' ');
  const auto p = d.write("long.csv", "a,b\n1," + pad + "2\n3,4");
  io::CsvRecordSource src(p);
  ASSERT_TRUE(src.next());
  EXPECT_EQ(src.values(), (std::vector<double>{1.0, 2.0}));
  ASSERT_TRUE(src.next());
  EXPECT_EQ(src.values(), (std::vector<double>{3.0, 4.0}));
  EXPECT_EQ(src.line(), 3u);
  EXPECT_FALSE(src.next());
}

TEST(CsvSource, HeaderAndEmptyFileErrorsAsBefore) {
  TempDir d;
  expect_input_error([&] { io::CsvRecordSource s(d.write("e.csv", "# only a comment\n")); },
                     {"e.csv", "empty file (no header row)"});
  expect_input_error([&] { io::CsvRecordSource s(d.write("h.csv", "a,b\n\n")); },
                     {"h.csv", "header row but no data rows"});
  expect_input_error([&] { io::CsvRecordSource s(d.write("c.csv", "a,,b\n1,2,3\n")); },
                     {"c.csv:1", "empty column name"});
  expect_input_error([&] { io::CsvRecordSource s(d.path() / "none.csv"); },
                     {"none.csv", "no such file"});
  expect_input_error([&] { io::CsvRecordSource s(d.path()); }, {"is a directory"});
}

// The plain-decimal fast path (csv_source.cpp, parse_plain_decimal) must give the double
// std::from_chars gives, bit for bit: random decimals of every length around its limits (19 digits,
// 2^53, 22 fraction digits), signs, leading zeros, and the shapes it hands on (exponents, "1.",
// ".5", inf) read through the same call.
TEST(CsvSource, PlainDecimalsReadAsFromCharsReadsThem) {
  std::mt19937_64 rng(20261224);
  std::vector<std::string> fields = {"0",    "-0",   "0.0",    "-0.000", "007.50", "1e3",  "-2.5E-3",
                                     "1.",   ".5",   "9007199254740992",  "9007199254740993",
                                     "9999999999999999999", "0.0000000000000000000001",
                                     "12345678901234567890.5", "4.9e-324", "1.7976931348623157e308"};
  for (int i = 0; i < 400000; ++i) {
    const int int_digits = static_cast<int>(rng() % 12);
    const int frac_digits = static_cast<int>(rng() % 24);
    std::string f = rng() % 2 ? "-" : "";
    for (int k = 0; k < std::max(int_digits, 1); ++k) f += static_cast<char>('0' + rng() % 10);
    if (frac_digits > 0) {
      f += '.';
      for (int k = 0; k < frac_digits; ++k) f += static_cast<char>('0' + rng() % 10);
    }
    fields.push_back(f);
  }
  std::vector<double> out;
  std::size_t compared = 0;
  for (const std::string& f : fields) {
    double want = 0.0;
    const char* b = f.data() + (f[0] == '+' ? 1 : 0);
    const auto [ptr, ec] = std::from_chars(b, f.data() + f.size(), want);
    if (ec != std::errc() || ptr != f.data() + f.size() || !std::isfinite(want)) continue;
    io::parse_numbers_into(f + ",1", ',', 2, {"fields", 1}, out);
    ASSERT_EQ(std::bit_cast<std::uint64_t>(out[0]), std::bit_cast<std::uint64_t>(want))
        << f << ": " << fmt::format("{:.17g} vs {:.17g}", out[0], want);
    ++compared;
  }
  EXPECT_GT(compared, 400000u);
}
