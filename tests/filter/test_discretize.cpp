#include <gtest/gtest.h>

#include <random>

#include "filter/system_model.hpp"

using namespace dkf;
using namespace dkf::filter;

TEST(Discretize, GaussMarkovBiasVarianceIsIndependentOfTheSampleInterval) {
  const ImuErrorModel m = ImuErrorModel::from_datasheet(0.2, 0.05, 2.0, 50.0, 100.0, 100.0);
  NavState nav;
  nav.lat_rad = 0.8;
  // From zero variance, after 50 s of propagation the bias variance must be sigma^2 (1 - exp(-2 t /
  // tau)) whether the steps are 0.01 s or 0.1 s.
  for (double dt : {0.01, 0.1}) {
    Mat15 P = Mat15::Zero();
    const Mat15 F = error_dynamics(nav, Eigen::Vector3d(0, 0, -9.8), m);
    const DiscreteModel d = discretize(F, m, dt);
    const int n = static_cast<int>(std::lround(50.0 / dt));
    for (int i = 0; i < n; ++i) P = d.Phi * P * d.Phi.transpose() + d.Qd;
    const double expect =
        m.gyro_bias_sigma_radps * m.gyro_bias_sigma_radps * (1.0 - std::exp(-1.0));
    EXPECT_NEAR(P(kBg, kBg), expect, 1e-9 * expect) << dt;
    const double expect_a = m.acc_bias_sigma_mps2 * m.acc_bias_sigma_mps2 * (1.0 - std::exp(-1.0));
    EXPECT_NEAR(P(kBa, kBa), expect_a, 1e-9 * expect_a) << dt;
  }
}

TEST(Discretize, VelocityRandomWalkGrowsLinearly) {
  ImuErrorModel m = ImuErrorModel::from_datasheet(0.0, 0.05, 0.0, 0.0, 3600.0, 3600.0);
  NavState nav;
  const Mat15 F = Mat15::Zero();  // isolate the noise term
  const DiscreteModel d = discretize(F, m, 0.01);
  Mat15 P = Mat15::Zero();
  for (int i = 0; i < 3600 * 100 / 36; ++i) P = d.Phi * P * d.Phi.transpose() + d.Qd;  // 100 s
  // VRW 0.05 m/s/sqrt(h) over 100 s: sigma_v = 0.05 * sqrt(100 / 3600).
  EXPECT_NEAR(std::sqrt(P(kVel, kVel)), 0.05 * std::sqrt(100.0 / 3600.0), 1e-9);
}

// The filter's structured path (ErrorDynamics, Transition, propagate_covariance: written by blocks
// for speed) against the dense reference (F as a 15 x 15 matrix, Phi = I + F dt + (F dt)^2 / 2,
// Phi P Phi' + Qd), on random states and random SPD covariances.
TEST(Discretize, StructuredCovariancePropagationEqualsTheDenseFormula) {
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int compared = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const ImuErrorModel m = ImuErrorModel::from_datasheet(
        0.2 * (1.5 + u(rng)), 0.05 * (1.5 + u(rng)), 2.0 * (1.5 + u(rng)), 50.0 * (1.5 + u(rng)),
        300.0 * (1.5 + u(rng)), 500.0 * (1.5 + u(rng)));
    NavState nav;
    nav.lat_rad = 1.4 * u(rng);
    nav.lon_rad = 3.0 * u(rng);
    nav.h_m = 500.0 * (1.0 + u(rng));
    nav.v_n = Eigen::Vector3d(30.0 * u(rng), 30.0 * u(rng), 2.0 * u(rng));
    nav.q_bn = Eigen::Quaterniond(
        dcm_from_euler(Eigen::Vector3d(0.3 * u(rng), 0.3 * u(rng), 3.0 * u(rng))));
    const Eigen::Vector3d f_b(2.0 * u(rng), 2.0 * u(rng), -9.8 + u(rng));
    const double dt = trial % 2 ? 0.01 : 0.1 * (1.0 + u(rng));

    const ErrorDynamics blocks = error_dynamics_blocks(nav, f_b, m);
    const Mat15 F = error_dynamics(nav, f_b, m);
    ASSERT_EQ(blocks.dense(), F);
    const DiscreteModel d = discretize(F, m, dt);
    const Transition t = discretize(blocks, m, dt);
    // The closed form of the second-order Phi equals the dense I + F dt + (F dt)^2 / 2 outside the
    // bias blocks, and the structured Phi equals the dense one.
    const Mat15 dense = Mat15::Identity() + F * dt + 0.5 * (F * dt) * (F * dt);
    EXPECT_LT((d.Phi.topRows<9>() - dense.topRows<9>()).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((t.phi() - d.Phi).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_TRUE(t.top.bottomRows<3>().isZero(0.0));

    // Random SPD P with a spread of scales (m^2 to (rad/s)^2), as a filter's covariance has.
    Vec15 scale;
    scale << Eigen::Vector3d::Constant(1.0), Eigen::Vector3d::Constant(0.1),
        Eigen::Vector3d::Constant(1e-2), Eigen::Vector3d::Constant(1e-3),
        Eigen::Vector3d::Constant(1e-5);
    Mat15 L = Mat15::Random();
    L.diagonal().array() += 4.0;
    Mat15 P = scale.asDiagonal() * (L * L.transpose()) * scale.asDiagonal();
    P = (0.5 * (P + P.transpose())).eval();  // exactly symmetric, as the filter keeps it
    Vec15 x = scale.asDiagonal() * Vec15::Random();
    const Mat15 expect = d.Phi * P * d.Phi.transpose() + d.Qd;
    const Vec15 expect_x = d.Phi * x;
    propagate_covariance(P, t);
    t.apply(x);
    // Relative to each element's scale (sqrt(P_ii P_jj)), so the small bias blocks count too.
    const Vec15 s = expect.diagonal().cwiseSqrt();
    const Mat15 rel = (P - expect).cwiseAbs().cwiseQuotient(s * s.transpose());
    EXPECT_LT(rel.maxCoeff(), 1e-12) << "trial " << trial;
    EXPECT_EQ(P, P.transpose());
    EXPECT_LT((x - expect_x).cwiseAbs().maxCoeff(), 1e-12 * expect_x.cwiseAbs().maxCoeff());
    ++compared;
  }
  EXPECT_EQ(compared, 200);
}
