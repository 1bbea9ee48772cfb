// The GNSS innovation model on simulated drives: NIS statistics that match chi-square when the
// noise is what the filter assumes (and fail when it is not), the gate rejecting jumps without
// moving the solution, re-acquisition after a lock-out, and the noise adapted from the innovations.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "filter/filter.hpp"
#include "filter/gnss_downweight.hpp"
#include "filter/gnss_noise_adapter.hpp"
#include "geodesy/wgs84.hpp"
#include "sim/scenarios.hpp"
#include "weaving_drive.hpp"

using namespace dkf;
using namespace dkf::filter;

namespace {

using Drive = test::WeavingDrive;

/// 120 s of weaving at 50 Hz with constant IMU biases, GNSS every 0.2 s with white noise of
/// true_sigma_m per axis and sigma_ned_m = given_sigma_m.
Drive make_drive(double true_sigma_m, double given_sigma_m, unsigned seed = 7) {
  return test::weaving_drive({.duration_s = 120.0,
                              .imu_biases = true,
                              .fix_noise_m = true_sigma_m,
                              .fix_sigma_m = given_sigma_m,
                              .seed = seed});
}

/// The bare filter: no gate, no re-acquisition, no down-weighting (the library's defaults have all
/// three on); each test turns on the defences it tests.
FilterOptions options() {
  FilterOptions o;
  o.ekf.imu = ImuErrorModel::from_datasheet(0.1, 0.05, 5.0, 100.0, 3600.0, 3600.0);
  o.ekf.innovation_gate_chi2 = 0.0;
  o.gnss_reacquire_after_s = 0.0;
  o.gnss_reacquire_drift_mps = 0.0;
  o.gnss_downweight_below_chi2 = 0.0;
  return o;
}

/// Fix k moved north by the given metres (NaN: fix k is not fed at all).
using Jumps = std::vector<std::pair<std::size_t, double>>;

/// The fixes [first, last) moved north by north_m (NaN: a GNSS gap over them).
Jumps fixes_moved(std::size_t first, std::size_t last, double north_m) {
  Jumps j;
  for (std::size_t k = first; k < last; ++k) j.push_back({k, north_m});
  return j;
}

/// Runs the drive with the jumps applied.
struct DriveRun {
  std::vector<EpochRecord> recs;
  RunStats stats;
};
DriveRun run(const Drive& d, const FilterOptions& o, const Jumps& jumps = {}) {
  Filter f(d.tr.truth.front(), o);
  DriveRun r;
  std::size_t g = 0;
  for (const ImuSample& s : d.tr.rates) {
    while (g < d.gnss.size() && d.gnss[g].t_s <= s.t_s + 1e-9) {
      GnssFix fix = d.gnss[g];
      bool drop = false;
      for (const auto& [k, north_m] : jumps)
        if (k == g) {
          drop = std::isnan(north_m);
          fix.lat_rad += drop ? 0.0 : north_m / 6.37e6;
        }
      if (!drop) f.feed(fix);
      ++g;
    }
    r.recs.push_back(f.feed(s));
  }
  r.stats = f.stats();
  return r;
}

/// The time of the first epoch whose fix was re-acquired (0 if none).
double first_reacquired_t_s(const DriveRun& r) {
  for (const auto& e : r.recs)
    if (e.gnss_reacquired) return e.t_s;
  return 0.0;
}

double horiz_m(const NavState& a, const NavState& b) {
  return std::hypot((a.lat_rad - b.lat_rad) * 6.37e6,
                    (a.lon_rad - b.lon_rad) * 6.37e6 * std::cos(a.lat_rad));
}

}  // namespace

TEST(GnssGate, NisMatchesChiSquareWhenTheNoiseIsAsAssumed) {
  const DriveRun r = run(make_drive(0.5, 0.5), options());
  const InnovationStats& n = r.stats.nis_pos;
  ASSERT_GT(n.count, 500u);
  EXPECT_NEAR(n.mean_ratio(), 1.0, 0.15) << "mean NIS " << n.mean();
  EXPECT_NEAR(n.share_outside_95(), 0.05, 0.025);
  // Negative control: the receiver's noise three times the sigma the filter is given.
  const DriveRun bad = run(make_drive(1.5, 0.5), options());
  EXPECT_GT(bad.stats.nis_pos.mean_ratio(), 4.0);
  EXPECT_GT(bad.stats.nis_pos.share_outside_95(), 0.3);
}

TEST(GnssGate, RejectsJumpsWithoutMovingTheSolution) {
  const Drive d = make_drive(0.3, 0.3);
  FilterOptions o = options();
  o.ekf.innovation_gate_chi2 = 16.27;  // chi-square 3 dof, p = 0.001
  o.gnss_reacquire_after_s = 10.0;
  const DriveRun clean = run(d, o);
  const DriveRun jumped = run(d, o, {{150, 10.0}, {300, 20.0}, {450, 50.0}});
  EXPECT_EQ(jumped.stats.gnss_rejected, clean.stats.gnss_rejected + 3);
  EXPECT_EQ(jumped.stats.gnss_reacquired, 0u);
  // A rejected fix leaves the filter as if the fix had never come (bit for bit), and the solution
  // near the clean run's.
  const double kDrop = std::numeric_limits<double>::quiet_NaN();
  const DriveRun dropped = run(d, o, {{150, kDrop}, {300, kDrop}, {450, kDrop}});
  double worst = 0.0;
  for (std::size_t i = 0; i < clean.recs.size(); ++i) {
    ASSERT_EQ(jumped.recs[i].nav.lat_rad, dropped.recs[i].nav.lat_rad) << i;
    ASSERT_EQ(jumped.recs[i].nav.v_n, dropped.recs[i].nav.v_n) << i;
    worst = std::max(worst, horiz_m(clean.recs[i].nav, jumped.recs[i].nav));
  }
  EXPECT_LT(worst, 0.2);
  // Without the gate the 50 m jump pulls the solution.
  FilterOptions off = o;
  off.ekf.innovation_gate_chi2 = 0.0;
  const DriveRun pulled = run(d, off, {{450, 50.0}});
  const DriveRun base = run(d, off);
  double pull = 0.0;
  for (std::size_t i = 0; i < base.recs.size(); ++i)
    pull = std::max(pull, horiz_m(base.recs[i].nav, pulled.recs[i].nav));
  EXPECT_GT(pull, 1.0);
}

TEST(GnssGate, ReacquiresAfterALockOutAndNotBefore) {
  // A filter that believes its IMU far better than it is: after a 40 s outage its covariance is too
  // small for its drift, and the gate rejects every fix that follows.
  Drive d = make_drive(0.3, 0.3);
  for (auto& s : d.tr.rates) s.accel_b += Eigen::Vector3d(0.05, 0.04, 0.0);
  FilterOptions o = options();
  o.ekf.imu = ImuErrorModel::from_datasheet(0.01, 0.005, 0.1, 1.0, 3600.0, 3600.0);
  o.ekf.initial.acc_bias_mps2 = 1e-4;
  o.ekf.innovation_gate_chi2 = 16.27;
  o.outages.list = {{40.0, 40.0}};
  const DriveRun locked = run(d, o);
  std::size_t used_after = 0;
  for (const auto& e : locked.recs)
    if (e.t_s > 80.0 && e.gnss_used) ++used_after;
  EXPECT_LT(used_after, 20u) << "the set-up must lock the gate out";
  o.gnss_reacquire_after_s = 3.0;
  const DriveRun re = run(d, o);
  EXPECT_GE(re.stats.gnss_reacquired, 1u);
  const double first_reacq = first_reacquired_t_s(re);
  EXPECT_GE(first_reacq, 83.0 - 1e-6) << "not before gnss_reacquire_after_s of rejections";
  EXPECT_LT(first_reacq, 84.0);
  // Once back, the solution follows GNSS again.
  const NavState& truth_end = d.tr.truth.back();
  EXPECT_LT(horiz_m(re.recs.back().nav, truth_end), 1.5);
  EXPECT_GT(horiz_m(locked.recs.back().nav, truth_end), 5.0);
}

TEST(GnssGate, AdaptedNoiseMakesTheInnovationsConsistent) {
  // The receiver's noise is 1 m; the filter is told 0.2 m.
  const Drive d = make_drive(1.0, 0.2);
  FilterOptions o = options();
  const DriveRun fixed = run(d, o);
  o.gnss_pos_adapt.time_constant_s = 10.0;
  const DriveRun adapted = run(d, o);
  // Over the second half, once the averages have settled (tau = 10 s).
  const auto late_mean_ratio = [](const DriveRun& r) {
    double sum = 0.0;
    int n = 0;
    for (const auto& e : r.recs)
      if (e.t_s > 60.0 && (e.gnss_used || e.gnss_rejected)) {
        sum += e.nis;
        ++n;
      }
    return sum / (3.0 * n);
  };
  EXPECT_GT(late_mean_ratio(fixed), 5.0);
  EXPECT_NEAR(late_mean_ratio(adapted), 1.0, 0.3);
}

TEST(GnssNoiseAdapter, RecoversTheMeasurementVariance) {
  GnssNoiseAdaptation a;
  a.time_constant_s = 20.0;
  GnssNoiseAdapter ad(a);
  std::mt19937 rng(3);
  // S = H P H^T + R with H P H^T = 0.04 m^2 and R = 0.64 m^2 (sigma 0.8 m).
  std::normal_distribution<double> y(0.0, std::sqrt(0.04 + 0.64));
  const Eigen::Vector3d floor = Eigen::Vector3d::Constant(0.1);
  EXPECT_EQ(ad.sigma(floor), floor) << "no estimate before the averages hold enough weight";
  for (int k = 0; k < 3000; ++k)
    ad.observe(0.1 * k, Eigen::Vector3d(y(rng), y(rng), y(rng)), Eigen::Vector3d::Constant(0.04));
  const Eigen::Vector3d s = ad.sigma(floor);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(s(i), 0.8, 0.15);
  // Never below the fix's own sigma, never above the cap.
  EXPECT_EQ(ad.sigma(Eigen::Vector3d::Constant(2.0)), Eigen::Vector3d::Constant(2.0));
  GnssNoiseAdaptation capped = a;
  capped.sigma_max = 0.5;
  GnssNoiseAdapter c(capped);
  for (int k = 0; k < 3000; ++k)
    c.observe(0.1 * k, Eigen::Vector3d(y(rng), y(rng), y(rng)), Eigen::Vector3d::Constant(0.04));
  EXPECT_DOUBLE_EQ(c.sigma(floor).maxCoeff(), 0.5);
}

TEST(GnssGate, DriftRuleTellsAStepFromADriftingIns) {
  const Drive d = make_drive(0.3, 0.3);
  FilterOptions o = options();
  o.ekf.innovation_gate_chi2 = 16.27;
  o.gnss_reacquire_drift_mps = 0.5;
  o.gnss_reacquire_fixes = 3;
  // A 10 s step of 10 m north from 50 s: the innovation leaves the last accepted one at once.
  const Jumps step = fixes_moved(250, 300, 10.0);
  const DriveRun clean = run(d, o);
  const DriveRun stepped = run(d, o, step);
  EXPECT_EQ(stepped.stats.gnss_rejected, clean.stats.gnss_rejected + 50);
  EXPECT_EQ(stepped.stats.gnss_reacquired, 0u);
  // As if those 10 s had no GNSS: the step never reaches the solution.
  const DriveRun without =
      run(d, o, fixes_moved(250, 300, std::numeric_limits<double>::quiet_NaN()));
  for (std::size_t i = 0; i < clean.recs.size(); ++i)
    ASSERT_EQ(stepped.recs[i].nav.lat_rad, without.recs[i].nav.lat_rad) << i;
  // The INS that drifted through a 40 s outage with too small a covariance: re-acquired within
  // three fixes of the outage's end, by the drift test alone.
  Drive drifting = make_drive(0.3, 0.3);
  for (auto& s : drifting.tr.rates) s.accel_b += Eigen::Vector3d(0.05, 0.04, 0.0);
  FilterOptions od = o;
  od.ekf.imu = ImuErrorModel::from_datasheet(0.01, 0.005, 0.1, 1.0, 3600.0, 3600.0);
  od.ekf.initial.acc_bias_mps2 = 1e-4;
  od.outages.list = {{40.0, 40.0}};
  const DriveRun re = run(drifting, od);
  ASSERT_GE(re.stats.gnss_reacquired, 1u);
  const double first = first_reacquired_t_s(re);
  EXPECT_LT(first, 80.7);  // the third fix after the outage
  // This filter's IMU model is 50 times too optimistic: after re-acquisition its velocity error
  // soon outruns the drift budget again. With the lock-out fallback as well (the defaults) it
  // keeps coming back to GNSS; without either it never does.
  od.gnss_reacquire_after_s = 10.0;
  const DriveRun both = run(drifting, od);
  od.gnss_reacquire_drift_mps = 0.0;
  od.gnss_reacquire_after_s = 0.0;
  const DriveRun locked = run(drifting, od);
  EXPECT_EQ(locked.stats.gnss_reacquired, 0u);
  const double err_locked = horiz_m(locked.recs.back().nav, drifting.tr.truth.back());
  EXPECT_LT(horiz_m(re.recs.back().nav, drifting.tr.truth.back()), err_locked);
  EXPECT_LT(horiz_m(both.recs.back().nav, drifting.tr.truth.back()), 0.1 * err_locked);
}

TEST(GnssDownweight, FactorBringsTheDiagonalNisToTheGate) {
  const Eigen::Vector3d y(0.9, -0.4, 0.3), sigma(0.1, 0.1, 0.2);
  const Eigen::Vector3d s_diag = Eigen::Vector3d(0.05, 0.05, 0.08).cwiseAbs2() + sigma.cwiseAbs2();
  const double gate = 16.27;
  const double lambda = downweight_factor(y, s_diag, sigma, gate);
  const Eigen::Vector3d hph = s_diag - sigma.cwiseAbs2();
  const double nis = (y.cwiseAbs2().array() / (hph + lambda * sigma.cwiseAbs2()).array()).sum();
  EXPECT_NEAR(nis, gate, 1e-9 * gate);
  EXPECT_GT(lambda, 1.0);
  // Within the gate already: R as given.
  EXPECT_EQ(downweight_factor(0.01 * y, s_diag, sigma, gate), 1.0);
}

TEST(GnssGate, DownweightsAModerateExcursionAndStillRejectsJumpsAndSteps) {
  const Drive d = make_drive(0.3, 0.3);
  FilterOptions o = options();
  o.ekf.innovation_gate_chi2 = 16.27;
  o.gnss_reacquire_after_s = 10.0;
  o.gnss_reacquire_drift_mps = 0.5;
  o.gnss_downweight_below_chi2 = 100.0;
  FilterOptions hard = o;
  hard.gnss_downweight_below_chi2 = 0.0;
  FilterOptions off = o;
  off.ekf.innovation_gate_chi2 = 0.0;
  const DriveRun clean = run(d, o);
  // A 2 m excursion of one fix (about 6 sigma of S, a NIS near 40): applied down-weighted, so it
  // moves the solution, by less than without the gate; the hard gate leaves it out.
  const Jumps moderate = {{300, 2.0}};
  const DriveRun dw = run(d, o, moderate), rejected = run(d, hard, moderate);
  EXPECT_EQ(dw.stats.gnss_downweighted, clean.stats.gnss_downweighted + 1);
  EXPECT_EQ(dw.stats.gnss_rejected, clean.stats.gnss_rejected);
  EXPECT_EQ(rejected.stats.gnss_rejected, run(d, hard).stats.gnss_rejected + 1);
  const DriveRun base_off = run(d, off), pulled_off = run(d, off, moderate);
  double pull_dw = 0.0, pull_off = 0.0;
  for (std::size_t i = 0; i < clean.recs.size(); ++i) {
    pull_dw = std::max(pull_dw, horiz_m(clean.recs[i].nav, dw.recs[i].nav));
    pull_off = std::max(pull_off, horiz_m(base_off.recs[i].nav, pulled_off.recs[i].nav));
  }
  EXPECT_GT(pull_dw, 1e-3);
  EXPECT_LT(pull_dw, 0.8 * pull_off) << "down-weighted " << pull_dw << " m, gate off " << pull_off;
  // Jumps far beyond the limit: rejected, bit for bit as if they had not come.
  const double kDrop = std::numeric_limits<double>::quiet_NaN();
  const DriveRun jumped = run(d, o, {{150, 10.0}, {450, 50.0}});
  const DriveRun dropped = run(d, o, {{150, kDrop}, {450, kDrop}});
  EXPECT_EQ(jumped.stats.gnss_rejected, clean.stats.gnss_rejected + 2);
  for (std::size_t i = 0; i < clean.recs.size(); ++i)
    ASSERT_EQ(jumped.recs[i].nav.lat_rad, dropped.recs[i].nav.lat_rad) << i;
  // A 10 s step of 10 m: its first fix is beyond the limit and the rest belong to the run of
  // rejections, so none is down-weighted even where the covariance grown while they are rejected
  // would bring a NIS under the limit (a MEMS INS).
  const DriveRun stepped = run(d, o, fixes_moved(250, 300, 10.0));
  const DriveRun without = run(d, o, fixes_moved(250, 300, kDrop));
  EXPECT_EQ(stepped.stats.gnss_downweighted, clean.stats.gnss_downweighted);
  for (std::size_t i = 0; i < clean.recs.size(); ++i)
    ASSERT_EQ(stepped.recs[i].nav.lat_rad, without.recs[i].nav.lat_rad) << i;
  // The moderate excursion right after a rejected jump belongs to the run of rejections: rejected.
  const DriveRun after_jump = run(d, o, {{299, 10.0}, {300, 2.0}});
  EXPECT_EQ(after_jump.stats.gnss_rejected, clean.stats.gnss_rejected + 2);
  EXPECT_EQ(after_jump.stats.gnss_downweighted, clean.stats.gnss_downweighted);
}
