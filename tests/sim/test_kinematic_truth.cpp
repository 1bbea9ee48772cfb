#include <gtest/gtest.h>

#include "common/units.hpp"
#include "geodesy/wgs84.hpp"
#include "sim/scenarios.hpp"

using namespace dkf;

TEST(KinematicTruth, StationaryOutputIsEarthRateAndMinusGravity) {
  const double lat = 0.8;
  const auto run = sim::generate_truth(sim::stationary(0.0), lat, 0.1, 50.0, 1.0, 100.0);
  ASSERT_EQ(run.truth.size(), 101u);
  ASSERT_EQ(run.increments.size(), 100u);
  const Vector3d w = geodesy::omega_ie_n(lat), g = geodesy::gravity_n(lat, 50.0);
  EXPECT_LT((run.rates[5].gyro_b - w).norm(), 1e-15);
  EXPECT_LT((run.rates[5].accel_b + g).norm(), 1e-12);
  EXPECT_LT((run.increments[3].accel_b - (-g * 0.01)).norm(), 1e-12);
}

TEST(KinematicTruth, TurnHasConstantBodyRateAndCentripetalForce) {
  const double v = 10.0, r = 0.1;
  const auto run = sim::generate_truth(sim::constant_turn(v, r), 0.8, 0.1, 50.0, 10.0, 100.0);
  const Vector3d f = run.rates[500].accel_b;
  EXPECT_NEAR(f.y(), v * r, 2e-3);  // centripetal (right in FRD for a right turn) plus Coriolis
  EXPECT_NEAR(run.rates[500].gyro_b.z(), r, 1e-4);
  // The truth position moves along a circle: after a full revolution it is back near the start.
  const auto full =
      sim::generate_truth(sim::constant_turn(v, r), 0.8, 0.1, 50.0, 2 * M_PI / r, 100.0);
  const auto& a = full.truth.front();
  const auto& b = full.truth.back();
  EXPECT_LT(
      geodesy::ned_offset_exact(a.lat_rad, a.lon_rad, a.h_m, b.lat_rad, b.lon_rad, b.h_m).norm(),
      0.2);
}
