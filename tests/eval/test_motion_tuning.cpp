// Tuning through the filter (eval/motion_tuning.hpp): the bounded search finds a known minimum and
// treats a failed evaluation as worst; the IMU-only metric is the one `dkf ekf --imu-only` reports;
// and on a simulated car drive whose vertical body velocity is not zero, tuning the two fixed
// constraint sigmas from a weak start lowers the dead-reckoning error, tightening the lateral
// constraint and relaxing the vertical one. The outage objective is the job's own study, scored as
// a geometric mean of its medians. BOBYQA reaches tens of parameters, and trains a motion network's
// sigma rows (motion/sigma_rows.hpp) through the filter on the same car.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "common/error.hpp"
#include "motion/filter_noise_calibration.hpp"
#include "motion/learned_source.hpp"
#include "motion/sigma_rows.hpp"
#include "pipeline/job.hpp"
#include "sim_drive.hpp"
#include "studies/motion_tuning.hpp"

using namespace dkf;

namespace {

Dataset sim_car() {
  return test::biased_weaving_drive(120.0, "sim car");
}

pipeline::Options options() {
  pipeline::Options o;
  o.filter.ekf.imu = filter::ImuErrorModel::from_datasheet(0.1, 0.05, 5.0, 100.0, 3600.0, 3600.0);
  o.filter.motion_interval_s = 0.1;
  return o;
}

pipeline::MotionFactory fixed(double lat, double up) {
  return [lat, up]() { return std::make_unique<filter::FixedNhc>(lat, up); };
}

}  // namespace

TEST(Minimise, FindsABoundedMinimumAndRanksFailuresLast) {
  int calls = 0;
  const auto f = [&](const std::vector<double>& x) {
    ++calls;
    if (x[0] > 2.5) return std::nan("");  // a run that failed
    return (x[0] - 1.0) * (x[0] - 1.0) + 3.0 * (x[1] + 0.5) * (x[1] + 0.5) + 0.25;
  };
  studies::SearchOptions so;
  so.max_evaluations = 200;
  so.initial_step = 1.0;
  const studies::SearchResult r = studies::minimise(f, {2.0, 1.0}, {-3.0, -3.0}, {3.0, 3.0}, so);
  EXPECT_NEAR(r.best.x[0], 1.0, 1e-2);
  EXPECT_NEAR(r.best.x[1], -0.5, 1e-2);
  EXPECT_NEAR(r.best.objective, 0.25, 1e-3);
  EXPECT_EQ(r.start.x, (std::vector<double>{2.0, 1.0}));
  EXPECT_EQ(static_cast<int>(r.trace.size()), calls);
  EXPECT_LE(calls, 200);
  // The minimum on a bound.
  const studies::SearchResult b = studies::minimise(f, {2.0, 0.0}, {1.5, -3.0}, {3.0, 3.0}, so);
  EXPECT_NEAR(b.best.x[0], 1.5, 1e-2);
  EXPECT_THROW(studies::minimise(f, {4.0, 0.0}, {-3.0, -3.0}, {3.0, 3.0}), std::invalid_argument);
  EXPECT_THROW(studies::minimise(f, {0.0}, {-3.0, -3.0}, {3.0, 3.0}), std::invalid_argument);
}

TEST(Minimise, BobyqaReachesTwentyParametersWhereTheSimplexStalls) {
  // A coupled quadratic in 20 unknowns with its minimum at x_i = 0.1 i - 1 and a failed region.
  constexpr int n = 20;
  const auto f = [](const std::vector<double>& x) {
    if (x[0] > 2.5) return std::nan("");
    double s = 0.5;
    for (int i = 0; i < n; ++i) {
      const double d = x[i] - (0.1 * i - 1.0);
      s += (1.0 + 0.2 * i) * d * d;
      if (i > 0) s += 0.3 * d * (x[i - 1] - (0.1 * (i - 1) - 1.0));
    }
    return s;
  };
  const std::vector<double> x0(n, 1.0), lo(n, -3.0), hi(n, 3.0);
  studies::SearchOptions so;
  so.max_evaluations = 300;
  so.initial_step = 0.5;
  so.method = studies::SearchMethod::bobyqa;
  const studies::SearchResult r = studies::minimise(f, x0, lo, hi, so);
  EXPECT_LE(static_cast<int>(r.trace.size()), 300);
  EXPECT_NEAR(r.best.objective, 0.5, 1e-4);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(r.best.x[i], 0.1 * i - 1.0, 1e-2) << i;
  so.method = studies::SearchMethod::nelder_mead;
  const studies::SearchResult nm = studies::minimise(f, x0, lo, hi, so);
  EXPECT_GT(nm.best.objective - 0.5, 100.0 * (r.best.objective - 0.5));
  // A quadratic model needs 2n + 1 points before its first step.
  so.method = studies::SearchMethod::bobyqa;
  so.max_evaluations = 2 * n + 1;
  EXPECT_THROW(studies::minimise(f, x0, lo, hi, so), std::invalid_argument);
  // A failure counts as worse than every finite run (a penalty, which bends the quadratic model
  // there), and the search goes on past it.
  std::vector<double> near_failure(n, 1.0);
  near_failure[0] = 2.4;
  so.max_evaluations = 300;
  const studies::SearchResult b = studies::minimise(f, near_failure, lo, hi, so);
  ASSERT_TRUE(std::isfinite(b.start.objective));
  EXPECT_LT(b.best.objective - 0.5, 0.02 * (b.start.objective - 0.5))
      << "start " << b.start.objective << ", best " << b.best.objective;
  EXPECT_LT(b.best.x[0], 2.5);
}

TEST(MotionTuning, ImuOnlyMetricIsTheJobsAndTheTunedConstraintBeatsAWeakOne) {
  const Dataset ds = sim_car();
  const pipeline::Options o = options();
  const studies::TuningDrive drive = studies::make_tuning_drive(ds, o);

  // The same figure as the job `dkf ekf --imu-only` runs.
  pipeline::Options io = o;
  io.imu_only = true;
  eval::StudyPlan none;
  none.enabled = false;
  const pipeline::JobResult job = pipeline::run_in_memory(ds, io, none, {}, fixed(0.3, 0.3));
  ASSERT_TRUE(job.odometry.has_value());
  const eval::OdometryResult direct = studies::imu_only_odometry(drive, o, fixed(0.3, 0.3));
  ASSERT_GT(direct.segments, 0u);
  EXPECT_EQ(direct.t_rel_pct, job.odometry->result.t_rel_pct);

  // From a constraint too weak to matter (5 m/s on both axes).
  const auto objective = [&](const std::vector<double>& x) {
    return studies::imu_only_odometry(drive, o, fixed(std::exp(x[0]), std::exp(x[1]))).t_rel_pct;
  };
  studies::SearchOptions so;
  so.max_evaluations = 40;
  so.initial_step = 1.5;
  const double l0 = std::log(5.0);
  const studies::SearchResult r = studies::minimise(
      objective, {l0, l0}, {std::log(1e-3), std::log(1e-3)}, {std::log(10.0), std::log(10.0)}, so);
  ASSERT_TRUE(std::isfinite(r.start.objective));
  EXPECT_LT(r.best.objective, 0.8 * r.start.objective)
      << "start " << r.start.objective << " %, best " << r.best.objective << " % at "
      << std::exp(r.best.x[0]) << ", " << std::exp(r.best.x[1]) << " m/s";
  // The truth's lateral body velocity is zero, its vertical one is not (up to 0.7 m/s): the search
  // tightens the lateral constraint and relaxes the vertical one.
  EXPECT_LT(std::exp(r.best.x[0]), 1.0);
  EXPECT_GT(std::exp(r.best.x[1]), 2.0);
}

TEST(MotionTuning, TheImuErrorModelsFactorsFindAnAccelerometerBiasTheConfigurationUnderstates) {
  // The simulated car's accelerometers carry a 0.02 m/s^2 bias; the options claim a steady-state
  // sigma of 100 mGal (0.001 m/s^2), so the constraint's updates cannot move the bias estimate
  // far. The four factors, tuned through the filter with the constraint fixed, must raise the
  // accelerometer bias's and lower the dead-reckoning error by a tenth at least (measured: 2.60 to
  // 2.23 %, the factor 4.6; `dkf motion tune`, tune_mode filter_noise, composes the same parts).
  const Dataset ds = sim_car();
  const pipeline::Options o = options();
  const studies::TuningDrive drive = studies::make_tuning_drive(ds, o);
  const auto objective = [&](const std::vector<double>& x) {
    motion::FilterNoiseCalibration c;
    c.log_scale = Eigen::Vector4d(x[0], x[1], x[2], x[3]);
    pipeline::Options scaled = o;
    c.apply(scaled.filter);
    return studies::imu_only_odometry(drive, scaled, fixed(0.3, 0.3)).t_rel_pct;
  };
  studies::SearchOptions so;
  so.max_evaluations = 40;
  so.initial_step = 1.0;
  const studies::SearchResult r =
      studies::minimise(objective, {0.0, 0.0, 0.0, 0.0}, {-3, -3, -3, -3}, {3, 3, 3, 3}, so);
  ASSERT_TRUE(std::isfinite(r.start.objective));
  EXPECT_LT(r.best.objective, 0.9 * r.start.objective)
      << "start " << r.start.objective << " %, best " << r.best.objective << " % at " << r.best.x[0]
      << ", " << r.best.x[1] << ", " << r.best.x[2] << ", " << r.best.x[3];
  EXPECT_GT(std::exp(r.best.x[3]), 2.0) << "accelerometer bias factor";
}

TEST(MotionTuning, TheNetworksSigmaRowsTrainedThroughTheFilterBeatAWeakStart) {
  // A small network whose sigma rows say 5 m/s on both axes whatever it sees (weights zero): as for
  // the fixed sigmas above, training the rows through the filter must lower the dead-reckoning
  // error, tightening the lateral constraint and relaxing the vertical one.
  learn::ConvNetSpec spec;
  spec.layers = {{4, 3, 1}};
  spec.head_size = motion::kHeadSize;
  motion::MotionModel m{learn::ConvNet<float>(spec, 3),
                        {},
                        Eigen::Matrix3d::Identity(),
                        Eigen::Vector3d::Zero(),
                        100.0,
                        {},
                        {}};
  m.head.sigma_lat_max_mps = 20.0;
  const std::vector<Eigen::Index> rows = motion::sigma_row_parameters(m.net);
  ASSERT_EQ(rows.size(), 2u * (4u + 1u));
  const double a = std::log(m.head.sigma_lat_min_mps), b = std::log(m.head.sigma_lat_max_mps);
  const double s5 = (std::log(5.0) - a) / (b - a);
  for (std::size_t i = 0; i < rows.size(); ++i) m.net.parameters()(rows[i]) = 0.0f;
  m.net.parameters()(rows[8]) = m.net.parameters()(rows[9]) =
      static_cast<float>(std::log(s5 / (1.0 - s5)));
  motion::MotionUse use;
  use.speed = use.stops = false;

  const Dataset ds = sim_car();
  const pipeline::Options o = options();
  const studies::TuningDrive drive = studies::make_tuning_drive(ds, o);
  const auto sigmas_of = [&](const std::vector<double>& x) {
    motion::Head z{};
    const learn::ConvNet<float> net = motion::with_deltas(m.net, rows, x);
    const learn::Vec<float>& p = net.parameters();
    z[0] = p(rows[8]);
    z[1] = p(rows[9]);  // the biases: with features of zero weight, the sigmas themselves
    const motion::HeadOutput h = motion::decode(m.head, z);
    return std::make_pair(h.sigma_lat_mps, h.sigma_up_mps);
  };
  ASSERT_NEAR(sigmas_of(std::vector<double>(10, 0.0)).first, 5.0, 1e-5);
  const auto objective = [&](const std::vector<double>& x) {
    motion::MotionModel mx = m;
    mx.net = motion::with_deltas(m.net, rows, x);
    return studies::imu_only_odometry(
               drive, o, [&mx, &use]() { return std::make_unique<motion::LearnedMotion>(mx, use); })
        .t_rel_pct;
  };
  studies::SearchOptions so;
  so.method = studies::SearchMethod::bobyqa;
  so.max_evaluations = 60;
  so.initial_step = 1.0;
  const studies::SearchResult r =
      studies::minimise(objective, std::vector<double>(10, 0.0), std::vector<double>(10, -4.0),
                        std::vector<double>(10, 4.0), so);
  ASSERT_TRUE(std::isfinite(r.start.objective));
  EXPECT_LT(r.best.objective, 0.8 * r.start.objective)
      << "start " << r.start.objective << " %, best " << r.best.objective << " %";
  // The biases alone say which way each axis went (the weights multiply features of either sign).
  const auto [lat, up] = sigmas_of(r.best.x);
  EXPECT_LT(lat, 5.0);
  EXPECT_LT(lat, up);
}

TEST(MotionTuning, ADriveWithoutReferenceAttitudeIsRefusedByName) {
  Dataset ds = sim_car();
  ds.reference_has_attitude = false;
  try {
    studies::make_tuning_drive(ds, options());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sim car"), std::string::npos);
  }
}

TEST(MotionTuning, TheOutageObjectiveIsTheJobsStudyScoredAsAGeometricMean) {
  const Dataset ds = test::with_reference_fixes(test::biased_weaving_drive(150.0, "sim car"), 10);
  const pipeline::Options o = options();
  const studies::TuningDrive drive = studies::make_tuning_drive(ds, o);
  eval::StudyPlan plan;
  plan.lengths_s = {30.0, 60.0};
  plan.per_length = 2;
  plan.first_start_s = 20.0;
  const pipeline::JobResult job = pipeline::run_in_memory(ds, o, plan, {}, fixed(0.3, 0.3));
  plan.enabled = false;  // the tuning runs the study whatever the configuration says
  const std::vector<eval::OutageSummary> s =
      studies::outage_study_summary(drive, o, plan, fixed(0.3, 0.3));
  ASSERT_EQ(s.size(), 2u);
  ASSERT_EQ(job.study_summary.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(s[i].length_s, job.study_summary[i].length_s);
    EXPECT_EQ(s[i].count, 2u);
    EXPECT_EQ(s[i].median_m, job.study_summary[i].median_m);
  }
  EXPECT_NEAR(studies::outage_score_m(s, {30.0, 60.0}), std::sqrt(s[0].median_m * s[1].median_m),
              1e-12);
  EXPECT_DOUBLE_EQ(studies::outage_score_m(s, {60.0}), s[1].median_m);
  EXPECT_TRUE(std::isnan(studies::outage_score_m(s, {10.0})));
  // A length without outages does not count.
  const std::vector<eval::OutageSummary> hand{{30.0, 4, 1.0, 0.0, 0.0, 0.0},
                                              {60.0, 2, 4.0, 0.0, 0.0, 0.0},
                                              {20.0, 0, 100.0, 0.0, 0.0, 0.0}};
  EXPECT_DOUBLE_EQ(studies::outage_score_m(hand, {20.0, 30.0, 60.0}), 2.0);
  // The score sees what the constraint does in the outages: the truth's vertical body velocity is
  // not zero (up to 0.7 m/s), so a vertical constraint of 1 mm/s ends them further off than a
  // loose one.
  const auto score = [&](double lat, double up) {
    return studies::outage_score_m(studies::outage_study_summary(drive, o, plan, fixed(lat, up)),
                                   {30.0, 60.0});
  };
  const double right = score(0.05, 5.0), wrong = score(0.05, 0.001);
  EXPECT_GT(wrong, 2.0 * right) << "right " << right << " m, wrong " << wrong << " m";
  pipeline::Options imu_only = o;
  imu_only.imu_only = true;
  EXPECT_THROW(studies::outage_study_summary(drive, imu_only, plan, fixed(0.3, 0.3)),
               std::invalid_argument);
}
