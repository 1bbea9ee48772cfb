// solution.csv read back (io/results/solution_reader.hpp): what results_writer.cpp writes, and bad
// input named by file and line.
#include <gtest/gtest.h>

#include "common/units.hpp"
#include "io/results/results_writer.hpp"
#include "io/results/solution_reader.hpp"
#include "test_util.hpp"

using namespace dkf;
using dkf::test::expect_input_error;

TEST(SolutionReader, ReadsWhatTheWriterWrites) {
  pipeline::JobResult r;
  for (int i = 0; i < 20; ++i) {
    filter::EpochRecord e;
    e.t_s = 0.1 * i;
    e.nav.lat_rad = 0.855 + 1e-7 * i;
    e.nav.lon_rad = 0.147 - 2e-7 * i;
    e.nav.h_m = 110.0 + 0.5 * i;
    e.nav.v_n = Vector3d(1.0, -2.0, 0.1 * i);
    e.nav.q_bn = Quaterniond(dcm_from_euler(Vector3d(0.1, -0.2, -3.0 + 0.3 * i)));
    r.records.push_back(e);
  }
  r.errors.resize(r.records.size());
  r.stats.epochs = r.records.size();
  dkf::test::TempDir d;
  io::write_results(d.path(), r, io::RunDescription{});
  const auto s = io::read_solution_csv(d.path() / "solution.csv");
  ASSERT_EQ(s.size(), 20u);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto& e = r.records[i];
    EXPECT_NEAR(s[i].t_s, e.t_s, 1e-6);
    // 10 decimals of a degree: 1e-10 deg = 1.7e-12 rad (1 cm is 1.6e-9 rad).
    EXPECT_NEAR(s[i].lat_rad, e.nav.lat_rad, 2e-12);
    EXPECT_NEAR(s[i].lon_rad, e.nav.lon_rad, 2e-12);
    EXPECT_NEAR(s[i].h_m, e.nav.h_m, 1e-4);
    EXPECT_LT((s[i].v_n - e.nav.v_n).norm(), 1e-4);
    // 5 decimals of a degree per angle.
    EXPECT_LT(e.nav.q_bn.angularDistance(s[i].q_bn), 3e-7) << i;
  }
}

TEST(SolutionReader, BadInputNamesFileAndLine) {
  const std::string header = "time_s,lat_deg,lon_deg,h_m,roll_deg,pitch_deg,yaw_deg\n";
  const std::string good = "0.0,49.0,8.4,110,0.5,-1.0,45.0\n";
  expect_input_error(
      [&] { io::parse_solution_csv("time_s,lat_deg,lon_deg,h_m\n0,49,8,1\n", "a.csv"); },
      {"a.csv", "missing column 'roll_deg'"});
  expect_input_error(
      [&] { io::parse_solution_csv(header + good + "0.1,49.0,x,110,0,0,0\n", "b.csv"); },
      {"b.csv:3"});
  expect_input_error(
      [&] { io::parse_solution_csv(header + good + "0.1,91.0,8.4,110,0,0,0\n", "c.csv"); },
      {"c.csv:3", "latitude 91"});
  expect_input_error(
      [&] { io::parse_solution_csv(header + good + "0.1,49.0,8.4,110,0,95,0\n", "d.csv"); },
      {"d.csv:3", "pitch_deg = 95"});
  expect_input_error(
      [&] { io::parse_solution_csv(header + good + "# note\n0.0,49.0,8.4,110,0,0,0\n", "e.csv"); },
      {"e.csv:4", "not after"});
  expect_input_error([&] { io::parse_solution_csv(header + good + "0.1,49,8.4\n", "f.csv"); },
                     {"f.csv:3"});
  expect_input_error([&] { io::parse_solution_csv(header, "g.csv"); }, {"g.csv", "no data rows"});
  expect_input_error([&] { io::read_solution_csv("/nonexistent/solution.csv"); },
                     {"/nonexistent/solution.csv"});
}
