// Branching the filter at an outage start gives exactly the result of a run that has only that
// outage.
#include <gtest/gtest.h>

#include "../eval/sim_drive.hpp"
#include "common/units.hpp"
#include "eval/outage_study.hpp"
#include "sim/scenarios.hpp"

using namespace dkf;
using namespace dkf::filter;

TEST(OutageStudy, BranchEqualsASeparateRunWithThatOutage) {
  auto tr = sim::generate_truth(sim::weaving(12.0), 0.85, 0.15, 100.0, 90.0, 50.0);
  // Rate errors so the outage has something to show: a gyro and an accelerometer bias.
  for (auto& s : tr.rates) {
    s.gyro_b += Eigen::Vector3d(2e-5, -1e-5, 3e-5);
    s.accel_b += Eigen::Vector3d(0.02, -0.01, 0.0);
  }
  const std::vector<GnssFix> gnss =
      dkf::test::exact_fixes(tr.truth, 5, Eigen::Vector3d::Constant(0.1));
  RunOptions o;
  o.ekf.imu = ImuErrorModel::from_datasheet(0.1, 0.05, 5.0, 100.0, 3600.0, 3600.0);
  auto imu = std::make_shared<std::vector<ImuSample>>(tr.rates);
  auto gp = std::make_shared<std::vector<GnssFix>>(gnss);
  const FilterRunner base(imu, gp, tr.truth.front(), o);
  const eval::ReferenceTrack ref(tr.truth);
  const std::vector<Outage> outages{{30.0, 10.0}, {45.0, 20.0}};
  const auto res = eval::run_outage_study(base, ref, outages);
  ASSERT_EQ(res.size(), 2u);
  for (const auto& r : res) {
    RunOptions oo = o;
    oo.outages.list = {r.window};
    FilterRunner single(imu, gp, tr.truth.front(), oo);
    NavState last;
    while (!single.done() && single.next_time() < r.window.end_s() - filter::kFixTimeSlack_s)
      last = single.step().nav;
    const double e = eval::position_error_ned(last, *ref.at(last.t_s)).head<2>().norm();
    EXPECT_DOUBLE_EQ(e, r.horiz_end_m);
    EXPECT_GT(r.horiz_end_m, 0.01);  // the outage did drift (not a trivially zero comparison)
  }
}

TEST(OutagePlan, SpreadsOutagesAndAvoidsGaps) {
  TimeReport rep;
  rep.events.push_back({TimeEvent::Kind::kGap, 0, 201.5, 1.5});  // gap 200..201.5
  const auto plan = eval::plan_outages({10.0, 60.0}, 10, 30.0, 480.0, rep);
  EXPECT_EQ(plan.size(), 20u);
  for (const auto& o : plan) {
    EXPECT_GE(o.start_s, 30.0);
    EXPECT_LE(o.end_s(), 480.0);
    EXPECT_FALSE(o.start_s < 203.5 && o.end_s() > 198.0) << o.start_s << " " << o.length_s;
  }
}
