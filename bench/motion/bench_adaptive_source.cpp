// Cost of the online adaptation of the motion measurements (motion/adaptive_source.hpp) per IMU
// epoch at 100 Hz with the filter's 0.1 s motion cadence: ten records observed and one measurement
// (a learning step while GNSS is recent, a prediction in an outage) per iteration, over the fixed
// constraint. Target: a mean of at most 10 us per IMU epoch (issue 25): one over items_per_second
// (an item is an IMU epoch). Run: build/bench/bench_motion --benchmark_repetitions=5
// --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>

#include "common/units.hpp"
#include "motion/adaptive_source.hpp"

using namespace dkf;

namespace {

constexpr int kRecordsPerMeasurement = 10;
constexpr double kBenchImuDt_s = 0.01;

NavState moving_state(int i) {
  NavState s;
  s.lat_rad = 48.98 * units::kDegToRad;
  s.v_n = Eigen::Vector3d(10.0 + std::sin(0.01 * i), 2.0, 0.0);
  return s;
}

ImuSample record(int i) {
  ImuSample s;
  s.t_s = i * kBenchImuDt_s;
  s.kind = ImuSample::Kind::kRate;
  const double wiggle = std::sin(1.7 * i) * (1.0 + 0.3 * std::sin(0.001 * i));
  s.accel_b = Eigen::Vector3d(0.1 * wiggle, -0.05 * wiggle, -9.81 + 0.5 * wiggle);
  s.gyro_b = Eigen::Vector3d(0.01 * wiggle, 0.02 * wiggle, 0.05);
  return s;
}

void run_epochs(benchmark::State& state, double t_since_fix_s) {
  motion::AdaptOptions opt;
  opt.enabled = true;
  opt.warmup_s = 0.0;
  motion::AdaptiveMotion source(std::make_unique<filter::FixedNhc>(0.1, 0.1), opt);
  const ImuBias bias;
  int i = 0;
  // Learn first, so that an outage's measurement has a model to predict with.
  for (; i < 20000; ++i) {
    source.observe(record(i));
    if (i % kRecordsPerMeasurement == 0) {
      const NavState nav = moving_state(i);
      source.measure({i * kBenchImuDt_s, &nav, &bias, false, 0.1});
    }
  }
  for (auto _ : state) {
    for (int k = 0; k < kRecordsPerMeasurement; ++k) source.observe(record(++i));
    const NavState nav = moving_state(i);
    benchmark::DoNotOptimize(
        source.measure({i * kBenchImuDt_s, &nav, &bias, false, t_since_fix_s}));
  }
  state.SetItemsProcessed(state.iterations() * kRecordsPerMeasurement);
}

}  // namespace

static void BM_AdaptiveMotion_Learning(benchmark::State& state) {
  run_epochs(state, 0.1);
}
BENCHMARK(BM_AdaptiveMotion_Learning);

static void BM_AdaptiveMotion_Outage(benchmark::State& state) {
  run_epochs(state, 30.0);
}
BENCHMARK(BM_AdaptiveMotion_Outage);
