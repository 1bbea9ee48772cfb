#include <gtest/gtest.h>

#include "ins/increments.hpp"

using namespace dkf;

TEST(IncrementBuilder, RatesAreIntegratedTrapezoidallyWithPerSampleDt) {
  ins::IncrementBuilder b;
  EXPECT_FALSE(
      b.push({1.0, ImuSample::Kind::kRate, Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, -10)}));
  auto inc =
      b.push({1.1, ImuSample::Kind::kRate, Eigen::Vector3d(3, 0, 0), Eigen::Vector3d(0, 0, -8)});
  ASSERT_TRUE(inc);
  EXPECT_NEAR(inc->dt_s, 0.1, 1e-15);
  EXPECT_NEAR(inc->dtheta_b.x(), 0.2, 1e-15);
  EXPECT_NEAR(inc->dv_b.z(), -0.9, 1e-15);
  inc = b.push({1.31, ImuSample::Kind::kRate, Eigen::Vector3d(3, 0, 0), Eigen::Vector3d(0, 0, -8)});
  EXPECT_NEAR(inc->dt_s, 0.21, 1e-12);
  EXPECT_NEAR(inc->dtheta_b.x(), 0.63, 1e-12);
}

TEST(IncrementBuilder, IncrementsPassThroughAndResetForgetsTheClock) {
  ins::IncrementBuilder b;
  b.push({0.0, ImuSample::Kind::kIncrement, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});
  auto inc = b.push({0.01, ImuSample::Kind::kIncrement, Eigen::Vector3d(1e-3, 0, 0),
                     Eigen::Vector3d(0, 0, -0.098)});
  ASSERT_TRUE(inc);
  EXPECT_EQ(inc->dtheta_b.x(), 1e-3);
  EXPECT_NEAR(inc->dt_s, 0.01, 1e-15);
  b.reset();
  EXPECT_FALSE(
      b.push({2.0, ImuSample::Kind::kIncrement, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}));
}
