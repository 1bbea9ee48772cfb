// The simulator: motion profiles, exact truth and IMU output, and the mechanization run back to
// truth.
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "common/units.hpp"
#include "geodesy/wgs84.hpp"
#include "ins/increments.hpp"
#include "ins/strapdown.hpp"
#include "sim/motion_profile.hpp"
#include "sim/scenarios.hpp"

using namespace dkf;

namespace {

struct Errors {
  double pos_m, vel_mps, att_rad;
};

Errors mechanize_back(const sim::TruthRun& tr, bool use_rates) {
  ins::Strapdown ins(tr.truth.front());
  ins::IncrementBuilder builder;
  if (!use_rates)
    builder.push({0.0, ImuSample::Kind::kIncrement, Vector3d::Zero(), Vector3d::Zero()});
  for (const ImuSample& s : use_rates ? tr.rates : tr.increments) {
    if (auto inc = builder.push(s)) ins.propagate(*inc);
  }
  const NavState& e = ins.state();
  const NavState& t = tr.truth.back();
  const Vector3d dp =
      geodesy::ned_offset_exact(t.lat_rad, t.lon_rad, t.h_m, e.lat_rad, e.lon_rad, e.h_m);
  return {dp.norm(), (e.v_n - t.v_n).norm(), rotvec_from_quat(e.q_bn * t.q_bn.conjugate()).norm()};
}

}  // namespace

TEST(MotionProfile, KinematicsAreContinuousAndConsistent) {
  const sim::Trajectory traj(sim::city_drive());
  ASSERT_GT(traj.duration_s(), 600.0);
  // a_n and the Euler rates are the derivatives of v_n and rpy (central differences), and nothing
  // jumps.
  const double h = 1e-4;
  double worst_a = 0.0, worst_r = 0.0;
  for (double t = h; t < traj.duration_s() - h; t += 0.0537) {
    const sim::Kinematics k = traj(t), kp = traj(t + h), km = traj(t - h);
    worst_a = std::max(worst_a, ((kp.v_n - km.v_n) / (2 * h) - k.a_n).norm());
    Vector3d drpy = kp.rpy - km.rpy;
    drpy.z() = wrap_pi(drpy.z());
    worst_r = std::max(worst_r, (drpy / (2 * h) - k.rpy_rate).norm());
  }
  EXPECT_LT(worst_a, 1e-5);
  EXPECT_LT(worst_r, 1e-5);
  // C1 at every segment boundary: left and right limits of acceleration and Euler rates agree, and
  // the blends start and end flat (zero yaw rate between segments).
  for (std::size_t i = 1; i < sim::city_drive().segments.size(); ++i) {
    const double t0 = traj.segment_start_s(i), eps = 1e-9;
    const sim::Kinematics l = traj(t0 - eps), r = traj(t0 + eps);
    EXPECT_LT((l.a_n - r.a_n).norm() + (l.rpy_rate - r.rpy_rate).norm(), 1e-6)
        << "segment " << i + 1;
    EXPECT_LT(traj(t0).rpy_rate.norm(), 1e-9) << "segment " << i + 1;
    // C2: the jerk (and the Euler accelerations) also agree, one-sided differences over 1e-5 s.
    const double h2 = 1e-5;
    const Vector3d jerk_l = (traj(t0 - eps).a_n - traj(t0 - eps - h2).a_n) / h2;
    const Vector3d jerk_r = (traj(t0 + eps + h2).a_n - traj(t0 + eps).a_n) / h2;
    EXPECT_LT((jerk_l - jerk_r).norm(), 1e-2) << "segment " << i + 1;
  }
}

TEST(MotionProfile, SegmentsDoWhatTheySay) {
  using T = sim::Segment::Type;
  sim::MotionProfile p;
  p.start.yaw_rad = 0.0;
  sim::Segment a;
  a.type = T::kAccelerate;
  a.target_speed_mps = 10.0;
  a.accel_mps2 = 2.0;
  sim::Segment turn;
  turn.type = T::kTurn;
  turn.angle_rad = -M_PI / 2;
  turn.radius_m = 20.0;
  sim::Segment climb;
  climb.type = T::kClimb;
  climb.height_m = 5.0;
  climb.duration_s = 20.0;
  sim::Segment stop;
  stop.type = T::kStop;
  stop.duration_s = 5.0;
  stop.dwell_s = 3.0;
  p.segments = {a, turn, climb, stop};
  const sim::Trajectory traj(p);
  EXPECT_NEAR(traj.segment_start_s(1), 5.0, 1e-12);  // 10 m/s at a mean 2 m/s^2
  const sim::Kinematics mid_turn = traj(traj.segment_start_s(1) + 3.0);
  EXPECT_NEAR(mid_turn.rpy_rate.z(), -10.0 / 20.0, 1e-12);  // v / R, to the left
  const sim::Kinematics after_turn = traj(traj.segment_start_s(2));
  EXPECT_NEAR(after_turn.rpy.z(), -M_PI / 2, 1e-12);
  EXPECT_NEAR(traj.duration_s(), traj.segment_start_s(3) + 8.0, 1e-12);
  const sim::Kinematics end = traj(traj.duration_s());
  EXPECT_EQ(end.v_n.norm(), 0.0);
  // The climb gains its height: integrate -v_d.
  double dh = 0.0;
  for (double t = traj.segment_start_s(2); t < traj.segment_start_s(3); t += 1e-3)
    dh += -traj(t + 5e-4).v_n.z() * 1e-3;
  EXPECT_NEAR(dh, 5.0, 1e-6);
}

TEST(MotionProfile, RejectsSegmentsThatCannotBeDriven) {
  sim::MotionProfile p;
  sim::Segment turn;
  turn.type = sim::Segment::Type::kTurn;
  turn.angle_rad = 1.0;
  turn.yaw_rate_radps = 0.1;
  p.segments = {turn};
  try {
    sim::Trajectory t(p);
    FAIL() << "a turn at standstill was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("segment 1 (turn)"), std::string::npos) << e.what();
  }
}

// The requirement: error-free simulated IMU data integrate back to the truth, < 1 cm after
// 10 min at 100 Hz, here on the city drive (stops, 90-degree corners at 5-7 m/s, a roundabout,
// climbs).
//
// With the second-order rotation term dtheta x (dtheta x dv) / 6 in the velocity update
// (src/ins/strapdown.cpp) the increment input comes back to micrometres; the rate input is limited
// by the trapezoidal integration of sampled rates (O(dt^2)), so it gets the 1 cm.
TEST(Simulator, MechanizationReturnsToTruthOnCityDrive) {
  for (double rate_hz : {100.0, 400.0}) {
    const sim::TruthRun tr = sim::generate_profile_truth(sim::city_drive(), rate_hz, 600.0);
    ASSERT_NEAR(tr.truth.back().t_s, 600.0, 1e-9);
    for (bool rates : {false, true}) {
      const Errors e = mechanize_back(tr, rates);
      std::printf(
          "[city, %.0f Hz, %s input] after 600 s: position %.3e m, velocity %.3e m/s, attitude "
          "%.3e rad\n",
          rate_hz, rates ? "rate" : "increment", e.pos_m, e.vel_mps, e.att_rad);
      EXPECT_LT(e.pos_m, 0.01);
      if (!rates) {
        EXPECT_LT(e.pos_m, 1e-3);
      }
      EXPECT_LT(e.vel_mps, 1e-4);
      EXPECT_LT(e.att_rad, 1e-6);
    }
  }
}
