// Mechanization against analytic trajectories with exact, error-free 100 Hz IMU input.
#include <gtest/gtest.h>

#include "common/units.hpp"
#include "geodesy/wgs84.hpp"
#include "ins/increments.hpp"
#include "ins/strapdown.hpp"
#include "sim/scenarios.hpp"

using namespace dkf;

namespace {

struct Errors {
  double pos_m, vel_mps, att_rad;
};

Errors run(const sim::KinematicsFn& kin, bool use_rates, double duration_s = 600.0) {
  const double lat0 = 48.98 * units::kDegToRad, lon0 = 8.47 * units::kDegToRad, h0 = 120.0;
  const sim::TruthRun tr = sim::generate_truth(kin, lat0, lon0, h0, duration_s, 100.0);
  ins::Strapdown ins(tr.truth.front());
  ins::IncrementBuilder builder;
  const auto& samples = use_rates ? tr.rates : tr.increments;
  if (!use_rates) {
    // Increments carry their own interval; start the builder's clock at t = 0.
    builder.push({0.0, ImuSample::Kind::kIncrement, Vector3d::Zero(), Vector3d::Zero()});
  }
  for (const ImuSample& s : samples) {
    if (auto inc = builder.push(s)) ins.propagate(*inc);
  }
  const NavState& e = ins.state();
  const NavState& t = tr.truth.back();
  EXPECT_NEAR(e.t_s, t.t_s, 1e-9);
  const Vector3d dp =
      geodesy::ned_offset_exact(t.lat_rad, t.lon_rad, t.h_m, e.lat_rad, e.lon_rad, e.h_m);
  const double att = rotvec_from_quat(e.q_bn * t.q_bn.conjugate()).norm();
  return {dp.norm(), (e.v_n - t.v_n).norm(), att};
}

void check(const char* name, const sim::KinematicsFn& kin) {
  for (bool rates : {false, true}) {
    const Errors err = run(kin, rates);
    // Stated result, so the log shows what the mechanization reaches, not only that it passes.
    std::printf(
        "[%s, %s input] after 600 s: position %.3e m, velocity %.3e m/s, attitude %.3e rad\n", name,
        rates ? "rate" : "increment", err.pos_m, err.vel_mps, err.att_rad);
    EXPECT_LT(err.pos_m, 0.01) << name;
    EXPECT_LT(err.vel_mps, 1e-4) << name;
    EXPECT_LT(err.att_rad, 1e-7) << name;
  }
}

}  // namespace

TEST(Strapdown, Stationary) {
  check("stationary", sim::stationary(0.3));
}
TEST(Strapdown, ConstantVelocityAlongMeridian) {
  check("meridian", sim::constant_velocity(20.0, 0.0));
}
TEST(Strapdown, ConstantVelocityAlongParallel) {
  check("parallel", sim::constant_velocity(20.0, M_PI / 2));
}
TEST(Strapdown, ConstantRateTurn) {
  check("turn", sim::constant_turn(10.0, 3.0 * units::kDegToRad));
}
TEST(Strapdown, Climbing) {
  check("climb", sim::climb(15.0, 1.0, 0.7));
}
TEST(Strapdown, Weaving) {
  check("weaving", sim::weaving(12.0));
}
