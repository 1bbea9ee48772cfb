// The pipeline's run (pipeline/run.hpp): its outage-study branches equal separate runs with only
// that outage, with the non-holonomic constraint on (the branch is a copy of the filter); the
// preparation stage equals the whole-vector steps it replaced; the odometry metric does not depend
// on how the two tracks interleave.
#include <gtest/gtest.h>

#include "../eval/sim_drive.hpp"
#include "common/error.hpp"
#include "eval/odometry_stream.hpp"
#include "eval/statistics.hpp"
#include "io/formats/dataset_source.hpp"
#include "pipeline/job.hpp"
#include "pipeline/prepare/preparation.hpp"
#include "pipeline/prepare/time_alignment.hpp"
#include "pipeline/run.hpp"

using namespace dkf;

namespace {

Dataset sim_drive() {
  return test::with_reference_fixes(test::biased_weaving_drive(90.0, "sim"), 10);
}

pipeline::Options nhc_options() {
  pipeline::Options o;
  o.filter.ekf.imu = filter::ImuErrorModel::from_datasheet(0.1, 0.05, 5.0, 100.0, 3600.0, 3600.0);
  o.filter.nhc_sigma_mps = 0.1;
  o.filter.motion_interval_s = 0.25;
  return o;
}

}  // namespace

TEST(EkfStream, StudyBranchesEqualSeparateRunsWithTheConstraintOn) {
  const Dataset ds = sim_drive();
  const pipeline::Options o = nhc_options();
  const eval::StudyPlan plan{true, {10.0, 20.0}, 2, 20.0, 0.0, {}};
  const pipeline::JobResult res = pipeline::run_in_memory(ds, o, plan);
  ASSERT_EQ(res.study.size(), 4u);
  for (const auto& r : res.study) {
    pipeline::Options single = o;
    single.filter.outages.list = {r.window};
    const pipeline::JobResult s = pipeline::run_in_memory(ds, single, {false, {}, 0, 0.0, 0.0, {}});
    // The separate run's epochs inside the window (filter::Outage::scores_epoch: before the end,
    // where the returning fix is applied).
    std::vector<double> horiz;
    Eigen::Vector3d last = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < s.records.size(); ++i) {
      const double t = s.records[i].t_s;
      if (!r.window.scores_epoch(t) || !s.errors[i].valid) continue;
      horiz.push_back(s.errors[i].pos_ned_m.head<2>().norm());
      last = s.errors[i].pos_ned_m;
    }
    ASSERT_EQ(horiz, r.horiz_m) << r.window.start_s << "+" << r.window.length_s;
    EXPECT_EQ(last.head<2>().norm(), r.horiz_end_m);
    EXPECT_EQ(last.norm(), r.err3d_end_m);
    EXPECT_EQ(eval::rms(horiz), r.rmse_horiz_m);
    EXPECT_GT(r.horiz_end_m, 1e-3);  // the outage did drift (not a trivially zero comparison)
  }
  EXPECT_GT(res.stats.motion_updates, 300u);
}

// On an exact grid an IMU epoch and a fix fall on the outage's end: the fix is not hidden and is
// applied at that epoch, so the error there is GNSS-aided again. Both the run's configured outage
// and the study's branch score the last epoch before it.
TEST(EkfStream, AnOutageIsScoredAtItsLastEpochBeforeGnssReturns) {
  const Dataset ds = sim_drive();
  pipeline::Options o = nhc_options();
  o.filter.nhc_sigma_mps =
      0.0;  // a free-inertial outage drifts by metres, so the returning fix shows
  o.filter.outages.list = {{30.0, 10.0}};
  const pipeline::JobResult res = pipeline::run_in_memory(ds, o, {true, {10.0}, 1, 30.0, 0.0, {}});
  ASSERT_EQ(res.configured_outages.size(), 1u);
  ASSERT_EQ(res.study.size(), 1u);
  ASSERT_EQ(res.study[0].window.start_s, 30.0);
  std::size_t last = 0, at_end = 0;
  for (std::size_t i = 0; i < res.records.size(); ++i) {
    if (res.records[i].t_s < 40.0 - 0.005) last = i;
    if (std::abs(res.records[i].t_s - 40.0) < 1e-6) at_end = i;
  }
  ASSERT_EQ(at_end, last + 1);
  ASSERT_TRUE(res.records[at_end].gnss_used);  // the fix at 40.0 s came back
  const double h_last = res.errors[last].pos_ned_m.head<2>().norm();
  const double h_end = res.errors[at_end].pos_ned_m.head<2>().norm();
  EXPECT_GT(h_last, 0.5);
  EXPECT_LT(h_end, 0.5 * h_last);  // scored there, the outage would look half as bad or better
  EXPECT_EQ(res.configured_outages[0].horiz_end_m, h_last);
  EXPECT_EQ(res.study[0].horiz_end_m, h_last);
  std::size_t scored = 0;  // the epochs of 30.00 .. 39.99 s with a reference state (50 Hz truth)
  for (std::size_t i = 0; i < res.records.size(); ++i)
    scored +=
        res.errors[i].valid && res.configured_outages[0].window.scores_epoch(res.records[i].t_s);
  EXPECT_EQ(scored, 500u);
  EXPECT_EQ(res.study[0].horiz_m.size(), scored);
}

TEST(EkfStream, RecordsAndTotalsDoNotDependOnTheStudy) {
  // The main run is fed alongside the study's runs: they must not disturb it.
  const Dataset ds = sim_drive();
  pipeline::Options o = nhc_options();
  o.filter.outages.list = {{40.0, 15.0}};
  const auto with = pipeline::run_in_memory(ds, o, {true, {10.0}, 3, 20.0, 0.0, {}});
  const auto without = pipeline::run_in_memory(ds, o, {false, {}, 0, 0.0, 0.0, {}});
  ASSERT_EQ(with.records.size(), without.records.size());
  ASSERT_FALSE(with.study.empty());
  for (std::size_t i = 0; i < with.records.size(); ++i)
    ASSERT_EQ(with.records[i].nav.lat_rad, without.records[i].nav.lat_rad) << i;
  EXPECT_EQ(with.rmse_horiz_with_gnss_m, without.rmse_horiz_with_gnss_m);
  EXPECT_EQ(with.configured_outages[0].horiz_end_m, without.configured_outages[0].horiz_end_m);
}

namespace {

/// A constraint whose copies fail: the main run's source works, the study's branches (copies of the
/// main filter, run on the study's thread) throw once they are past 45 s.
class CopiesFail final : public filter::MotionSource {
 public:
  explicit CopiesFail(bool copy) : copy_(copy) {}
  void observe(const ImuSample& s) override {
    if (copy_ && s.t_s > 45.0) throw InputError("study branch failed at 45 s");
  }
  std::optional<filter::MotionMeasurement> measure(const filter::MotionContext&) override {
    return std::nullopt;
  }
  const filter::VehicleFrame& vehicle_frame() const override { return vf_; }
  std::unique_ptr<filter::MotionSource> clone() const override {
    return std::make_unique<CopiesFail>(true);
  }

 private:
  bool copy_;
  filter::VehicleFrame vf_;
};

}  // namespace

TEST(EkfStream, AnErrorOnTheStudysThreadReachesTheCaller) {
  const Dataset ds = sim_drive();
  const pipeline::Options o = nhc_options();
  const auto make = []() { return std::make_unique<CopiesFail>(false); };
  // Without the study nothing is copied and the run completes.
  EXPECT_NO_THROW(pipeline::run_in_memory(ds, o, {false, {}, 0, 0.0, 0.0, {}}, {}, make));
  try {
    pipeline::run_in_memory(ds, o, {true, {10.0}, 3, 20.0, 0.0, {}}, {}, make);
    FAIL() << "the study's error was lost";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("study branch failed"), std::string::npos) << e.what();
  }
}

TEST(RecordPreparation, EqualsScreeningThenGyroShiftThenTrimming) {
  Dataset ds = sim_drive();
  ds.imu.resize(3000);
  // A duplicate, a backward record and a gap, for the screening to act on.
  ds.imu.insert(ds.imu.begin() + 500, ds.imu[499]);
  ds.imu.insert(ds.imu.begin() + 900, ds.imu[700]);
  ds.imu.erase(ds.imu.begin() + 1500, ds.imu.begin() + 1560);
  for (const double lag : {0.037, -0.052}) {
    filter::TimeReport want_report;
    std::vector<ImuSample> want =
        pipeline::shift_gyro(filter::screen_imu_times(ds.imu, 0.25, want_report, 4), lag);
    const double t0 = 3.333;
    want.erase(want.begin(), std::find_if(want.begin(), want.end(),
                                          [t0](const ImuSample& s) { return s.t_s >= t0 - 1e-9; }));
    io::DatasetSource src(ds);
    pipeline::PreparationOptions po;
    po.drop_interpolated_imu = true;
    po.gyro_lag_s = lag;
    po.start_t_s = t0;
    pipeline::RecordPreparation prep(src, po);
    std::vector<ImuSample> got;
    ImuSample s;
    while (prep.next_imu(s)) got.push_back(s);
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < got.size(); ++i) {
      ASSERT_EQ(got[i].t_s, want[i].t_s) << i;
      ASSERT_EQ(got[i].gyro_b, want[i].gyro_b) << i << " lag " << lag;
      ASSERT_EQ(got[i].accel_b, want[i].accel_b) << i;
    }
    EXPECT_EQ(prep.report().duplicate, 1u);
    EXPECT_EQ(prep.report().backward, 1u);
    EXPECT_EQ(prep.report().gaps, 1u);
    EXPECT_EQ(prep.report().median_dt_s, want_report.median_dt_s);
    // The lag did move the gyro (not a trivially equal comparison).
    std::vector<ImuSample> plain = filter::screen_imu_times(ds.imu, 0.25, want_report, 4);
    plain.erase(plain.begin(), std::find_if(plain.begin(), plain.end(), [t0](const ImuSample& x) {
                  return x.t_s >= t0 - 1e-9;
                }));
    std::size_t differ = 0;
    for (std::size_t i = 0; i < got.size(); ++i) differ += got[i].gyro_b != plain[i].gyro_b;
    EXPECT_GT(differ, got.size() / 2);
  }
}

TEST(OdometryStream, InterleavingDoesNotChangeTheResult) {
  const Dataset ds = sim_drive();
  std::vector<NavState> est;
  for (const auto& r : ds.reference) {
    NavState e = r;
    e.lat_rad += 1e-9 * r.t_s;  // a slow drift for nonzero errors
    est.push_back(e);
  }
  eval::OdometryOptions opt;
  opt.lengths_m = {50, 100, 200};
  const auto whole = eval::evaluate_odometry(est, ds.reference, 10.0, opt);
  ASSERT_GT(whole.result.segments, 10u);
  // As the job feeds them: each estimate epoch after the reference states up to its time.
  eval::OdometryStream s(0.01, ds.reference.size(), 0.25, 10.0, opt);
  for (std::size_t i = 0; i < est.size(); ++i) {
    s.add_reference(ds.reference[i]);
    s.add_estimate(est[i]);
  }
  const auto streamed = s.finish();
  EXPECT_EQ(streamed.reference_frames, whole.reference_frames);
  EXPECT_EQ(streamed.result.segments, whole.result.segments);
  EXPECT_EQ(streamed.result.t_rel_pct, whole.result.t_rel_pct);
  EXPECT_EQ(streamed.result.r_rel_deg_per_100m, whole.result.r_rel_deg_per_100m);
  for (std::size_t k = 0; k < opt.lengths_m.size(); ++k)
    EXPECT_EQ(streamed.result.per_length[k].t_rel_pct, whole.result.per_length[k].t_rel_pct);
}
