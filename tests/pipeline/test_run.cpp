// The pipeline's run (pipeline/run.hpp) on simulated data with exact truth: the records of an
// in-memory data set through the preparation stage into the filter, each epoch scored against the
// reference.
#include <gtest/gtest.h>

#include <cstdio>

#include "../eval/sim_drive.hpp"
#include "common/error.hpp"
#include "common/units.hpp"
#include "geodesy/wgs84.hpp"
#include "pipeline/job.hpp"
#include "sim/scenarios.hpp"

using namespace dkf;
using namespace dkf::filter;

namespace {

/// A weaving drive at 100 Hz with exact rates, its truth as the reference and an exact fix every
/// 0.1 s.
Dataset exact_drive(double duration_s) {
  const sim::TruthRun truth =
      sim::generate_truth(sim::weaving(12.0), 48.98 * units::kDegToRad, 8.47 * units::kDegToRad,
                          120.0, duration_s, 100.0);
  Dataset ds;
  ds.name = "exact weaving drive";
  ds.imu = truth.rates;
  ds.reference = truth.truth;
  ds.gnss = dkf::test::exact_fixes(truth.truth, 10, Eigen::Vector3d(0.05, 0.05, 0.1));
  return ds;
}

pipeline::Options run_options() {
  pipeline::Options o;
  o.filter.ekf.imu = ImuErrorModel::from_datasheet(0.05, 0.02, 0.5, 20.0, 3600.0, 3600.0);
  return o;
}

pipeline::JobResult run_without_study(const Dataset& ds, const pipeline::Options& o) {
  eval::StudyPlan none;
  none.enabled = false;
  return pipeline::run_in_memory(ds, o, none);
}

/// The largest 3D position error over the epochs with t_s in [t0_s, t1_s].
double worst_error(const pipeline::JobResult& r, double t0_s = -1e9, double t1_s = 1e9) {
  double worst = 0.0;
  for (std::size_t i = 0; i < r.records.size(); ++i)
    if (r.errors[i].valid && r.records[i].t_s >= t0_s && r.records[i].t_s <= t1_s)
      worst = std::max(worst, r.errors[i].pos_ned_m.norm());
  return worst;
}

}  // namespace

TEST(Run, StaysOnTheTruthWithExactData) {
  const Dataset ds = exact_drive(120.0);
  const pipeline::JobResult r = run_without_study(ds, run_options());
  const double worst = worst_error(r);
  std::printf("largest position error over 120 s with exact data: %.2e m\n", worst);
  // Measured 4.5e-6 m (the strapdown's integration error at 100 Hz; Release, x86-64): the bound is
  // about ten times that.
  EXPECT_LT(worst, 5e-5);
  EXPECT_EQ(r.stats.gnss_used, ds.gnss.size());
  EXPECT_EQ(r.records.size(), ds.imu.size());
}

TEST(Run, BridgesADataGapWithNoFixInItByInterpolatingTheRates) {
  Dataset ds = exact_drive(120.0);
  // 1.6 s of IMU records missing around t = 60 s, as in KITTI's 100 Hz stream, and no fix arrives
  // in the gap either: only the interpolation of the rates across it carries the solution.
  std::vector<ImuSample> imu;
  for (const auto& x : ds.imu)
    if (x.t_s < 60.0 || x.t_s > 61.6) imu.push_back(x);
  ds.imu = imu;
  std::vector<GnssFix> fixes;
  for (const auto& f : ds.gnss)
    if (f.t_s < 59.95 || f.t_s > 61.65) fixes.push_back(f);
  ds.gnss = fixes;
  const pipeline::JobResult r = run_without_study(ds, run_options());
  ASSERT_EQ(r.stats.gaps.size(), 1u);
  EXPECT_NEAR(r.stats.gaps[0].length_s, 1.61, 0.011);
  // The first epoch after the gap, before a fix corrects it.
  const double after_gap = worst_error(r, 61.6, 61.65);
  std::printf("position error just after a 1.6 s gap with no fix in it: %.3e m\n", after_gap);
  // The weaving drive's rates are smooth (a 12 m/s sine), so linear interpolation across 1.6 s
  // errs by a few millimetres: measured 4.2e-3 m (Release, x86-64); the bound is ten times that.
  EXPECT_GT(after_gap,
            worst_error(run_without_study(exact_drive(120.0), run_options()), 61.6, 61.65));
  EXPECT_LT(after_gap, 0.04);
}

TEST(Run, InnovationGateKeepsASingleWrongFixFromPullingTheSolution) {
  Dataset ds = exact_drive(60.0);
  // A 50 m northward jump in one fix at t = 30 s.
  for (auto& f : ds.gnss)
    if (std::abs(f.t_s - 30.0) < 1e-6) f.lat_rad += 50.0 / geodesy::radii(f.lat_rad).R_M_m;
  for (double gate : {0.0, 16.27}) {
    pipeline::Options o = run_options();
    o.filter.ekf.innovation_gate_chi2 = gate;
    const pipeline::JobResult r = run_without_study(ds, o);
    const double worst = worst_error(r);
    std::printf("gate %.2f: rejected %zu fixes, largest error %.3e m\n", gate,
                r.stats.gnss_rejected, worst);
    if (gate > 0.0) {
      EXPECT_EQ(r.stats.gnss_rejected, 1u);
      // Measured 4.3e-6 m: the wrong fix moved nothing (the exact-data error; bound ten times it).
      EXPECT_LT(worst, 5e-5);
    } else {
      EXPECT_GT(worst, 1.0);  // without the gate the jump does pull the solution
    }
  }
}

TEST(Run, OutagesHideFixesAndTheFilterOnlyPredicts) {
  const Dataset ds = exact_drive(60.0);
  pipeline::Options o = run_options();
  o.filter.outages.list = {{20.0, 10.0}};
  const pipeline::JobResult r = run_without_study(ds, o);
  std::size_t hidden = 0;
  for (const auto& rec : r.records) hidden += rec.in_outage ? 1 : 0;
  EXPECT_EQ(hidden, 100u);  // the epochs of the hidden fixes: 10 s at 10 Hz
  EXPECT_EQ(r.stats.gnss_hidden, 100u);
}

TEST(Run, PreparationSettingsReachThePreparationStage) {
  // A gyro lag given in the options re-times the gyro: exact data with a lag applied is no longer
  // exact, so the error grows (the filter alone, which never sees the preparation's settings,
  // could not do this).
  const Dataset ds = exact_drive(30.0);
  pipeline::Options lagged = run_options();
  lagged.prepare.gyro_lag_s = 0.05;
  EXPECT_GT(worst_error(run_without_study(ds, lagged)),
            100.0 * worst_error(run_without_study(ds, run_options())));
}

TEST(Run, NaNInTheDataStopsWithTheEpochNamed) {
  Dataset ds = exact_drive(5.0);
  ds.imu[250].accel_b.x() = std::nan("");
  try {
    run_without_study(ds, run_options());
    FAIL() << "expected a NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("epoch 25"), std::string::npos) << e.what();
  }
}

// A default-constructed error model has zero bias sigmas: the filter says so up front instead of
// stopping at the first epoch with a numerical-health message.
TEST(Run, RejectsZeroInitialVarianceNamingTheState) {
  FilterOptions opt;
  opt.ekf.imu = ImuErrorModel{};  // all zero (the options' default is a data sheet's)
  try {
    Filter f(NavState{}, opt);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("accelerometer bias variance is 0"), std::string::npos)
        << e.what();
  }
}
