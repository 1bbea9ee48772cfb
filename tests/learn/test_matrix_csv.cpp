// The CSV that `dkf model eval` reads: header or not, and errors that name file, line and column.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/error.hpp"
#include "io/formats/matrix_csv.hpp"

using namespace dkf;

namespace {
std::filesystem::path write_temp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p;
}
std::string error_of(const std::filesystem::path& p) {
  try {
    io::read_matrix_csv(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(MatrixCsv, ReadsWithAndWithoutHeader) {
  const auto a = io::read_matrix_csv(write_temp("dkf_mcsv_a.csv", "x,y\n1,2\n# note\n\n3,4.5\n"));
  EXPECT_EQ(a.header, (std::vector<std::string>{"x", "y"}));
  ASSERT_EQ(a.values.rows(), 2);
  EXPECT_EQ(a.values(1, 1), 4.5);
  const auto b = io::read_matrix_csv(write_temp("dkf_mcsv_b.csv", "1,2,3\r\n-4,5e-3,6\r\n"));
  EXPECT_TRUE(b.header.empty());
  EXPECT_EQ(b.values(1, 1), 5e-3);
}

TEST(MatrixCsv, NamesFileLineAndColumn) {
  const auto p = write_temp("dkf_mcsv_c.csv", "x,y\n1,2\n3,oops\n");
  EXPECT_NE(error_of(p).find(p.string() + ":3"), std::string::npos) << error_of(p);
  EXPECT_NE(error_of(p).find("'y'"), std::string::npos) << error_of(p);
  const auto q = write_temp("dkf_mcsv_d.csv", "1,2\n3\n");
  EXPECT_NE(error_of(q).find(":2: has 1 fields, expected 2"), std::string::npos) << error_of(q);
  const auto r = write_temp("dkf_mcsv_e.csv", "x,y\n");
  EXPECT_NE(error_of(r).find("no data rows"), std::string::npos) << error_of(r);
}

TEST(MatrixCsv, WritesWhatItReads) {
  io::MatrixCsv t;
  t.header = {"p", "q"};
  t.values.resize(2, 2);
  t.values << 1.25, -2, 1e-7, 3.141592653589793;
  const auto p = std::filesystem::temp_directory_path() / "dkf_mcsv_f.csv";
  io::write_matrix_csv(p, t);
  const auto r = io::read_matrix_csv(p);
  EXPECT_EQ(r.header, t.header);
  EXPECT_NEAR(r.values(1, 1), t.values(1, 1), 1e-8);
  EXPECT_EQ(r.values(0, 0), 1.25);
}
