// Statistics of each simulated IMU error term, against the values configured. Thresholds are
// several standard errors of the estimate wide (stated per test), so a wrong scaling (a missing
// sqrt(dt), a discretisation that depends on the rate) fails them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "common/units.hpp"
#include "sim/imu_errors.hpp"
#include "sim/rng.hpp"
#include "sim/simulate.hpp"
#include "sim/thermal_model.hpp"

using namespace dkf;
using sim::ImuErrorSpec;

namespace {

std::vector<ImuSample> zeros(std::size_t n, double dt, ImuSample::Kind kind) {
  std::vector<ImuSample> v(n);
  for (std::size_t k = 0; k < n; ++k)
    v[k] = {static_cast<double>(k + 1) * dt, kind, Vector3d::Zero(), Vector3d::Zero()};
  return v;
}

/// Variance pooled over the three axes (zero-mean processes).
double pooled_var(const std::vector<Vector3d>& x) {
  double s = 0.0;
  for (const Vector3d& v : x) s += v.squaredNorm();
  return s / (3.0 * static_cast<double>(x.size()));
}

}  // namespace

TEST(Rng, EngineIsTheStandardOne) {
  // [rand.predef]: the 10000th output of a default-constructed std::mt19937_64. If this fails, the
  // toolchain's engine is not the standard's and "same seed, same output" cannot hold across
  // platforms.
  std::mt19937_64 e;
  e.discard(9999);
  EXPECT_EQ(e(), 9981545732273789042ULL);
}

TEST(Rng, SameSeedSameBitsAndStreamsIndependent) {
  sim::Rng a(42, sim::Stream::kGyroWhite), b(42, sim::Stream::kGyroWhite),
      c(42, sim::Stream::kAccelWhite);
  int equal_c = 0;
  double mean = 0.0, var = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = a.normal(), y = b.normal(), z = c.normal();
    ASSERT_EQ(x, y);
    equal_c += (x == z);
    mean += x;
    var += x * x;
  }
  EXPECT_EQ(equal_c, 0);
  // N(0,1): mean within 5 standard errors (5 / sqrt(n) = 0.011), variance within 5 * sqrt(2 / n)
  // = 1.6 %.
  EXPECT_NEAR(mean / n, 0.0, 0.011);
  EXPECT_NEAR(var / n, 1.0, 0.016);
}

TEST(ImuErrors, WhiteNoiseDensityOnIncrementsAndRates) {
  ImuErrorSpec spec;
  spec.gyro.white_density = units::deg_per_sqrt_h(0.3);
  spec.accel.white_density = units::mps_per_sqrt_h(0.05);
  for (double rate : {10.0, 200.0}) {
    const double dt = 1.0 / rate;
    for (auto kind : {ImuSample::Kind::kIncrement, ImuSample::Kind::kRate}) {
      const auto out = sim::apply_imu_errors(zeros(100000, dt, kind), dt, spec, 7);
      std::vector<Vector3d> g, a;
      for (const auto& s : out.samples) {
        g.push_back(s.gyro_b);
        a.push_back(s.accel_b);
      }
      // Increment over dt: N sqrt(dt); sampled rate: N / sqrt(dt). 300000 draws: 1 sigma of the std
      // is 0.13 %.
      const double expect_scale =
          kind == ImuSample::Kind::kIncrement ? std::sqrt(dt) : 1.0 / std::sqrt(dt);
      EXPECT_NEAR(std::sqrt(pooled_var(g)) / (spec.gyro.white_density * expect_scale), 1.0, 0.01);
      EXPECT_NEAR(std::sqrt(pooled_var(a)) / (spec.accel.white_density * expect_scale), 1.0, 0.01);
    }
  }
}

// The Gauss-Markov bias's variance and correlation time are the configured ones at any sample rate
// (exact discretisation). 3 axes x 40000 s / tau = 30 s: about 2000 correlation times per axis, so
// the variance is known to sqrt(2 / 2000) ~ 3 % per axis, 2 % pooled; threshold 8 %.
TEST(ImuErrors, GaussMarkovStatisticsDoNotDependOnRate) {
  ImuErrorSpec spec;
  spec.gyro.gm_sigma = units::deg_per_h(10.0);
  spec.gyro.gm_tau_s = 30.0;
  spec.accel.gm_sigma = 1e-3;
  spec.accel.gm_tau_s = 30.0;
  for (double rate : {5.0, 100.0}) {
    const double dt = 1.0 / rate;
    const std::size_t n = static_cast<std::size_t>(40000.0 * rate);
    const auto out = sim::apply_imu_errors(zeros(n, dt, ImuSample::Kind::kIncrement), dt, spec, 3);
    std::vector<Vector3d> bg, ba;
    for (const auto& t : out.trace) {
      bg.push_back(t.b_gyro_b);
      ba.push_back(t.b_acc_b);
    }
    EXPECT_NEAR(pooled_var(bg) / std::pow(spec.gyro.gm_sigma, 2), 1.0, 0.08) << rate << " Hz";
    EXPECT_NEAR(pooled_var(ba) / std::pow(spec.accel.gm_sigma, 2), 1.0, 0.08) << rate << " Hz";
    // Autocorrelation at lag tau is exp(-1) = 0.368 (standard error about 0.02).
    const std::size_t lag = static_cast<std::size_t>(30.0 * rate);
    double c = 0.0;
    for (std::size_t k = 0; k + lag < n; ++k) c += bg[k].dot(bg[k + lag]);
    c /= 3.0 * static_cast<double>(n - lag) * std::pow(spec.gyro.gm_sigma, 2);
    EXPECT_NEAR(c, std::exp(-1.0), 0.06) << rate << " Hz";
  }
}

// Rate random walk: the bias variance grows as K^2 t. 400 seeds x 3 axes: the variance at t = 100 s
// is known to sqrt(2 / 1200) = 4 %; threshold 12 %.
TEST(ImuErrors, RateRandomWalkGrowsLinearly) {
  ImuErrorSpec spec;
  spec.gyro.rate_random_walk_density = 1e-5;
  const double dt = 0.1;
  double v50 = 0.0, v100 = 0.0;
  const int seeds = 400;
  for (int s = 0; s < seeds; ++s) {
    const auto out =
        sim::apply_imu_errors(zeros(1001, dt, ImuSample::Kind::kIncrement), dt, spec, 1000 + s);
    v50 += out.trace[500].b_gyro_b.squaredNorm() / 3.0;
    v100 += out.trace[1000].b_gyro_b.squaredNorm() / 3.0;
  }
  const double K2 = std::pow(spec.gyro.rate_random_walk_density, 2);
  EXPECT_NEAR(v50 / seeds / (K2 * 50.0), 1.0, 0.12);
  EXPECT_NEAR(v100 / seeds / (K2 * 100.0), 1.0, 0.12);
}

// Turn-on bias, scale factor and misalignment: the output is exactly (I + M) y + b, and across
// seeds b and the elements of M have the configured sigmas (500 seeds: 3.2 % standard error of a
// sigma from 1500 draws for b and the diagonal, threshold 10 %).
TEST(ImuErrors, TurnOnBiasScaleFactorAndMisalignment) {
  ImuErrorSpec spec;
  spec.gyro.bias_sigma = units::deg_per_h(50.0);
  spec.gyro.scale_factor_sigma = 500e-6;
  spec.gyro.misalignment_sigma_rad = 0.5e-3;
  spec.accel.bias_sigma = 3e-2;
  spec.accel.scale_factor_sigma = 1000e-6;
  spec.accel.misalignment_sigma_rad = 1e-3;
  const double dt = 0.01;
  std::vector<ImuSample> in(3);
  for (int k = 0; k < 3; ++k)
    in[k] = {(k + 1) * dt, ImuSample::Kind::kIncrement, Vector3d(0.01, -0.02, 0.03),
             Vector3d(0.05, 0.01, -0.098)};
  double sb = 0, ss = 0, sm = 0, sab = 0;
  const int seeds = 500;
  for (int s = 0; s < seeds; ++s) {
    const auto out = sim::apply_imu_errors(in, dt, spec, s);
    for (int k = 0; k < 3; ++k) {
      const Vector3d expect =
          (Matrix3d::Identity() + out.M_gyro) * in[k].gyro_b + out.trace[k].b_gyro_b * dt;
      ASSERT_LT((out.samples[k].gyro_b - expect).norm(), 1e-15);
      const Vector3d expect_a =
          (Matrix3d::Identity() + out.M_acc) * in[k].accel_b + out.trace[k].b_acc_b * dt;
      ASSERT_LT((out.samples[k].accel_b - expect_a).norm(), 1e-15);
    }
    ASSERT_EQ(out.trace[0].b_gyro_b, out.trace[2].b_gyro_b);  // constant over the run
    sb += out.trace[0].b_gyro_b.squaredNorm();
    sab += out.trace[0].b_acc_b.squaredNorm();
    ss += out.M_gyro.diagonal().squaredNorm();
    sm += out.M_gyro.squaredNorm() - out.M_gyro.diagonal().squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(sb / (3 * seeds)) / spec.gyro.bias_sigma, 1.0, 0.1);
  EXPECT_NEAR(std::sqrt(sab / (3 * seeds)) / spec.accel.bias_sigma, 1.0, 0.1);
  EXPECT_NEAR(std::sqrt(ss / (3 * seeds)) / spec.gyro.scale_factor_sigma, 1.0, 0.1);
  EXPECT_NEAR(std::sqrt(sm / (6 * seeds)) / spec.gyro.misalignment_sigma_rad, 1.0, 0.1);
}

// The Gauss-Markov bank standing in for 1/f noise has a flat Allan deviation of 0.664 B inside its
// band (analytic, so the tolerance only covers the ripple of a finite bank and its roll-off at the
// band's ends: 5 %).
TEST(ImuErrors, FlickerBankHasFlatAllanDeviation) {
  const double B = 1.0;
  const auto bank = sim::make_flicker_bank(B, 1.0, 1000.0);
  for (double tau = 2.0; tau <= 500.0; tau *= 1.5) {
    double avar = 0.0;
    for (double T : bank.tau_s) avar += sim::gauss_markov_allan_variance(bank.sigma_each, T, tau);
    EXPECT_NEAR(std::sqrt(avar) / (0.664 * B), 1.0, 0.05) << "tau " << tau;
  }
}

TEST(ImuErrors, DatasheetUnitsRoundTripAndPresets) {
  sim::GyroDatasheet g{50.0, 500.0, 0.5, 0.3, 10.0, 500.0, 1.0, 5.0, 1.0, 1000.0};
  const sim::GyroDatasheet back = sim::gyro_to_datasheet(sim::gyro_from_datasheet(g));
  EXPECT_NEAR(back.bias_deg_h, 50.0, 1e-12);
  EXPECT_NEAR(back.arw_deg_sqrt_h, 0.3, 1e-12);
  EXPECT_NEAR(back.rrw_deg_h_sqrt_h, 1.0, 1e-12);
  const sim::AccelDatasheet a{2.0, 0.0, 0.0, 0.05, 0.5, 100.0, 0.01, 0.1, 1.0, 1000.0};
  const sim::AccelDatasheet aback = sim::accel_to_datasheet(sim::accel_from_datasheet(a));
  EXPECT_NEAR(aback.bias_mg, 2.0, 1e-12);
  EXPECT_NEAR(aback.vrw_mps_sqrt_h, 0.05, 1e-12);
  EXPECT_NEAR(aback.rw_mps_h_sqrt_h, 0.01, 1e-12);
  EXPECT_NEAR(aback.bias_instability_mg, 0.1, 1e-12);
  EXPECT_NEAR(sim::gyro_from_datasheet(g).white_density, 0.3 * M_PI / 180.0 / 60.0, 1e-18);
  EXPECT_NEAR(sim::accel_from_datasheet({1.0}).bias_sigma, 9.80665e-3, 1e-15);
  for (const std::string& name : sim::imu_grade_names()) {
    ImuErrorSpec s;
    ASSERT_TRUE(sim::imu_grade_preset(name, s)) << name;
    EXPECT_GT(s.gyro.white_density, 0.0);
  }
  ImuErrorSpec c, t;
  sim::imu_grade_preset("consumer_mems", c);
  sim::imu_grade_preset("tactical", t);
  EXPECT_GT(c.gyro.bias_instability, 10 * t.gyro.bias_instability);
  EXPECT_FALSE(sim::imu_grade_preset("navigation_grade_typo", c));
}

TEST(Thermal, WarmUpHysteresisAndNonLinearity) {
  sim::ThermalSpec th = sim::industrial_mems_thermal();
  th.drift_amplitude_K = 0.0;
  th.gyro_grad_degph_per_K_per_min.setZero();
  th.acc_grad_mg_per_K_per_min.setZero();
  std::vector<double> t;
  for (double s = 0; s <= 3600; s += 1.0) t.push_back(s);
  const auto b = sim::thermal_bias(th, t, 1);
  EXPECT_NEAR(b.temperature_C.front(), th.ambient_C, 1e-12);
  EXPECT_NEAR(b.temperature_C.back(), th.ambient_C + th.warmup_rise_K * (1 - std::exp(-4.0)), 1e-9);
  // Non-linear: the bias is not an affine function of temperature (c2, c3 terms).
  const double x0 = b.gyro_radps[600].x(), x1 = b.gyro_radps[1200].x(), x2 = b.gyro_radps[3600].x();
  const double T0 = b.temperature_C[600], T1 = b.temperature_C[1200], T2 = b.temperature_C[3600];
  const double affine = x0 + (x1 - x0) * (T2 - T0) / (T1 - T0);
  EXPECT_GT(std::abs(x2 - affine), units::deg_per_h(0.1));
  // Hysteresis: heating then cooling through the same temperature gives a different bias.
  sim::ThermalSpec cyc = th;
  cyc.warmup_rise_K = 0.0;
  cyc.drift_amplitude_K = 9.0;
  cyc.drift_period_min_s = cyc.drift_period_max_s = 2000.0;
  const auto c = sim::thermal_bias(cyc, t, 2);
  double worst = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i)
    for (std::size_t j = i + 1; j < t.size(); ++j)
      if (std::abs(c.temperature_C[i] - c.temperature_C[j]) < 0.01)
        worst = std::max(worst, (c.gyro_radps[i] - c.gyro_radps[j]).norm());
  std::printf(
      "temperature %.2f .. %.2f C, largest bias difference at equal temperature %.2f deg/h\n",
      *std::min_element(c.temperature_C.begin(), c.temperature_C.end()),
      *std::max_element(c.temperature_C.begin(), c.temperature_C.end()),
      worst / units::deg_per_h(1.0));
  EXPECT_GT(worst, units::deg_per_h(0.5));
}

TEST(Simulate, SameSeedSameOutputBitForBit) {
  sim::SimConfig cfg;
  cfg.profile.start.speed_mps = 10.0;
  sim::Segment s;
  s.type = sim::Segment::Type::kTurn;
  s.angle_rad = 1.0;
  s.yaw_rate_radps = 0.2;
  cfg.profile.segments = {s};
  cfg.duration_s = 20.0;
  sim::imu_grade_preset("consumer_mems", cfg.imu);
  cfg.thermal = sim::industrial_mems_thermal();
  cfg.gnss.outages = {{5.0, 3.0}};
  cfg.gnss.lever_arm_b_m = Vector3d(1.0, 0.0, -1.5);
  const auto a = sim::simulate(cfg), b = sim::simulate(cfg);
  cfg.seed = 2;
  const auto c = sim::simulate(cfg);
  ASSERT_EQ(a.data.imu.size(), 2001u);
  ASSERT_EQ(a.data.gnss.size(), 21u - 3u);
  for (std::size_t k = 0; k < a.data.imu.size(); ++k) {
    ASSERT_EQ(a.data.imu[k].gyro_b, b.data.imu[k].gyro_b);
    ASSERT_EQ(a.data.imu[k].accel_b, b.data.imu[k].accel_b);
  }
  EXPECT_NE(a.data.imu[100].gyro_b, c.data.imu[100].gyro_b);
  for (const auto& f : a.data.gnss) EXPECT_FALSE(f.t_s >= 5.0 && f.t_s < 8.0);
  EXPECT_EQ(a.data.reference.size(), 2001u);
}
