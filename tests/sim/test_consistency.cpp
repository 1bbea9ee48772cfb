// Filter consistency on simulated data (Bar-Shalom, Li & Kirubarajan 2001, Estimation with
// Applications to Tracking and Navigation, section 5.4.2): over N Monte Carlo runs the averaged
// NEES of a consistent filter lies, at each epoch, inside the two-sided 95 % band of chi2(3 N) / N.
// Here: N = 50 seeds of the 10-minute city drive at 20 Hz with 1 Hz GNSS and two outages (30 s and
// 60 s), the simulator's IMU error terms restricted to those the filter models (white noise +
// Gauss-Markov biases), with the filter told the simulator's parameters. Control: the same runs
// with every filter noise parameter 10 times too large or too small must fail the same criterion.
//
// Criterion: at least 90 % of the 1 s epochs inside the band for each of position, velocity,
// attitude. A consistent filter is expected at 95 %; the epochs are correlated, so the fraction
// itself scatters by a few percent from one set of seeds to another.
#include <gtest/gtest.h>

#include <cstdio>

#include "common/units.hpp"
#include "eval/filter_check.hpp"
#include "modelled_error_drive.hpp"
#include "sim/scenarios.hpp"
#include "sim/simulate.hpp"

using namespace dkf;

namespace {

constexpr int kRuns = 50;

struct McResult {
  std::vector<Eigen::Vector3d> mean_nees;  ///< per epoch
  Eigen::Vector3d fraction_inside = Eigen::Vector3d::Zero();
  Eigen::Vector3d time_average = Eigen::Vector3d::Zero();
};

sim::SimConfig config() {
  sim::SimConfig c = dkf::test::modelled_error_drive(600.0);
  c.gnss.lever_arm_b_m = Eigen::Vector3d(0.8, -0.3, -1.2);
  c.gnss.outages = {{200.0, 30.0}, {420.0, 60.0}};
  return c;
}

McResult monte_carlo(double filter_noise_scale) {
  sim::SimConfig cfg = config();
  const sim::TruthRun truth = sim::simulate_truth(cfg);
  eval::FilterCheckOptions opt;
  filter::ImuErrorModel m = eval::matching_filter_model(cfg.imu);
  m.arw_rad_per_sqrt_s *= filter_noise_scale;
  m.vrw_mps_per_sqrt_s *= filter_noise_scale;
  m.gyro_bias_sigma_radps *= filter_noise_scale;
  m.acc_bias_sigma_mps2 *= filter_noise_scale;
  opt.ekf.imu = m;
  opt.ekf.lever_arm_b_m = cfg.gnss.lever_arm_b_m;
  McResult r;
  for (int run = 0; run < kRuns; ++run) {
    cfg.seed = 100 + static_cast<std::uint64_t>(run);
    const sim::SimResult sr = sim::simulate(cfg, truth);
    sim::Rng rng(cfg.seed, sim::Stream::kInitialError);
    // The initial error is drawn from the filter's initial covariance with the true (unscaled)
    // biases' statistics, so the initialisation itself is consistent; only the noise model is wrong
    // in the control.
    const NavState x0 = eval::perturbed_initial_state(truth.truth.front(), opt.ekf.initial, rng);
    const eval::FilterScore s = eval::run_filter_check(sr.data, x0, opt);
    if (r.mean_nees.empty()) r.mean_nees.assign(s.nees.size(), Eigen::Vector3d::Zero());
    // Every run must score the same epochs; a run that scores fewer would be averaged as zeros.
    EXPECT_EQ(s.nees.size(), r.mean_nees.size()) << "run " << run;
    for (std::size_t i = 0; i < s.nees.size(); ++i) r.mean_nees[i] += s.nees[i] / kRuns;
  }
  const eval::Band band = eval::averaged_nees_band(3, kRuns, 0.95);
  for (const Eigen::Vector3d& v : r.mean_nees) {
    for (int j = 0; j < 3; ++j) r.fraction_inside[j] += (v[j] >= band.lo && v[j] <= band.hi);
    r.time_average += v;
  }
  r.fraction_inside /= static_cast<double>(r.mean_nees.size());
  r.time_average /= static_cast<double>(r.mean_nees.size());
  std::printf(
      "filter noise x%-5g band [%.3f, %.3f]; inside: pos %.3f vel %.3f att %.3f; time-averaged "
      "NEES: "
      "pos %.3f vel %.3f att %.3f\n",
      filter_noise_scale, band.lo, band.hi, r.fraction_inside[0], r.fraction_inside[1],
      r.fraction_inside[2], r.time_average[0], r.time_average[1], r.time_average[2]);
  return r;
}

// 600 s scored every second: fewer epochs than this and a fraction means little (no epochs at all
// made the fractions NaN, so that "not consistent" held for a filter that never ran).
constexpr std::size_t kMinEpochs = 500;

bool consistent(const McResult& r) {
  return r.fraction_inside.minCoeff() >= 0.9;
}

}  // namespace

TEST(Consistency, NeesBandCoversChiSquareQuantiles) {
  // chi2(150) 2.5 % and 97.5 % quantiles are 117.98 and 185.80 (tables): the band for 50 runs of 3
  // dof.
  const eval::Band b = eval::averaged_nees_band(3, 50, 0.95);
  EXPECT_NEAR(b.lo * 50, 117.98, 0.3);
  EXPECT_NEAR(b.hi * 50, 185.80, 0.3);
}

TEST(Consistency, AveragedNeesInsideBandWhenNoiseMatches) {
  const McResult r = monte_carlo(1.0);
  ASSERT_GE(r.mean_nees.size(), kMinEpochs);
  ASSERT_TRUE(r.fraction_inside.allFinite());
  EXPECT_TRUE(consistent(r)) << "fraction of epochs inside the 95 % band: "
                             << r.fraction_inside.transpose();
}

TEST(Consistency, NegativeControlNoiseTenTimesTooLargeFails) {
  const McResult r = monte_carlo(10.0);
  ASSERT_GE(r.mean_nees.size(), kMinEpochs);
  ASSERT_TRUE(r.fraction_inside.allFinite());
  EXPECT_FALSE(consistent(r)) << r.fraction_inside.transpose();
}

TEST(Consistency, NegativeControlNoiseTenTimesTooSmallFails) {
  const McResult r = monte_carlo(0.1);
  ASSERT_GE(r.mean_nees.size(), kMinEpochs);
  ASSERT_TRUE(r.fraction_inside.allFinite());
  EXPECT_FALSE(consistent(r)) << r.fraction_inside.transpose();
}
