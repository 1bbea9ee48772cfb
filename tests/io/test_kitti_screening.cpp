// The two KITTI readers screen time tags the same way: a record whose time is not after the one
// before stays in the IMU stream (the filter's time screening reports and drops it: summary.json
// imu_time) and is left out of the reference and the GNSS; reading goes on.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "filter/time_screen.hpp"
#include "io/common/text_reader.hpp"
#include "io/formats/kitti.hpp"
#include "test_util.hpp"

using namespace dkf;
using dkf::test::TempDir;

namespace {

const std::string kRoot = dkf::test::source_dir() + "/data/kitti";

void expect_screened_once(const Dataset& ds, std::size_t records) {
  EXPECT_EQ(ds.imu.size(), records);  // every record read
  EXPECT_EQ(ds.reference.size(), records - 1);
  for (std::size_t i = 1; i < ds.reference.size(); ++i)
    ASSERT_GT(ds.reference[i].t_s, ds.reference[i - 1].t_s) << i;
  for (std::size_t i = 1; i < ds.gnss.size(); ++i)
    ASSERT_GT(ds.gnss[i].t_s, ds.gnss[i - 1].t_s) << i;
  filter::TimeReport rep;
  const auto kept = filter::screen_imu_times(ds.imu, 0.25, rep, 0);
  EXPECT_EQ(rep.backward + rep.duplicate, 1u);
  EXPECT_EQ(kept.size(), records - 1);
  std::vector<filter::TimeEvent> dropped;
  for (const auto& e : rep.events)
    if (e.kind != filter::TimeEvent::Kind::kGap) dropped.push_back(e);
  ASSERT_EQ(dropped.size(), 1u);
  EXPECT_EQ(dropped[0].index, 101u);  // the second of the swapped pair
}

}  // namespace

TEST(KittiScreening, SyncFolderWithTwoSwappedTimestampsIsScreenedNotRefused) {
  TempDir d;
  const std::string drive = kRoot + "/raw_sync/2011_10_03_drive_0034_oxts";
  const std::string ts_text = io::read_file(drive + "/timestamps.txt");
  auto lines = io::split_lines(ts_text);
  const std::size_t n = 200;
  std::swap(lines[100], lines[101]);  // timestamps.txt lines 101 and 102
  std::string ts;
  for (std::size_t i = 0; i < n; ++i) ts += std::string(lines[i]) + "\n";
  d.write("oxts/timestamps.txt", ts);
  for (std::size_t i = 0; i < n; ++i) {
    const std::string name = fmt::format("{:010d}.txt", i);
    d.write("oxts/data/" + name, io::read_file(drive + "/data/" + name));
  }
  const Dataset ds = io::read_kitti_oxts(d.path(), {});
  expect_screened_once(ds, n);
}

TEST(KittiScreening, HundredHertzCsvWithTwoSwappedTimeTagsIsScreenedTheSameWay) {
  TempDir d;
  const std::string csv = io::read_file(kRoot + "/extract_100hz/2011_10_03_drive_0034_extract.csv");
  const auto lines = io::split_lines(csv);
  // The header and the first 200 records, with the t_s of records 100 and 101 (0-based) swapped.
  std::vector<std::string> rows;
  std::string head;
  std::size_t i = 0;
  for (; i < lines.size(); ++i) {
    head += std::string(lines[i]) + "\n";
    if (!lines[i].empty() && lines[i][0] != '#') break;  // the header row
  }
  const std::size_t n = 200;
  for (std::size_t k = 0; k < n; ++k) rows.emplace_back(lines[i + 1 + k]);
  // The stream's own glitches must not be in this cut, or the count below would not be 1.
  const auto t_of = [](const std::string& r) { return std::stod(r.substr(0, r.find(','))); };
  for (std::size_t k = 1; k < n; ++k) ASSERT_GT(t_of(rows[k]), t_of(rows[k - 1])) << k;
  const auto t100 = rows[100].substr(0, rows[100].find(','));
  const auto t101 = rows[101].substr(0, rows[101].find(','));
  rows[100] = t101 + rows[100].substr(rows[100].find(','));
  rows[101] = t100 + rows[101].substr(rows[101].find(','));
  std::string text = head;
  for (const auto& r : rows) text += r + "\n";
  const auto p = d.write("cut.csv", text);
  io::KittiOptions opt;
  opt.gnss_rate_hz = 0.0;  // every in-order record a fix
  const Dataset ds = io::read_kitti_csv(p, opt);
  expect_screened_once(ds, n);
  EXPECT_EQ(ds.gnss.size(), n - 1);
}
