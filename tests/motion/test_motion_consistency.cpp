// Consistency of the filter with per-epoch ("learned") measurement variances, on simulated drives
// with exact truth (Bar-Shalom, Li & Kirubarajan 2001, section 5.4.2): a motion source reports the
// true forward speed plus noise whose sigma changes along the drive, and says that sigma; over 30
// Monte Carlo runs the averaged NEES of velocity and position must stay inside the two-sided 95 %
// band of chi2(3 N) / N at >= 90 % of the 1 s epochs. Control: the same source claiming a sigma 5
// times too small must fail. GNSS is used for the first 60 s only, then the speed carries the
// filter (dead reckoning, as in the IMU-only mode).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../sim/modelled_error_drive.hpp"
#include "eval/filter_check.hpp"
#include "filter/filter.hpp"
#include "sim/rng.hpp"
#include "sim/scenarios.hpp"
#include "sim/simulate.hpp"

using namespace dkf;

namespace {

constexpr int kRuns = 30;

/// The truth's forward speed with noise of a time-varying sigma; reports claim_scale x that sigma.
class NoisySpeed final : public filter::MotionSource {
 public:
  NoisySpeed(const std::vector<NavState>* truth, double rate_hz, double claim_scale,
             std::uint64_t seed)
      : truth_(truth), rate_hz_(rate_hz), claim_(claim_scale), rng_(seed, 1000 + 7) {}
  void observe(const ImuSample&) override {}
  std::optional<filter::MotionMeasurement> measure(const filter::MotionContext& c) override {
    const auto k = static_cast<std::size_t>(std::lround(c.t_s * rate_hz_));
    if (k >= truth_->size()) return std::nullopt;
    const NavState& x = (*truth_)[k];
    const double sigma = 0.1 + 0.4 * std::abs(std::sin(0.02 * c.t_s));
    filter::MotionMeasurement m;
    m.forward_speed_mps = (x.C_bn().transpose() * x.v_n).x() + sigma * rng_.normal();
    m.sigma_forward_mps = claim_ * sigma;
    return m;
  }
  const filter::VehicleFrame& vehicle_frame() const override { return vf_; }
  std::unique_ptr<filter::MotionSource> clone() const override {
    return std::make_unique<NoisySpeed>(*this);
  }

 private:
  const std::vector<NavState>* truth_;
  double rate_hz_, claim_;
  sim::Rng rng_;
  filter::VehicleFrame vf_;
};

sim::SimConfig config() {
  sim::SimConfig c = dkf::test::modelled_error_drive(240.0);
  c.gnss.outages = {{60.0, 1e6}};
  return c;
}

/// Fractions of the scored epochs inside the band: (position, velocity).
Eigen::Vector2d monte_carlo(double claim_scale) {
  sim::SimConfig cfg = config();
  const sim::TruthRun truth = sim::simulate_truth(cfg);
  filter::FilterOptions fo;
  fo.ekf.imu = eval::matching_filter_model(cfg.imu);
  fo.motion_interval_s = 0.5;
  std::vector<Eigen::Vector2d> mean;
  for (int run = 0; run < kRuns; ++run) {
    cfg.seed = 300 + static_cast<std::uint64_t>(run);
    const sim::SimResult sr = sim::simulate(cfg, truth);
    sim::Rng rng(cfg.seed, sim::Stream::kInitialError);
    const NavState x0 = eval::perturbed_initial_state(truth.truth.front(), fo.ekf.initial, rng);
    filter::Filter f(x0, fo);
    f.set_motion_source(
        std::make_unique<NoisySpeed>(&sr.data.reference, cfg.imu_rate_hz, claim_scale, cfg.seed));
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
      if (mean.size() <= scored) mean.push_back(Eigen::Vector2d::Zero());
      mean[scored++] += nees / kRuns;
    }
    EXPECT_EQ(scored, mean.size()) << "run " << run;
    EXPECT_GT(f.stats().motion_updates, 300u);
  }
  const eval::Band band = eval::averaged_nees_band(3, kRuns, 0.95);
  Eigen::Vector2d inside = Eigen::Vector2d::Zero();
  for (const auto& v : mean)
    for (int i = 0; i < 2; ++i) inside[i] += (v[i] >= band.lo && v[i] <= band.hi);
  inside /= static_cast<double>(mean.size());
  std::printf("claimed sigma x%g: %zu epochs, inside the band: position %.3f, velocity %.3f\n",
              claim_scale, mean.size(), inside[0], inside[1]);
  EXPECT_GT(mean.size(), 200u);
  return inside;
}

}  // namespace

TEST(MotionConsistency, PerEpochSpeedVariancesKeepTheFilterConsistent) {
  const Eigen::Vector2d inside = monte_carlo(1.0);
  EXPECT_GE(inside.minCoeff(), 0.9);
}

TEST(MotionConsistency, NegativeControlClaimedSigmaFiveTimesTooSmallFails) {
  const Eigen::Vector2d inside = monte_carlo(0.2);
  EXPECT_LT(inside.minCoeff(), 0.9);
}
