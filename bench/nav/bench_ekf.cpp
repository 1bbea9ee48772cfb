// Speed of the navigation core. Targets: one IMU epoch of mechanization plus covariance prediction
// (BM_EkfPredict_MechanizationPlusCovariance) at most 1 us (issue 14; issue 2 asked for 2 us); the
// whole 100 Hz KITTI drive 2011_10_03_drive_0034 under 0.3 s without writing outputs. BM_Part_*
// time the pieces of an epoch, BM_Reference_* the dense forms the structured ones replace. Run:
// build/bench/bench_nav --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "common/units.hpp"
#include "filter/ekf.hpp"
#include "filter/system_model.hpp"
#include "geodesy/wgs84.hpp"
#include "ins/strapdown.hpp"
#include "io/formats/dataset_source.hpp"
#include "io/formats/kitti.hpp"
#include "pipeline/run.hpp"

using namespace dkf;

namespace {

NavState start() {
  NavState s;
  s.lat_rad = 48.98 * units::kDegToRad;
  s.lon_rad = 8.47 * units::kDegToRad;
  s.h_m = 120.0;
  s.v_n = Vector3d(10.0, 5.0, 0.1);
  s.q_bn = Quaterniond(dcm_from_euler(Vector3d(0.01, -0.02, 0.5)));
  return s;
}

filter::EkfOptions options() {
  filter::EkfOptions o;
  o.imu = filter::ImuErrorModel::from_datasheet(0.2, 0.05, 2.0, 50.0, 3600.0, 3600.0);
  return o;
}

ImuIncrement increment(int i) {
  const double dt = 0.01;
  return {i * dt, dt, Vector3d(1e-4, -2e-4, 3e-3) * (1.0 + 1e-3 * (i % 7)),
          Vector3d(0.02, 0.01, -0.0981)};
}

}  // namespace

static void BM_Mechanization(benchmark::State& state) {
  ins::Strapdown ins(start());
  int i = 0;
  for (auto _ : state) {
    ins.propagate(increment(++i));
    benchmark::DoNotOptimize(ins.state());
  }
}
BENCHMARK(BM_Mechanization);

static void BM_EkfPredict_MechanizationPlusCovariance(benchmark::State& state) {
  filter::Ekf ekf(start(), options());
  int i = 0;
  for (auto _ : state) {
    ekf.predict(increment(++i));
    benchmark::DoNotOptimize(ekf.covariance());
  }
}
BENCHMARK(BM_EkfPredict_MechanizationPlusCovariance);

// The same epoch with the GNSS correlated-error block on (filter::GnssCorrelatedError): its cost is
// what the option adds to every epoch.
static filter::EkfOptions options_gnss_gm() {
  filter::EkfOptions o = options();
  o.gnss_gm.sigma_gm_pos_m = Vector3d(0.1, 0.1, 0.2);
  o.gnss_gm.tau_gm_s = Vector3d::Constant(5.0);
  return o;
}

static void BM_EkfPredict_WithGnssGaussMarkov(benchmark::State& state) {
  filter::Ekf ekf(start(), options_gnss_gm());
  int i = 0;
  for (auto _ : state) {
    ekf.predict(increment(++i));
    benchmark::DoNotOptimize(ekf.gnss_error_cross_covariance());
  }
}
BENCHMARK(BM_EkfPredict_WithGnssGaussMarkov);

static void BM_ErrorDynamicsAndDiscretize(benchmark::State& state) {
  const NavState s = start();
  const auto o = options();
  for (auto _ : state) {
    const auto F = filter::error_dynamics_blocks(s, Vector3d(0.1, 0.2, -9.8), o.imu);
    benchmark::DoNotOptimize(filter::discretize(F, o.imu, 0.01));
  }
}
BENCHMARK(BM_ErrorDynamicsAndDiscretize);

// The parts of one epoch, to see where the time goes.
static void BM_Part_ErrorDynamics(benchmark::State& state) {
  const NavState s = start();
  const auto o = options();
  for (auto _ : state)
    benchmark::DoNotOptimize(filter::error_dynamics_blocks(s, Vector3d(0.1, 0.2, -9.8), o.imu));
}
BENCHMARK(BM_Part_ErrorDynamics);

static void BM_Part_Discretize(benchmark::State& state) {
  const auto o = options();
  const auto F = filter::error_dynamics_blocks(start(), Vector3d(0.1, 0.2, -9.8), o.imu);
  for (auto _ : state) benchmark::DoNotOptimize(filter::discretize(F, o.imu, 0.01));
}
BENCHMARK(BM_Part_Discretize);

static void BM_Part_CovariancePropagation(benchmark::State& state) {
  const auto o = options();
  const auto t = filter::discretize(
      filter::error_dynamics_blocks(start(), Vector3d(0.1, 0.2, -9.8), o.imu), o.imu, 0.01);
  filter::Ekf ekf(start(), o);
  filter::Mat15 P = ekf.covariance();
  for (auto _ : state) {
    filter::propagate_covariance(P, t);
    benchmark::DoNotOptimize(P);
  }
}
BENCHMARK(BM_Part_CovariancePropagation);

// The dense forms the structured ones replace (the tests' reference), for comparison.
static void BM_Reference_DenseDiscretizeAndPropagate(benchmark::State& state) {
  const auto o = options();
  const auto F = filter::error_dynamics(start(), Vector3d(0.1, 0.2, -9.8), o.imu);
  filter::Ekf ekf(start(), o);
  filter::Mat15 P = ekf.covariance();
  for (auto _ : state) {
    const auto d = filter::discretize(F, o.imu, 0.01);
    P = d.Phi * P * d.Phi.transpose() + d.Qd;
    benchmark::DoNotOptimize(P);
  }
}
BENCHMARK(BM_Reference_DenseDiscretizeAndPropagate);

static void BM_Part_Gravity(benchmark::State& state) {
  double lat = 0.85;
  for (auto _ : state) {
    benchmark::DoNotOptimize(geodesy::gravity_n(lat, 120.0));
    lat += 1e-9;
  }
}
BENCHMARK(BM_Part_Gravity);

// One position update and its feedback, from the same covariance every time.
static void position_update_and_feedback(benchmark::State& state, const filter::EkfOptions& o) {
  filter::Ekf ekf(start(), o);
  GnssFix f;
  f.lat_rad = ekf.nav().lat_rad + 1e-8;
  f.lon_rad = ekf.nav().lon_rad;
  f.h_m = ekf.nav().h_m;
  f.sigma_ned_m = Vector3d(0.3, 0.3, 0.6);
  const filter::Mat15 P0 = ekf.covariance();
  for (auto _ : state) {
    ekf.set_covariance(P0);
    benchmark::DoNotOptimize(ekf.update_position(f));
    ekf.feedback();
  }
}

static void BM_GnssPositionUpdateAndFeedback(benchmark::State& state) {
  position_update_and_feedback(state, options());
}
BENCHMARK(BM_GnssPositionUpdateAndFeedback);

// With the block on the update is formed on the 18-state form.
static void BM_GnssPositionUpdateAndFeedback_WithGnssGaussMarkov(benchmark::State& state) {
  position_update_and_feedback(state, options_gnss_gm());
}
BENCHMARK(BM_GnssPositionUpdateAndFeedback_WithGnssGaussMarkov);

static void BM_WholeDrive_0034_100Hz(benchmark::State& state) {
  io::KittiOptions ko;
  const Dataset ds = io::read_kitti_csv(
      std::string(DKF_SOURCE_DIR) + "/data/kitti/extract_100hz/2011_10_03_drive_0034_extract.csv",
      ko);
  pipeline::Options opt;
  opt.filter.ekf = options();
  eval::StudyPlan no_study;
  no_study.enabled = false;
  for (auto _ : state) {
    io::DatasetSource scan(ds), src(ds);
    const pipeline::SourcePlan sp = pipeline::scan_source(scan, opt);
    double last_lat = 0.0;
    pipeline::run(src, sp, opt, no_study,
                  [&last_lat](const filter::EpochRecord& rec, const pipeline::EpochError&) {
                    last_lat = rec.nav.lat_rad;
                  });
    benchmark::DoNotOptimize(last_lat);
  }
  state.counters["epochs"] = static_cast<double>(ds.imu.size());
}
BENCHMARK(BM_WholeDrive_0034_100Hz)->Unit(benchmark::kMillisecond);
