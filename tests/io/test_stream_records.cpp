// The record stream of dkf stream: each kind parsed with its units, and every malformed line
// refused naming stdin and the line.
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "common/units.hpp"
#include "io/formats/stream_records.hpp"

using namespace dkf;
using io::parse_stream_line;
using io::StreamRecord;

TEST(StreamRecords, ParsesEachKind) {
  const io::Location loc{"stdin", 3};
  EXPECT_FALSE(parse_stream_line("  # a comment", loc));
  EXPECT_FALSE(parse_stream_line("", loc));
  const auto imu = parse_stream_line("imu,1.5,0.01,0.02,0.03,0.1,0.2,-9.8", loc);
  ASSERT_TRUE(imu && imu->kind == StreamRecord::Kind::kImu);
  EXPECT_EQ(imu->imu.t_s, 1.5);
  EXPECT_EQ(imu->imu.accel_b.z(), -9.8);
  const auto g = parse_stream_line("gnss,2.0,49.0,8.4,110,0.1,0.1,0.2", loc);
  ASSERT_TRUE(g && g->kind == StreamRecord::Kind::kGnss);
  EXPECT_NEAR(g->gnss.lat_rad, 49.0 * units::kDegToRad, 1e-15);
  EXPECT_FALSE(g->gnss.has_velocity());
  const auto gv = parse_stream_line("gnss,2.0,49.0,8.4,110,0.1,0.1,0.2,1,2,3,0.05,0.05,0.1", loc);
  ASSERT_TRUE(gv && gv->gnss.has_velocity());
  const auto i = parse_stream_line("init,0,49,8.4,110,1,0,0,0,0,90", loc);
  ASSERT_TRUE(i && i->kind == StreamRecord::Kind::kInit);
  EXPECT_NEAR(i->init.rpy().z(), M_PI / 2, 1e-12);
}

TEST(StreamRecords, RefusesMalformedLinesNamingTheLine) {
  const io::Location loc{"stdin", 17};
  for (const char* bad : {"imu,1.5,0.01,0.02", "imu,1.5,0.01,0.02,0.03,0.1,0.2,x", "gps,1,2,3",
                          "gnss,1,49,8,100,0,0.1,0.1", "gnss,1,95,8,100,1,1,1", "init,0,49,8.4",
                          "imu,nan,0,0,0,0,0,0"}) {
    try {
      parse_stream_line(bad, loc);
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("stdin:17"), std::string::npos) << e.what();
    }
  }
}
