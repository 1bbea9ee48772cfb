// The IMU white noise without GNSS (FilterOptions::unaided_imu): which intervals are propagated
// with it (recomputed here from the fix schedule and the rule "the last accepted fix is older than
// after_s at the interval's start"), the covariance step against the dense discretisation
// (filter/system_model.hpp: Phi P Phi' + Qd with the trapezoidal Qd of the switched densities), and
// that the option off changes nothing.
#include <gtest/gtest.h>

#include <cmath>

#include "filter/filter.hpp"
#include "filter/system_model.hpp"
#include "geodesy/wgs84.hpp"
#include "ins/increments.hpp"
#include "sim/scenarios.hpp"
#include "weaving_drive.hpp"

using namespace dkf;
using namespace dkf::filter;

namespace {

using Drive = test::WeavingDrive;

/// 120 s of weaving at 50 Hz, error-free GNSS every 0.2 s (sigma 0.3 m).
Drive make_drive() {
  return test::weaving_drive({});
}

FilterOptions options() {
  FilterOptions o;
  o.ekf.imu = ImuErrorModel::from_datasheet(0.2, 0.05, 5.0, 100.0, 3600.0, 3600.0);
  return o;
}

struct DriveRun {
  std::vector<EpochRecord> recs;
  std::vector<Mat15> P;
  RunStats stats;
};

DriveRun run(const Drive& d, const FilterOptions& o, bool feed_fixes = true) {
  Filter f(d.tr.truth.front(), o);
  DriveRun r;
  std::size_t g = 0;
  for (const ImuSample& s : d.tr.rates) {
    while (feed_fixes && g < d.gnss.size() && d.gnss[g].t_s <= s.t_s + 1e-9) f.feed(d.gnss[g++]);
    r.recs.push_back(f.feed(s));
    r.P.push_back(f.ekf().covariance());
  }
  r.stats = f.stats();
  return r;
}

}  // namespace

TEST(UnaidedImuNoise, SetWhiteNoiseTakesEffectAtTheNextInterval) {
  // Ekf B switches from the aided to the unaided densities after one interval; Ekf C starts with
  // the unaided ones and is given B's covariance after that interval: the second interval must
  // then be the same in both, bit for bit (the cached interval terms are recomputed).
  const Drive d = make_drive();
  const ImuErrorModel m0 = options().ekf.imu;
  ImuErrorModel m1 = m0;
  m1.arw_rad_per_sqrt_s *= 7.0;
  m1.vrw_mps_per_sqrt_s *= 13.0;
  EkfOptions o0, o1;
  o0.imu = m0;
  o1.imu = m1;
  Ekf B(d.tr.truth.front(), o0), C(d.tr.truth.front(), o1);
  ins::IncrementBuilder ib;
  std::vector<ImuIncrement> inc;
  for (std::size_t k = 0; k < 4; ++k)
    if (auto i = ib.push(d.tr.rates[k])) inc.push_back(*i);
  ASSERT_GE(inc.size(), 2u);
  B.predict(inc[0]);
  C.predict(inc[0]);
  C.set_covariance(B.covariance());
  const Mat15 P1 = B.covariance();
  const NavState nav1 = B.nav();
  B.set_white_noise(m1.arw_rad_per_sqrt_s, m1.vrw_mps_per_sqrt_s);
  EXPECT_EQ(B.options().imu.arw_rad_per_sqrt_s, m1.arw_rad_per_sqrt_s);
  B.predict(inc[1]);
  C.predict(inc[1]);
  EXPECT_EQ(B.covariance(), C.covariance());
  // Against the dense reference Phi P Phi' + Qd of the unaided model.
  const Eigen::Vector3d f_b = inc[1].dv_b / inc[1].dt_s;
  const DiscreteModel dm = discretize(error_dynamics(nav1, f_b, m1), m1, inc[1].dt_s);
  const Mat15 ref = dm.Phi * P1 * dm.Phi.transpose() + dm.Qd;
  EXPECT_LT((B.covariance() - ref).cwiseAbs().maxCoeff(), 1e-12 * ref.cwiseAbs().maxCoeff());
  // The velocity variance grew by the unaided q_a dt (plus the transition of P1), more than the
  // aided model's.
  const DiscreteModel d0 = discretize(error_dynamics(nav1, f_b, m0), m0, inc[1].dt_s);
  EXPECT_GT(dm.Qd(kVel, kVel), 100.0 * d0.Qd(kVel, kVel));
}

TEST(UnaidedImuNoise, OffChangesNothing) {
  const Drive d = make_drive();
  FilterOptions o = options();
  o.outages.list = {{40.0, 20.0}};
  FilterOptions off = o;
  off.unaided_imu.arw_rad_per_sqrt_s = 1e-3;  // given, but after_s = 0: off
  off.unaided_imu.vrw_mps_per_sqrt_s = 1e-2;
  const DriveRun a = run(d, o), b = run(d, off);
  ASSERT_EQ(a.P.size(), b.P.size());
  for (std::size_t k = 0; k < a.P.size(); ++k) ASSERT_EQ(a.P[k], b.P[k]) << "epoch " << k;
  EXPECT_EQ(b.stats.unaided_imu_epochs, 0u);
}

TEST(UnaidedImuNoise, UsedExactlyWhileTheLastAcceptedFixIsOlderThanAfterS) {
  const Drive d = make_drive();
  FilterOptions o = options();
  o.outages.list = {{40.0, 20.0}, {80.0, 1.5}};  // the second is shorter than after_s
  o.unaided_imu.after_s = 2.0;
  o.unaided_imu.arw_rad_per_sqrt_s = 5.0 * o.ekf.imu.arw_rad_per_sqrt_s;
  o.unaided_imu.vrw_mps_per_sqrt_s = 20.0 * o.ekf.imu.vrw_mps_per_sqrt_s;
  const DriveRun r = run(d, o);
  // The rule, recomputed from the schedule: interval k (from rates[k - 1] to rates[k]) is unaided
  // when the last fix used at or before rates[k - 1] is more than after_s old (no gate here: every
  // fix outside the outages is used, at the first IMU epoch at or after its time).
  std::size_t expected = 0, g = 0;
  double last_fix = -1e300;
  for (std::size_t k = 0; k < d.tr.rates.size(); ++k) {
    const double t = d.tr.rates[k].t_s;
    if (k > 0 && d.tr.rates[k - 1].t_s - last_fix > o.unaided_imu.after_s) ++expected;
    while (g < d.gnss.size() && d.gnss[g].t_s <= t + 1e-9) {
      if (!o.outages.in_outage(d.gnss[g].t_s)) last_fix = d.gnss[g].t_s;
      ++g;
    }
  }
  EXPECT_EQ(r.stats.unaided_imu_epochs, expected);
  // From 2 s after the last fix before the outage (39.8 s) to its end at 60 s, at 50 Hz; none of
  // the 1.5 s outage.
  EXPECT_NEAR(static_cast<double>(expected), (60.0 - 39.8 - 2.0) * 50.0, 2.0);
  // The horizontal velocity variance at the end of the long outage exceeds the aided filter's by
  // the free-inertial growth of the extra white noise over the T s it was used: dq_v T from the
  // velocity random walk and g^2 dq_theta T^3 / 3 from the tilt's random walk through the specific
  // force (free-inertial error growth: Groves 2013, chapter 5; Titterton & Weston 2004, Strapdown
  // Inertial Navigation Technology, 2nd ed., chapter 12), within 15 %. Back
  // near the aided filter's once GNSS has been used for a minute.
  FilterOptions plain = o;
  plain.unaided_imu = {};
  const DriveRun p = run(d, plain);
  const auto at = [&](double t_s) {
    std::size_t k = 0;
    while (k + 1 < d.tr.rates.size() && d.tr.rates[k].t_s < t_s - 1e-9) ++k;
    return k;
  };
  ASSERT_LT(d.tr.rates.front().t_s, 1.0);
  const std::size_t end = at(59.9);
  const double T = static_cast<double>(expected) / 50.0, grav = 9.80;
  const auto sq = [](double x) { return x * x; };
  const double dq_v = sq(o.unaided_imu.vrw_mps_per_sqrt_s) - sq(o.ekf.imu.vrw_mps_per_sqrt_s);
  const double dq_th = sq(o.unaided_imu.arw_rad_per_sqrt_s) - sq(o.ekf.imu.arw_rad_per_sqrt_s);
  const double growth = dq_v * T + grav * grav * dq_th * T * T * T / 3.0;
  for (int i = 0; i < 2; ++i)
    EXPECT_NEAR(r.P[end](kVel + i, kVel + i) - p.P[end](kVel + i, kVel + i), growth, 0.15 * growth)
        << "axis " << i;
  const std::size_t later = at(119.0);
  EXPECT_NEAR(std::sqrt(r.P[later](kVel, kVel)), std::sqrt(p.P[later](kVel, kVel)),
              0.1 * std::sqrt(p.P[later](kVel, kVel)));
}

TEST(UnaidedImuNoise, BeforeTheFirstFixTheUnaidedModelIsUsed) {
  // No fix at all: every interval is unaided, so the filter is the plain filter with the unaided
  // densities, bit for bit.
  const Drive d = make_drive();
  FilterOptions o = options();
  o.unaided_imu.after_s = 1.0;
  o.unaided_imu.arw_rad_per_sqrt_s = 3.0 * o.ekf.imu.arw_rad_per_sqrt_s;
  o.unaided_imu.vrw_mps_per_sqrt_s = 3.0 * o.ekf.imu.vrw_mps_per_sqrt_s;
  FilterOptions ref = options();
  ref.ekf.imu.arw_rad_per_sqrt_s = o.unaided_imu.arw_rad_per_sqrt_s;
  ref.ekf.imu.vrw_mps_per_sqrt_s = o.unaided_imu.vrw_mps_per_sqrt_s;
  const DriveRun a = run(d, o, false), b = run(d, ref, false);
  for (std::size_t k = 0; k < a.P.size(); ++k) ASSERT_EQ(a.P[k], b.P[k]) << "epoch " << k;
  EXPECT_EQ(a.stats.unaided_imu_epochs, d.tr.rates.size() - 1);
  // Only one density given: the other is the aided one.
  FilterOptions one = o;
  one.unaided_imu.vrw_mps_per_sqrt_s = 0.0;
  FilterOptions ref1 = ref;
  ref1.ekf.imu.vrw_mps_per_sqrt_s = options().ekf.imu.vrw_mps_per_sqrt_s;
  const DriveRun c = run(d, one, false), e = run(d, ref1, false);
  EXPECT_EQ(c.P.back(), e.P.back());
}
