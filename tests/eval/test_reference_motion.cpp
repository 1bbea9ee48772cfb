// The evaluation's motion oracles (eval/reference_motion.hpp) on a simulated drive with exact
// truth: they change nothing until an outage hides GNSS, the NED velocity oracle carries the outage
// on the true velocity, and the body-frame ones bound what a motion model could do (below the free
// INS).
#include <gtest/gtest.h>

#include <map>
#include <vector>

#include "../io/test_util.hpp"
#include "common/error.hpp"
#include "eval/reference_motion.hpp"
#include "pipeline/job.hpp"
#include "sim_drive.hpp"

using namespace dkf;

namespace {

pipeline::JobResult run(const Dataset& ds, std::optional<eval::Oracle> oracle) {
  pipeline::Options o;
  // The drive's biases (sim_drive.hpp: 4-6 deg/h, 2000 mGal) inside the model's sigmas: a
  // constraint in a filter whose bias model excludes the true bias turns the bias into attitude.
  o.filter.ekf.imu = filter::ImuErrorModel::from_datasheet(0.1, 0.05, 10.0, 3000.0, 3600.0, 3600.0);
  o.filter.motion_interval_s = 0.1;
  std::function<std::unique_ptr<filter::MotionSource>()> make;
  if (oracle) {
    auto ref = std::make_shared<const eval::ReferenceTrack>(ds.reference);
    eval::OracleOptions opt;
    opt.kind = *oracle;
    make = [ref, opt]() { return std::make_unique<eval::ReferenceMotionSource>(ref, true, opt); };
  }
  return pipeline::run_in_memory(ds, o, {true, {20.0}, 2, 20.0, 0.0, {}}, {}, make);
}

}  // namespace

TEST(ReferenceMotion, OraclesBoundTheOutageAndLeaveTheGnssRunAlone) {
  const Dataset ds = test::with_reference_fixes(test::biased_weaving_drive(90.0, "sim"), 10);
  const pipeline::JobResult free_ins = run(ds, std::nullopt);
  ASSERT_EQ(free_ins.study.size(), 2u);
  std::map<eval::Oracle, std::vector<double>> end_m;
  for (const eval::Oracle k : {eval::Oracle::kLateral, eval::Oracle::kVelocity,
                               eval::Oracle::kVelocityHeading, eval::Oracle::kNedVelocity}) {
    const pipeline::JobResult r = run(ds, k);
    ASSERT_EQ(r.study.size(), 2u) << eval::oracle_name(k);
    // With GNSS the oracle is silent: the main run (no outages configured) is the free one's.
    EXPECT_EQ(r.rmse_horiz_with_gnss_m, free_ins.rmse_horiz_with_gnss_m) << eval::oracle_name(k);
    EXPECT_EQ(r.stats.motion_updates, 0u);
    for (const auto& o : r.study) end_m[k].push_back(o.horiz_end_m);
  }
  // Measured: free INS 0.40 / 0.37 m after 20 s; lateral 0.13 / 0.10, velocity 0.09 / 0.09,
  // with the heading 0.07 / 0.05, the NED velocity 0.005 / 0.014 m. Each oracle knows more than
  // the one before it.
  for (std::size_t i = 0; i < 2; ++i) {
    const double f = free_ins.study[i].horiz_end_m;
    EXPECT_GT(f, 0.2);
    EXPECT_LT(end_m[eval::Oracle::kLateral][i], 0.5 * f) << i;
    EXPECT_LT(end_m[eval::Oracle::kVelocity][i], end_m[eval::Oracle::kLateral][i]) << i;
    EXPECT_LT(end_m[eval::Oracle::kVelocityHeading][i], end_m[eval::Oracle::kVelocity][i]) << i;
    // The true velocity integrated over 20 s: centimetres.
    EXPECT_LT(end_m[eval::Oracle::kNedVelocity][i], 0.03) << i;
  }
}

TEST(ReferenceMotion, NamesParseAndBadNamesAreRefused) {
  EXPECT_EQ(eval::parse_oracle("velocity_heading", "--oracle"), eval::Oracle::kVelocityHeading);
  EXPECT_STREQ(eval::oracle_name(eval::Oracle::kNedVelocity), "ned_velocity");
  dkf::test::expect_input_error([] { eval::parse_oracle("perfect", "--oracle"); },
                                {"--oracle", "'perfect' is not an oracle", "ned_velocity"});
}
