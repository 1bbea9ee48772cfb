// Consistency with a correlated GNSS error (filter::GnssCorrelatedError) on simulated data whose
// fixes carry a known first-order Gauss-Markov error on top of white noise (sim::GnssSpec::gm_*).
// Criterion as in test_consistency.cpp (Bar-Shalom, Li & Kirubarajan 2001, section 5.4.2): over N
// Monte Carlo runs the averaged NEES of the position and the averaged NIS of the GNSS updates lie
// inside the two-sided 95 % band of chi2(3 N) / N at >= 90 % of the epochs. Control: the same runs
// with the filter told only the white part (the block off) must fail it: a white R is not an honest
// model of such errors.
#include <gtest/gtest.h>

#include <cstdio>

#include "eval/filter_check.hpp"
#include "modelled_error_drive.hpp"
#include "sim/scenarios.hpp"
#include "sim/simulate.hpp"

using namespace dkf;

namespace {

constexpr int kRuns = 30;

sim::SimConfig config() {
  sim::SimConfig c = dkf::test::modelled_error_drive(600.0);
  c.gnss.sigma_ned_m = Eigen::Vector3d(0.1, 0.1, 0.2);
  c.gnss.gm_sigma_ned_m = Eigen::Vector3d(0.8, 0.8, 1.5);
  c.gnss.gm_tau_s = Eigen::Vector3d(30.0, 30.0, 60.0);
  c.gnss.lever_arm_b_m = Eigen::Vector3d(0.8, -0.3, -1.2);
  c.gnss.outages = {{300.0, 30.0}};
  return c;
}

struct McResult {
  double inside_nees = 0.0, inside_nis = 0.0;  ///< fractions of the epochs / updates in the band
  double mean_nees = 0.0, mean_nis = 0.0;      ///< averaged over epochs and runs, / 3
};

McResult monte_carlo(bool model_gm) {
  sim::SimConfig cfg = config();
  const sim::TruthRun truth = sim::simulate_truth(cfg);
  eval::FilterCheckOptions opt;
  opt.ekf.imu = eval::matching_filter_model(cfg.imu);
  opt.ekf.lever_arm_b_m = cfg.gnss.lever_arm_b_m;
  if (model_gm) {
    opt.ekf.gnss_gm.sigma_gm_pos_m = cfg.gnss.gm_sigma_ned_m;
    opt.ekf.gnss_gm.tau_gm_s = cfg.gnss.gm_tau_s;
  }
  std::vector<double> nees, nis;
  for (int run = 0; run < kRuns; ++run) {
    cfg.seed = 300 + static_cast<std::uint64_t>(run);
    const sim::SimResult sr = sim::simulate(cfg, truth);
    sim::Rng rng(cfg.seed, sim::Stream::kInitialError);
    const NavState x0 = eval::perturbed_initial_state(truth.truth.front(), opt.ekf.initial, rng);
    const eval::FilterScore s = eval::run_filter_check(sr.data, x0, opt);
    if (nees.empty()) nees.assign(s.nees.size(), 0.0);
    if (nis.empty()) nis.assign(s.nis_gnss.size(), 0.0);
    EXPECT_EQ(s.nees.size(), nees.size());
    EXPECT_EQ(s.nis_gnss.size(), nis.size());
    for (std::size_t i = 0; i < s.nees.size() && i < nees.size(); ++i)
      nees[i] += s.nees[i].x() / kRuns;
    for (std::size_t i = 0; i < s.nis_gnss.size() && i < nis.size(); ++i)
      nis[i] += s.nis_gnss[i] / kRuns;
  }
  const eval::Band band = eval::averaged_nees_band(3, kRuns, 0.95);
  McResult r;
  for (double v : nees) {
    r.inside_nees += (v >= band.lo && v <= band.hi);
    r.mean_nees += v / 3.0;
  }
  for (double v : nis) {
    r.inside_nis += (v >= band.lo && v <= band.hi);
    r.mean_nis += v / 3.0;
  }
  r.inside_nees /= static_cast<double>(nees.size());
  r.mean_nees /= static_cast<double>(nees.size());
  r.inside_nis /= static_cast<double>(nis.size());
  r.mean_nis /= static_cast<double>(nis.size());
  std::printf(
      "GNSS block %s: band [%.3f, %.3f]; inside: NEES(pos) %.3f, NIS %.3f; mean / 3: NEES %.3f, "
      "NIS %.3f (%zu epochs, %zu updates)\n",
      model_gm ? "on " : "off", band.lo, band.hi, r.inside_nees, r.inside_nis, r.mean_nees,
      r.mean_nis, nees.size(), nis.size());
  return r;
}

}  // namespace

TEST(GnssGaussMarkovConsistency, AveragedNeesAndNisInsideBandWhenTheErrorIsModelled) {
  const McResult r = monte_carlo(true);
  EXPECT_GE(r.inside_nees, 0.9);
  EXPECT_GE(r.inside_nis, 0.9);
}

TEST(GnssGaussMarkovConsistency, NegativeControlWhiteNoiseOnlyFails) {
  const McResult r = monte_carlo(false);
  EXPECT_LT(r.inside_nees, 0.9);
  EXPECT_LT(r.inside_nis, 0.9);
}
