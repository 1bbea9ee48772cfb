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

/// Bounds of one run: about 10 times the error measured (the measured values, from the printed
/// line, are in the comment at each scenario: AMD EPYC, GCC 12, Release -O3 -march=native, commit
/// d5c0355f), so that a mechanization change that loses an order of magnitude fails.
struct Bounds {
  double pos_m, vel_mps, att_rad;
};

void check(const char* name, const sim::KinematicsFn& kin, const Bounds& increment,
           const Bounds& rate) {
  for (bool rates : {false, true}) {
    const Errors err = run(kin, rates);
    // Stated result, so the log shows what the mechanization reaches, not only that it passes.
    std::printf(
        "[%s, %s input] after 600 s: position %.3e m, velocity %.3e m/s, attitude %.3e rad\n", name,
        rates ? "rate" : "increment", err.pos_m, err.vel_mps, err.att_rad);
    const Bounds& b = rates ? rate : increment;
    const char* input = rates ? " (rate input)" : " (increment input)";
    EXPECT_LT(err.pos_m, b.pos_m) << name << input;
    EXPECT_LT(err.vel_mps, b.vel_mps) << name << input;
    EXPECT_LT(err.att_rad, b.att_rad) << name << input;
  }
}

}  // namespace

// Measured (increment; rate input): position 3.68e-8; 3.68e-8 m, velocity 1.77e-10; 1.76e-10 m/s,
// attitude 5.78e-15; 5.78e-15 rad.
TEST(Strapdown, Stationary) {
  check("stationary", sim::stationary(0.3), {4e-7, 2e-9, 6e-14}, {4e-7, 2e-9, 6e-14});
}
// Measured: position 5.81e-8; 5.81e-8 m, velocity 1.90e-10; 1.90e-10 m/s, attitude 5.80e-15;
// 5.80e-15 rad.
TEST(Strapdown, ConstantVelocityAlongMeridian) {
  check("meridian", sim::constant_velocity(20.0, 0.0), {6e-7, 2e-9, 6e-14}, {6e-7, 2e-9, 6e-14});
}
// Measured: position 4.18e-8; 4.18e-8 m, velocity 2.00e-10; 2.01e-10 m/s, attitude 6.56e-15;
// 6.56e-15 rad.
TEST(Strapdown, ConstantVelocityAlongParallel) {
  check("parallel", sim::constant_velocity(20.0, M_PI / 2), {5e-7, 2e-9, 7e-14},
        {5e-7, 2e-9, 7e-14});
}
// Measured: position 1.28e-6; 3.75e-4 m, velocity 3.57e-9; 1.84e-6 m/s, attitude 3.00e-13;
// 6.01e-10 rad. Rate input errs more where the body turns: its increments come from the trapezoidal
// rule over rate samples (ins::IncrementBuilder), the increment input's are exact.
TEST(Strapdown, ConstantRateTurn) {
  check("turn", sim::constant_turn(10.0, 3.0 * units::kDegToRad), {1.3e-5, 4e-8, 3e-12},
        {4e-3, 2e-5, 6e-9});
}
// Measured: position 7.86e-8; 7.86e-8 m, velocity 4.05e-10; 4.07e-10 m/s, attitude 2.79e-12;
// 2.79e-12 rad.
TEST(Strapdown, Climbing) {
  check("climb", sim::climb(15.0, 1.0, 0.7), {8e-7, 4e-9, 3e-11}, {8e-7, 4e-9, 3e-11});
}
// Measured: position 5.35e-6; 6.19e-3 m, velocity 3.90e-8; 2.10e-5 m/s, attitude 1.01e-11;
// 4.07e-9 rad.
TEST(Strapdown, Weaving) {
  check("weaving", sim::weaving(12.0), {5e-5, 4e-7, 1e-10}, {6e-2, 2e-4, 4e-8});
}
