// The outage study (pipeline/outage_branches.hpp): branching the run at an outage start gives
// exactly the result of a run that has only that outage (with the motion constraint on:
// test_run_stream.cpp; with a learned source: tests/motion/test_learned_source.cpp); the plan of
// outages keeps clear of data gaps.
#include <gtest/gtest.h>

#include "../eval/sim_drive.hpp"
#include "common/units.hpp"
#include "eval/outage_study.hpp"
#include "pipeline/job.hpp"

using namespace dkf;
using namespace dkf::filter;

namespace {

/// The horizontal error at the last epoch a study scores for window w (Outage::scores_epoch), in a
/// run whose only outage is w.
double single_run_end_error(const Dataset& ds, const pipeline::Options& o, const Outage& w) {
  pipeline::Options oo = o;
  oo.filter.outages.list = {w};
  eval::StudyPlan none;
  none.enabled = false;
  const pipeline::JobResult r = pipeline::run_in_memory(ds, oo, none);
  double last = -1.0;
  for (std::size_t i = 0; i < r.records.size(); ++i)
    if (r.records[i].t_s < w.end_s() - filter::kFixTimeSlack_s && r.errors[i].valid)
      last = r.errors[i].pos_ned_m.head<2>().norm();
  return last;
}

void expect_branches_equal_single_runs(const Dataset& ds, const pipeline::Options& o,
                                       const std::vector<Outage>& outages) {
  eval::StudyPlan plan;
  plan.windows = outages;
  const pipeline::JobResult study = pipeline::run_in_memory(ds, o, plan);
  ASSERT_EQ(study.study.size(), outages.size());
  for (const auto& r : study.study) {
    EXPECT_DOUBLE_EQ(single_run_end_error(ds, o, r.window), r.horiz_end_m);
    EXPECT_GT(r.horiz_end_m, 1e-3);  // the outage did drift (not a trivially zero comparison)
  }
}

pipeline::Options study_options() {
  pipeline::Options o;
  o.filter.ekf.imu = ImuErrorModel::from_datasheet(0.1, 0.05, 5.0, 100.0, 3600.0, 3600.0);
  return o;
}

}  // namespace

TEST(OutageStudy, BranchEqualsASeparateRunWithThatOutage) {
  // Rate errors so the outage has something to show: a gyro and an accelerometer bias.
  const Dataset ds = test::with_reference_fixes(test::biased_weaving_drive(90.0, "weaving"), 5);
  expect_branches_equal_single_runs(ds, study_options(), {{30.0, 10.0}, {45.0, 20.0}});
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
