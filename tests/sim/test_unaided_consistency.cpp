// Consistency of the filter with the unaided IMU noise (filter::UnaidedImuNoise) on simulated
// drives with exact truth (Bar-Shalom, Li & Kirubarajan 2001, section 5.4.2): 30 Monte Carlo runs
// of the modelled-error city drive (1 Hz GNSS, one 60 s outage), the filter told the simulator's
// IMU model while fixes flow and three times its white-noise densities once the last fix is 2.5 s
// old. While GNSS is used (before the outage and from 30 s after it) the averaged NEES of position
// and velocity must stay inside the two-sided 95 % band at >= 90 % of the 1 s epochs: the switch
// back to the aided noise leaves no inflated covariance behind. In the outage the filter is
// conservative (averaged NEES below the band's upper end at every epoch and below the plain
// filter's). Control: ten times the densities leave the band (below it) in the outage.
#include <gtest/gtest.h>

#include <cstdio>

#include "eval/filter_check.hpp"
#include "filter/filter.hpp"
#include "modelled_error_drive.hpp"
#include "sim/rng.hpp"
#include "sim/simulate.hpp"

using namespace dkf;

namespace {

constexpr int kRuns = 30;
constexpr double kOutageStart = 120.0, kOutageLength = 60.0;

struct Mc {
  std::vector<double> t_s;
  std::vector<Eigen::Vector2d> mean_nees;  ///< (position, velocity) per 1 s epoch
};

/// scale: the unaided densities over the true ones (0: the option off).
Mc monte_carlo(double scale) {
  sim::SimConfig cfg = dkf::test::modelled_error_drive(300.0);
  cfg.gnss.outages = {{kOutageStart, kOutageLength}};
  const sim::TruthRun truth = sim::simulate_truth(cfg);
  filter::FilterOptions fo;
  fo.ekf.imu = eval::matching_filter_model(cfg.imu);
  if (scale > 0.0) {
    fo.unaided_imu.after_s = 2.5;
    fo.unaided_imu.arw_rad_per_sqrt_s = scale * fo.ekf.imu.arw_rad_per_sqrt_s;
    fo.unaided_imu.vrw_mps_per_sqrt_s = scale * fo.ekf.imu.vrw_mps_per_sqrt_s;
  }
  Mc mc;
  for (int run = 0; run < kRuns; ++run) {
    cfg.seed = 500 + static_cast<std::uint64_t>(run);
    const sim::SimResult sr = sim::simulate(cfg, truth);
    sim::Rng rng(cfg.seed, sim::Stream::kInitialError);
    const NavState x0 = eval::perturbed_initial_state(truth.truth.front(), fo.ekf.initial, rng);
    filter::Filter f(x0, fo);
    std::size_t j = 0, scored = 0;
    for (std::size_t k = 0; k < sr.data.imu.size(); ++k) {
      const ImuSample& s = sr.data.imu[k];
      while (j < sr.data.gnss.size() && sr.data.gnss[j].t_s <= s.t_s + 1e-9)
        f.feed(sr.data.gnss[j++]);
      f.feed(s);
      if (k % static_cast<std::size_t>(cfg.imu_rate_hz) != 0 || s.t_s < 1.0) continue;
      const eval::NavError e = eval::nav_error(f.ekf().nav(), sr.data.reference[k]);
      const filter::Mat15& P = f.ekf().covariance();
      const Eigen::Vector2d nees(
          e.dp_m.dot(P.block<3, 3>(filter::kPos, filter::kPos).ldlt().solve(e.dp_m)),
          e.dv_mps.dot(P.block<3, 3>(filter::kVel, filter::kVel).ldlt().solve(e.dv_mps)));
      if (mc.mean_nees.size() <= scored) {
        mc.mean_nees.push_back(Eigen::Vector2d::Zero());
        mc.t_s.push_back(s.t_s);
      }
      mc.mean_nees[scored++] += nees / kRuns;
    }
    EXPECT_EQ(scored, mc.mean_nees.size()) << "run " << run;
    if (scale > 0.0) {
      EXPECT_GT(f.stats().unaided_imu_epochs, 50u * 20u) << "run " << run;
    }
  }
  return mc;
}

bool aided(double t_s) {
  return t_s < kOutageStart || t_s > kOutageStart + kOutageLength + 30.0;
}
bool in_outage(double t_s) {
  return t_s > kOutageStart + 3.0 && t_s < kOutageStart + kOutageLength;
}

/// Share of the epochs selected inside the band, (position, velocity).
template <typename Sel>
Eigen::Vector2d inside(const Mc& mc, Sel sel) {
  const eval::Band band = eval::averaged_nees_band(3, kRuns, 0.95);
  Eigen::Vector2d n = Eigen::Vector2d::Zero();
  double count = 0.0;
  for (std::size_t i = 0; i < mc.t_s.size(); ++i) {
    if (!sel(mc.t_s[i])) continue;
    count += 1.0;
    for (int c = 0; c < 2; ++c)
      n[c] += (mc.mean_nees[i][c] >= band.lo && mc.mean_nees[i][c] <= band.hi);
  }
  return n / count;
}

}  // namespace

TEST(UnaidedConsistency, ConsistentWhileAidedAndConservativeInTheOutage) {
  const Mc on = monte_carlo(3.0), off = monte_carlo(0.0);
  ASSERT_EQ(on.t_s.size(), off.t_s.size());
  ASSERT_GT(on.t_s.size(), 250u);
  const Eigen::Vector2d a_on = inside(on, aided), a_off = inside(off, aided);
  std::printf("aided epochs inside the band: on %.3f %.3f, off %.3f %.3f\n", a_on[0], a_on[1],
              a_off[0], a_off[1]);
  EXPECT_GE(a_on.minCoeff(), 0.9);
  EXPECT_GE(a_off.minCoeff(), 0.9);
  const eval::Band band = eval::averaged_nees_band(3, kRuns, 0.95);
  Eigen::Vector2d mean_on = Eigen::Vector2d::Zero(), mean_off = Eigen::Vector2d::Zero();
  double n = 0.0;
  for (std::size_t i = 0; i < on.t_s.size(); ++i) {
    if (!in_outage(on.t_s[i])) continue;
    EXPECT_LE(on.mean_nees[i].maxCoeff(), band.hi) << "t " << on.t_s[i];
    mean_on += on.mean_nees[i];
    mean_off += off.mean_nees[i];
    n += 1.0;
  }
  mean_on /= n;
  mean_off /= n;
  std::printf("outage: mean NEES / 3 on %.3f %.3f, off %.3f %.3f\n", mean_on[0] / 3, mean_on[1] / 3,
              mean_off[0] / 3, mean_off[1] / 3);
  EXPECT_LT(mean_on[0], mean_off[0]);
  EXPECT_LT(mean_on[1], mean_off[1]);
  EXPECT_LT(mean_on.maxCoeff(), 3.0);
}

TEST(UnaidedConsistency, NegativeControlTenfoldUnaidedNoiseIsVisiblyConservative) {
  // Here the outage drift comes mostly from the Gauss-Markov biases, so three times the white
  // noise moves the NEES only a little; ten times must leave the band (below it) in the outage.
  const Mc mc = monte_carlo(10.0);
  const Eigen::Vector2d o = inside(mc, in_outage), a = inside(mc, aided);
  std::printf("unaided noise x10: outage epochs inside the band %.3f %.3f, aided %.3f %.3f\n", o[0],
              o[1], a[0], a[1]);
  EXPECT_LT(o.minCoeff(), 0.9);
  EXPECT_GE(a.minCoeff(), 0.9);
}
