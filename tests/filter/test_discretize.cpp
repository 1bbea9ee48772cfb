#include <gtest/gtest.h>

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

TEST(Discretize, StructuredCovariancePropagationEqualsTheDenseFormula) {
  const ImuErrorModel m = ImuErrorModel::from_datasheet(0.2, 0.05, 2.0, 50.0, 300.0, 500.0);
  NavState nav;
  nav.lat_rad = 0.85;
  nav.h_m = 200.0;
  nav.v_n = Eigen::Vector3d(12, -4, 0.3);
  nav.q_bn = Eigen::Quaterniond(dcm_from_euler(Eigen::Vector3d(0.02, -0.05, 1.3)));
  const Mat15 F = error_dynamics(nav, Eigen::Vector3d(0.5, -0.3, -9.7), m);
  for (double dt : {0.01, 0.1}) {
    const DiscreteModel d = discretize(F, m, dt);
    // The closed form of the second-order Phi equals the dense I + F dt + (F dt)^2 / 2 outside the
    // bias blocks.
    const Mat15 dense = Mat15::Identity() + F * dt + 0.5 * (F * dt) * (F * dt);
    EXPECT_LT((d.Phi.topRows<9>() - dense.topRows<9>()).cwiseAbs().maxCoeff(), 1e-15);
    Eigen::Matrix<double, 15, 15> Lr = Eigen::Matrix<double, 15, 15>::Random();
    Mat15 P = Lr * Lr.transpose() * 1e-2;
    const Mat15 expect = d.Phi * P * d.Phi.transpose() + d.Qd;
    propagate_covariance(P, d);
    EXPECT_LT((P - expect).cwiseAbs().maxCoeff(), 1e-14 * expect.cwiseAbs().maxCoeff());
  }
}
