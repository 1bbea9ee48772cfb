// The learned motion source: silent until its window is full, silent (and counted) after a
// non-finite record or a gap, the stop and speed measurements chosen by MotionUse, and a clone
// that continues on its own.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/rotation.hpp"
#include "motion/learned_source.hpp"

using namespace dkf;
using namespace dkf::motion;

namespace {

/// A network whose output is its head bias only (all weights zero): a known measurement.
MotionModel constant_model(const Head& out) {
  learn::ConvNetSpec spec;
  spec.input_channels = 6;
  spec.head_size = kHeadSize;
  spec.layers = {{4, 3, 1}, {4, 3, 2}};
  MotionModel m{learn::ConvNet<float>(spec, 3),
                HeadSpec{},
                Eigen::Matrix3d::Identity(),
                Eigen::Vector3d::Zero(),
                100.0,
                {},
                {}};
  m.net.parameters().setZero();
  auto b = m.net.parameter("head.bias");
  for (int k = 0; k < kHeadSize; ++k) b(k, 0) = static_cast<float>(out[k]);
  m.head.speed_mean_mps = 10.0;
  m.head.speed_std_mps = 2.0;
  return m;
}

ImuSample sample(double t) {
  ImuSample s;
  s.t_s = t;
  s.accel_b = Eigen::Vector3d(0.1, 0.0, -9.8);
  return s;
}

/// Every learned measurement, the learned speed included (off by default).
MotionUse all_measurements() {
  MotionUse u;
  u.speed = true;
  return u;
}

}  // namespace

TEST(LearnedMotion, TheDefaultLeavesTheLearnedSpeedOut) {
  // docs/motion.md: the learned forward speed hurt on every drive; the constraint and stops stay.
  const MotionUse u;
  EXPECT_TRUE(u.nhc);
  EXPECT_FALSE(u.speed);
  EXPECT_TRUE(u.stops);
  const MotionModel m = constant_model({0.0, 0.0, 0.5, 0.0, -6.0});
  LearnedMotion src(m, u);
  for (int i = 0; i < m.net.receptive_field(); ++i) src.observe(sample(0.01 * i));
  const auto meas = src.measure({});
  ASSERT_TRUE(meas.has_value());
  EXPECT_FALSE(meas->forward_speed_mps.has_value());
  EXPECT_TRUE(meas->sigma_lat_up_mps.has_value());
}

TEST(LearnedMotion, SilentUntilTheWindowIsFullThenMeasures) {
  const MotionModel m = constant_model({0.0, 0.0, 0.5, 0.0, -6.0});
  LearnedMotion src(m, all_measurements());
  const int rf = m.net.receptive_field();
  ASSERT_EQ(rf, 7);
  for (int i = 0; i < rf - 1; ++i) {
    src.observe(sample(0.01 * i));
    EXPECT_FALSE(src.measure({}).has_value());
  }
  src.observe(sample(0.01 * (rf - 1)));
  const auto meas = src.measure({});
  ASSERT_TRUE(meas.has_value());
  EXPECT_FALSE(meas->stationary);
  ASSERT_TRUE(meas->forward_speed_mps.has_value());
  EXPECT_NEAR(*meas->forward_speed_mps, 11.0, 1e-6);  // 10 + 2 * 0.5
  const HeadOutput o = decode(m.head, {0.0, 0.0, 0.5, 0.0, -6.0});
  EXPECT_NEAR(meas->sigma_lat_up_mps->x(), o.sigma_lat_mps, 1e-6);
  EXPECT_NEAR(meas->sigma_forward_mps, o.sigma_forward_mps, 1e-6);
}

TEST(LearnedMotion, ANonFiniteRecordOrAGapRestartsTheWindow) {
  LearnedMotion src(constant_model({0.0, 0.0, 0.0, 0.0, -6.0}), MotionUse{});
  double t = 0.0;
  for (int i = 0; i < 20; ++i, t += 0.01) src.observe(sample(t));
  ASSERT_TRUE(src.measure({}).has_value());
  ImuSample bad = sample(t);
  bad.gyro_b.x() = std::numeric_limits<double>::quiet_NaN();
  src.observe(bad);
  t += 0.01;
  EXPECT_FALSE(src.measure({}).has_value());
  EXPECT_EQ(src.resets(), 1u);
  for (int i = 0; i < 6; ++i, t += 0.01) src.observe(sample(t));
  EXPECT_FALSE(src.measure({}).has_value());  // 6 of 7 records since the restart
  src.observe(sample(t));
  t += 0.01;
  EXPECT_TRUE(src.measure({}).has_value());
  src.observe(sample(t + 1.0));  // a 1 s gap
  EXPECT_FALSE(src.measure({}).has_value());
  EXPECT_EQ(src.resets(), 2u);
}

TEST(LearnedMotion, StopsAndAblationsFollowMotionUse) {
  const MotionModel still = constant_model({0.0, 0.0, -5.0, 0.0, 4.0});  // p = 0.98
  MotionUse use;
  LearnedMotion a(still, use);
  for (int i = 0; i < 10; ++i) a.observe(sample(0.01 * i));
  auto m = a.measure({});
  ASSERT_TRUE(m && m->stationary);
  EXPECT_EQ(m->sigma_zupt_mps, use.sigma_zupt_mps);
  use.stops = false;
  use.speed = false;
  LearnedMotion b(still, use);
  for (int i = 0; i < 10; ++i) b.observe(sample(0.01 * i));
  m = b.measure({});
  ASSERT_TRUE(m.has_value());
  EXPECT_FALSE(m->stationary);
  EXPECT_FALSE(m->forward_speed_mps.has_value());
  EXPECT_TRUE(m->sigma_lat_up_mps.has_value());
  EXPECT_GT(m->p_stationary, 0.95);
}

TEST(LearnedMotion, ACloneKeepsItsOwnWindow) {
  LearnedMotion a(constant_model({0.0, 0.0, 0.0, 0.0, -6.0}), MotionUse{});
  for (int i = 0; i < 10; ++i) a.observe(sample(0.01 * i));
  auto b = a.clone();
  ImuSample bad = sample(0.1);
  bad.accel_b.x() = std::numeric_limits<double>::infinity();
  a.observe(bad);
  EXPECT_FALSE(a.measure({}).has_value());
  b->observe(sample(0.1));
  EXPECT_TRUE(b->measure({}).has_value());
}

#include "../eval/sim_drive.hpp"
#include "eval/outage_study.hpp"
#include "pipeline/job.hpp"
#include "sim/scenarios.hpp"

TEST(LearnedMotion, OutageStudyWithTheLearnedSourceEqualsSeparateRuns) {
  // The study branches copies of one run; with a learned source (its window state included) each
  // branch must be what a run with only that outage gives.
  auto tr = sim::generate_truth(sim::weaving(12.0), 0.85, 0.15, 100.0, 60.0, 100.0);
  for (auto& s : tr.rates) s.accel_b += Eigen::Vector3d(0.02, -0.01, 0.0);
  const std::vector<GnssFix> gnss = test::exact_fixes(tr.truth, 10, Eigen::Vector3d::Constant(0.1));
  pipeline::Options o;
  o.filter.ekf.imu = filter::ImuErrorModel::from_datasheet(0.1, 0.05, 5.0, 100.0, 3600.0, 3600.0);
  o.filter.motion_interval_s = 0.1;
  Dataset ds;
  ds.imu = tr.rates;
  ds.gnss = gnss;
  ds.reference = tr.truth;
  const MotionModel model = constant_model({0.0, 0.0, 0.4, -1.0, -6.0});
  const pipeline::MotionFactory make = [&model] {
    return std::make_unique<LearnedMotion>(model, all_measurements());
  };
  eval::StudyPlan plan;
  plan.windows = {{20.05, 10.0}, {33.3, 15.0}};
  const pipeline::JobResult study = pipeline::run_in_memory(ds, o, plan, {}, make);
  ASSERT_EQ(study.study.size(), 2u);
  for (const auto& r : study.study) {
    pipeline::Options oo = o;
    oo.filter.outages.list = {r.window};
    eval::StudyPlan none;
    none.enabled = false;
    const pipeline::JobResult single = pipeline::run_in_memory(ds, oo, none, {}, make);
    double last = -1.0;
    for (std::size_t i = 0; i < single.records.size(); ++i)
      if (single.records[i].t_s < r.window.end_s() - filter::kFixTimeSlack_s)
        last = single.errors[i].pos_ned_m.head<2>().norm();
    EXPECT_DOUBLE_EQ(last, r.horiz_end_m);
    EXPECT_GT(single.stats.motion_updates, 100u);
  }
}

TEST(LearnedMotion, TheModelsSigmaCalibrationIsApplied) {
  const Head z{0.3, -0.2, 0.0, 0.0, -6.0};
  MotionModel m = constant_model(z);
  const HeadOutput o = decode(m.head, z);
  m.nhc_calibration.log_scale = Eigen::Vector2d(0.7, std::log(0.25));
  m.nhc_calibration.exponent = Eigen::Vector2d(0.5, 0.0);
  MotionUse use;
  use.speed = use.stops = false;
  use.nhc_sigma_scale = 2.0;
  LearnedMotion src(m, use);
  for (int i = 0; i < m.net.receptive_field(); ++i) src.observe(sample(0.01 * i));
  const auto meas = src.measure({});
  ASSERT_TRUE(meas && meas->sigma_lat_up_mps);
  // log s' = a + b log s per axis, then the run's scale; exponent 0 is a fixed sigma.
  EXPECT_NEAR(meas->sigma_lat_up_mps->x(), 2.0 * std::exp(0.7) * std::sqrt(o.sigma_lat_mps), 1e-6);
  EXPECT_NEAR(meas->sigma_lat_up_mps->y(), 2.0 * 0.25, 1e-6);
}

TEST(LearnedMotion, ConstrainsTheModelsPointUnlessTheConfigurationNamesOne) {
  MotionModel m = constant_model({0.0, 0.0, 0.0, 0.0, -6.0});
  m.C_bv = dcm_from_euler(Eigen::Vector3d(0.0, 0.01, 0.02));
  m.lever_b_m = Eigen::Vector3d(0.7, 0.0, -0.1);
  const LearnedMotion from_model(m, MotionUse{});
  EXPECT_EQ(from_model.vehicle_frame().lever_b_m, m.lever_b_m);
  EXPECT_EQ(from_model.vehicle_frame().C_bv, m.C_bv);
  MotionUse u;
  u.lever_b_m = Eigen::Vector3d(1.5, 0.0, 0.0);  // motion.lever_arm_m
  EXPECT_EQ(LearnedMotion(m, u).vehicle_frame().lever_b_m, *u.lever_b_m);
}
