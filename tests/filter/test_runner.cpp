// The runner on simulated data with exact truth.
#include <gtest/gtest.h>

#include <memory>

#include "../eval/sim_drive.hpp"
#include "common/error.hpp"
#include "common/units.hpp"
#include "eval/reference_track.hpp"
#include "filter/runner.hpp"
#include "geodesy/wgs84.hpp"
#include "sim/scenarios.hpp"

using namespace dkf;
using namespace dkf::filter;

namespace {

struct Sim {
  sim::TruthRun truth;
  std::vector<GnssFix> gnss;
};

Sim simulate(double duration_s, double rate_hz) {
  Sim s;
  s.truth = sim::generate_truth(sim::weaving(12.0), 48.98 * units::kDegToRad,
                                8.47 * units::kDegToRad, 120.0, duration_s, rate_hz);
  const auto step = static_cast<std::size_t>(rate_hz / 10.0);
  s.gnss = dkf::test::exact_fixes(s.truth.truth, step, Eigen::Vector3d(0.05, 0.05, 0.1));
  return s;
}

RunOptions options() {
  RunOptions o;
  o.ekf.imu = ImuErrorModel::from_datasheet(0.05, 0.02, 0.5, 20.0, 3600.0, 3600.0);
  o.gap_substep_s = 0.01;
  return o;
}

double final_error(FilterRunner& r, const std::vector<NavState>& truth) {
  const eval::ReferenceTrack ref(truth);
  double worst = 0.0;
  while (!r.done()) {
    const EpochRecord& rec = r.step();
    worst = std::max(worst, eval::position_error_ned(rec.nav, *ref.at(rec.t_s)).norm());
  }
  return worst;
}

}  // namespace

TEST(Runner, StaysOnTheTruthWithExactData) {
  const Sim s = simulate(120.0, 100.0);
  FilterRunner r(std::make_shared<std::vector<ImuSample>>(s.truth.rates),
                 std::make_shared<std::vector<GnssFix>>(s.gnss), s.truth.truth.front(), options());
  const double worst = final_error(r, s.truth.truth);
  std::printf("largest position error over 120 s with exact data: %.2e m\n", worst);
  EXPECT_LT(worst, 0.02);
  EXPECT_EQ(r.stats().gnss_used, s.gnss.size());
}

TEST(Runner, BridgesADataGapByInterpolatingTheRates) {
  const Sim s = simulate(120.0, 100.0);
  // Remove 1.6 s of IMU records around t = 60 s, as KITTI's 100 Hz stream does.
  std::vector<ImuSample> imu;
  for (const auto& x : s.truth.rates)
    if (x.t_s < 60.0 || x.t_s > 61.6) imu.push_back(x);
  FilterRunner r(std::make_shared<std::vector<ImuSample>>(imu),
                 std::make_shared<std::vector<GnssFix>>(s.gnss), s.truth.truth.front(), options());
  const double worst = final_error(r, s.truth.truth);
  ASSERT_EQ(r.stats().gaps.size(), 1u);
  EXPECT_NEAR(r.stats().gaps[0].length_s, 1.61, 0.011);
  std::printf("largest position error with a 1.6 s gap: %.3f m\n", worst);
  EXPECT_LT(worst, 0.5);
}

TEST(Runner, InnovationGateKeepsASingleWrongFixFromPullingTheSolution) {
  Sim s = simulate(60.0, 100.0);
  // A 50 m northward jump in one fix at t = 30 s.
  for (auto& f : s.gnss)
    if (std::abs(f.t_s - 30.0) < 1e-6) f.lat_rad += 50.0 / geodesy::radii(f.lat_rad).R_M_m;
  for (double gate : {0.0, 16.27}) {
    RunOptions o = options();
    o.ekf.innovation_gate_chi2 = gate;
    FilterRunner r(std::make_shared<std::vector<ImuSample>>(s.truth.rates),
                   std::make_shared<std::vector<GnssFix>>(s.gnss), s.truth.truth.front(), o);
    const double worst = final_error(r, s.truth.truth);
    std::printf("gate %.2f: rejected %zu fixes, largest error %.3f m\n", gate,
                r.stats().gnss_rejected, worst);
    if (gate > 0.0) {
      EXPECT_EQ(r.stats().gnss_rejected, 1u);
      EXPECT_LT(worst, 0.05);
    } else {
      EXPECT_GT(worst, 1.0);  // without the gate the jump does pull the solution
    }
  }
}

TEST(Runner, OutagesHideFixesAndTheFilterOnlyPredicts) {
  const Sim s = simulate(60.0, 100.0);
  RunOptions o = options();
  o.outages.list = {{20.0, 10.0}};
  FilterRunner r(std::make_shared<std::vector<ImuSample>>(s.truth.rates),
                 std::make_shared<std::vector<GnssFix>>(s.gnss), s.truth.truth.front(), o);
  std::size_t hidden = 0;
  while (!r.done()) hidden += r.step().in_outage ? 1 : 0;
  EXPECT_EQ(hidden, 100u);  // 10 s at 10 Hz
  EXPECT_EQ(r.stats().gnss_hidden, 100u);
}

TEST(Runner, NaNInTheDataStopsWithTheEpochNamed) {
  Sim s = simulate(5.0, 100.0);
  s.truth.rates[250].accel_b.x() = std::nan("");
  FilterRunner r(std::make_shared<std::vector<ImuSample>>(s.truth.rates),
                 std::make_shared<std::vector<GnssFix>>(s.gnss), s.truth.truth.front(), options());
  try {
    while (!r.done()) r.step();
    FAIL() << "expected a NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("epoch 25"), std::string::npos) << e.what();
  }
}

// A default-constructed error model has zero bias sigmas: the runner says so up front instead of
// stopping at the first epoch with a numerical-health message.
TEST(Runner, RejectsZeroInitialVarianceNamingTheState) {
  auto imu = std::make_shared<const std::vector<ImuSample>>(std::vector<ImuSample>(3));
  auto gnss = std::make_shared<const std::vector<GnssFix>>();
  RunOptions opt;
  opt.ekf.imu = ImuErrorModel{};  // all zero (the options' default is a data sheet's)
  try {
    FilterRunner r(imu, gnss, NavState{}, opt);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("accelerometer bias variance is 0"), std::string::npos)
        << e.what();
  }
}
