// The KITTI odometry relative error (eval/odometry.hpp) on synthetic tracks whose t_rel and r_rel
// are known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "common/units.hpp"
#include "eval/odometry.hpp"
#include "geodesy/wgs84.hpp"

namespace dkf::eval {
namespace {

using units::kDegToRad;
using units::kRadToDeg;

// The devkit's last frame is the first *strictly* beyond L, so a frame spacing that divides L
// would add a whole spacing to every segment. This spacing puts a frame 1e-7 L beyond every
// multiple of 100 m (100 / s = 100 - 1e-5): each segment is L (1 + 1e-7) long.
constexpr double kSpacing_m = 100.0 / (100.0 - 1e-5);

// A straight, climbing track along a fixed direction with a fixed, rolled and pitched attitude.
std::vector<Pose> straight_track(std::size_t frames) {
  const Vector3d dir = Vector3d(0.8, 0.55, -0.1).normalized();
  const Matrix3d R = dcm_from_euler(Vector3d(3.0, -5.7, 34.5) * kDegToRad);
  std::vector<Pose> out(frames);
  for (std::size_t i = 0; i < frames; ++i) {
    out[i].R_bl = R;
    out[i].p_l_m = Vector3d(10.0, -4.0, 2.0) + static_cast<double>(i) * kSpacing_m * dir;
  }
  return out;
}

// Segments the devkit evaluates on a straight track of `frames` frames with first frames every
// `step`: length k * 100 m spans k * 100 frames.
std::size_t expected_segments(std::size_t frames, std::size_t step, std::size_t lengths) {
  std::size_t n = 0;
  for (std::size_t k = 1; k <= lengths; ++k)
    for (std::size_t f = 0; f + k * 100 < frames; f += step) ++n;
  return n;
}

TEST(Odometry, OnePercentScaleErrorGivesOnePercent) {
  const auto ref = straight_track(1200);
  auto est = ref;
  for (auto& p : est) p.p_l_m = ref.front().p_l_m + 1.01 * (p.p_l_m - ref.front().p_l_m);
  const OdometryResult r = relative_pose_error(est, ref);
  EXPECT_EQ(r.frames, 1200u);
  EXPECT_EQ(r.segments, expected_segments(1200, 10, 8));
  EXPECT_NEAR(r.t_rel_pct, 1.0, 1e-6);
  EXPECT_NEAR(r.r_rel_deg_per_100m, 0.0, 1e-9);
  EXPECT_NEAR(r.path_length_m, 1199 * kSpacing_m, 1e-6);
  ASSERT_EQ(r.per_length.size(), 8u);
  for (const auto& l : r.per_length) {
    EXPECT_GT(l.segments, 0u) << l.length_m;
    EXPECT_NEAR(l.t_rel_pct, 1.0, 1e-6) << l.length_m;
  }
  // 800 m segments start only in the first 400 frames: f = 0, 10, ..., 390.
  EXPECT_EQ(r.per_length.back().segments, 40u);
}

// A curved 3D track: heading turns, the road climbs and rolls.
std::vector<NavState> curvy_states(std::size_t frames) {
  std::vector<NavState> out;
  double lat = 49.01 * kDegToRad, lon = 8.43 * kDegToRad, h = 115.0, yaw = 0.3;
  for (std::size_t i = 0; i < frames; ++i) {
    const double t = 0.1 * static_cast<double>(i);
    NavState s;
    s.t_s = t;
    s.lat_rad = lat;
    s.lon_rad = lon;
    s.h_m = h;
    s.q_bn = Quaterniond(dcm_from_euler(Vector3d(0.02 * std::sin(0.1 * t), 0.03, yaw)));
    out.push_back(s);
    const double v = 12.0, dt = 0.1;
    const auto R = geodesy::radii(lat);
    lat += v * dt * std::cos(yaw) / (R.R_M_m + h);
    lon += v * dt * std::sin(yaw) / ((R.R_N_m + h) * std::cos(lat));
    h += 0.3 * dt;
    yaw += 0.05 * std::sin(0.05 * t) * dt;
  }
  return out;
}

TEST(Odometry, IdenticalTracksGiveZero) {
  const auto states = curvy_states(4000);
  const OdometryEvaluation ev = evaluate_odometry(states, states);
  EXPECT_EQ(ev.reference_frames, 4000u);
  EXPECT_EQ(ev.unmatched_frames, 0u);
  EXPECT_GT(ev.result.segments, 2000u);
  EXPECT_NEAR(ev.result.path_length_m, 3999 * std::hypot(1.2, 0.03), 0.1);  // 12 m/s, 0.3 m/s up
  EXPECT_NEAR(ev.result.t_rel_pct, 0.0, 1e-9);
  EXPECT_NEAR(ev.result.r_rel_deg_per_100m, 0.0, 1e-9);
}

TEST(Odometry, TheWholeTrackTurnedOrMovedGivesZero) {
  // The metric compares relative poses only: a rigid rotation of the estimate (a constant heading
  // offset of position and attitude together, about any point) costs nothing.
  const auto states = curvy_states(3000);
  const auto ref = poses_in_local_level(states, states.front());
  auto est = ref;
  const Matrix3d Rz = Eigen::AngleAxisd(0.7, Vector3d::UnitZ()).toRotationMatrix();
  for (auto& p : est) {
    p.R_bl = Rz * p.R_bl;
    p.p_l_m = Rz * p.p_l_m + Vector3d(300.0, -20.0, 5.0);
  }
  const OdometryResult r = relative_pose_error(est, ref);
  EXPECT_GT(r.segments, 1000u);
  EXPECT_NEAR(r.t_rel_pct, 0.0, 1e-9);
  EXPECT_NEAR(r.r_rel_deg_per_100m, 0.0, 1e-9);
}

TEST(Odometry, ConstantHeadingRateGivesThatRate) {
  // The estimate drives on a circle of curvature kappa where the reference drives straight, at the
  // same frame spacing: its heading turns by kappa per metre, so every segment's rotation error is
  // kappa L (1 + 1e-7): r_rel = kappa.
  const double kappa = 1e-3;  // rad/m
  const std::size_t n = 1000;
  std::vector<Pose> ref(n), est(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) * kSpacing_m;
    ref[i].p_l_m = Vector3d(s, 0.0, 0.0);
    est[i].p_l_m = Vector3d(std::sin(kappa * s), 1.0 - std::cos(kappa * s), 0.0) / kappa;
    est[i].R_bl = Eigen::AngleAxisd(kappa * s, Vector3d::UnitZ()).toRotationMatrix();
  }
  const OdometryResult r = relative_pose_error(est, ref);
  const double expected = kappa * kRadToDeg * 100.0;  // 5.7296 deg/100 m
  EXPECT_NEAR(r.r_rel_deg_per_100m, expected, 1e-6 * expected);
  for (const auto& l : r.per_length) {
    if (l.segments) {
      EXPECT_NEAR(l.r_rel_deg_per_100m, expected, 1e-6 * expected) << l.length_m;
    }
  }
  EXPECT_GT(r.t_rel_pct, 1.0);  // the chord is off too
}

TEST(Odometry, AttitudeOnlyHeadingOffsetOnAStraightTrack) {
  // Positions right, body yawed by psi: the relative rotation is unchanged on a straight track
  // (r_rel 0), but the estimate's displacement, expressed in its own body axes, is turned by psi
  // about body z: |E translation| = 2 sin(psi / 2) |u_xy| L, u the track direction in body axes.
  const double psi = 2.0 * kDegToRad;
  const auto ref = straight_track(900);
  const Vector3d u = ref.front().R_bl.transpose() * (ref[1].p_l_m - ref[0].p_l_m).normalized();
  auto est = ref;
  const Matrix3d Rz = Eigen::AngleAxisd(psi, Vector3d::UnitZ()).toRotationMatrix();
  for (auto& p : est) p.R_bl = p.R_bl * Rz;
  const OdometryResult r = relative_pose_error(est, ref);
  EXPECT_NEAR(r.t_rel_pct, 200.0 * std::sin(psi / 2.0) * u.head<2>().norm(), 1e-6);
  EXPECT_NEAR(r.r_rel_deg_per_100m, 0.0, 1e-9);
}

TEST(Odometry, TooShortTrackHasNoSegments) {
  const auto ref = straight_track(100);  // 99 spacings: 99.00001 m, below the shortest 100 m
  const OdometryResult r = relative_pose_error(ref, ref);
  EXPECT_EQ(r.segments, 0u);
  EXPECT_TRUE(std::isnan(r.t_rel_pct));
  EXPECT_TRUE(std::isnan(r.r_rel_deg_per_100m));
  ASSERT_EQ(r.per_length.size(), 8u);
  EXPECT_EQ(r.per_length.front().segments, 0u);
  // One frame more reaches 100 m at f = 0 only.
  EXPECT_EQ(relative_pose_error(straight_track(101), straight_track(101)).segments, 1u);
  EXPECT_EQ(evaluate_odometry({}, curvy_states(50)).result.segments, 0u);
}

TEST(Odometry, RejectsMismatchedInput) {
  const auto a = straight_track(10), b = straight_track(11);
  EXPECT_THROW(relative_pose_error(a, b), std::invalid_argument);
  OdometryOptions o;
  o.frame_step = 0;
  EXPECT_THROW(relative_pose_error(a, a, o), std::invalid_argument);
  o.frame_step = 10;
  o.lengths_m = {100.0, -1.0};
  EXPECT_THROW(relative_pose_error(a, a, o), std::invalid_argument);
}

TEST(Odometry, LocalLevelPosesKeepTheEcefRelativePose) {
  // Two states 5 km apart, the tangent plane's origin elsewhere: the relative pose in that plane is
  // the one computed in ECEF axes (C_be = C_ne C_bn).
  NavState a, b, origin;
  a.lat_rad = 49.0 * kDegToRad;
  a.lon_rad = 8.4 * kDegToRad;
  a.h_m = 110.0;
  a.q_bn = Quaterniond(dcm_from_euler(Vector3d(0.05, -0.02, 1.1)));
  b.lat_rad = 49.03 * kDegToRad;
  b.lon_rad = 8.45 * kDegToRad;
  b.h_m = 160.0;
  b.q_bn = Quaterniond(dcm_from_euler(Vector3d(-0.03, 0.04, -2.5)));
  origin.lat_rad = 48.98 * kDegToRad;
  origin.lon_rad = 8.38 * kDegToRad;
  origin.h_m = 90.0;
  const auto p = poses_in_local_level({a, b}, origin);
  const Matrix3d Ca = geodesy::C_ne(a.lat_rad, a.lon_rad) * a.C_bn();
  const Matrix3d Cb = geodesy::C_ne(b.lat_rad, b.lon_rad) * b.C_bn();
  const Vector3d d_e = geodesy::geodetic_to_ecef(b.lat_rad, b.lon_rad, b.h_m) -
                       geodesy::geodetic_to_ecef(a.lat_rad, a.lon_rad, a.h_m);
  EXPECT_LT((p[0].R_bl.transpose() * p[1].R_bl - Ca.transpose() * Cb).norm(), 1e-12);
  EXPECT_LT((p[0].R_bl.transpose() * (p[1].p_l_m - p[0].p_l_m) - Ca.transpose() * d_e).norm(),
            1e-6);
}

TEST(Odometry, ReferenceFramesDecimateAFastReference) {
  std::vector<NavState> ref100;
  for (int i = 0; i <= 1000; ++i) {
    NavState s;
    s.t_s = 5.0 + 0.01 * i + (i % 3 == 0 ? 0.001 : 0.0);  // jittered tags
    ref100.push_back(s);
  }
  const auto f = reference_frames(ref100, 10.0);
  ASSERT_EQ(f.size(), 101u);
  for (std::size_t k = 0; k < f.size(); ++k)
    EXPECT_NEAR(f[k].t_s, 5.0 + 0.1 * static_cast<double>(k), 0.0011) << k;
  // A 10 Hz reference is kept whole.
  std::vector<NavState> ref10(ref100.begin(), ref100.begin() + 10);
  for (std::size_t i = 0; i < ref10.size(); ++i) ref10[i].t_s = 0.1 * static_cast<double>(i);
  EXPECT_EQ(reference_frames(ref10, 10.0).size(), 10u);
}

TEST(Odometry, AFrameRangeKeepsTheDrivesOwnFrames) {
  std::vector<NavState> ref100;
  for (int i = 0; i <= 1000; ++i) {
    NavState s;
    s.t_s = 5.0 + 0.01 * i + (i % 3 == 0 ? 0.001 : 0.0);
    ref100.push_back(s);
  }
  const auto whole = reference_frames(ref100, 10.0);
  const auto part = reference_frames(reference_frame_range(ref100, 10.0, 20, 60), 10.0);
  ASSERT_EQ(part.size(), 41u);
  for (std::size_t k = 0; k < part.size(); ++k)
    EXPECT_DOUBLE_EQ(part[k].t_s, whole[20 + k].t_s) << k;
  // A hole at the range's start (KITTI's 2011_09_30_drive_0020 stream has one of 1.7 s) leaves the
  // frames after it on the drive's grid.
  std::vector<NavState> holed;
  for (const auto& s : ref100)
    if (s.t_s < 5.0 + 0.01 || s.t_s > 5.0 + 0.25) holed.push_back(s);
  const auto after_hole = reference_frame_range(holed, 10.0, 1, 10);
  ASSERT_EQ(after_hole.size(), 8u);  // frames 3-10
  EXPECT_DOUBLE_EQ(after_hole.front().t_s, whole[3].t_s);
  EXPECT_THROW(reference_frame_range(ref100, 10.0, 61, 60), std::invalid_argument);
  EXPECT_THROW(reference_frame_range(ref100, 10.0, 200, 300), std::invalid_argument);
}

TEST(Odometry, ErrorsOutsideTheFrameRangeDoNotCount) {
  // The estimate drifts (2 % scale) from frame 2000 on; frames 0-1999 see none of it, the whole
  // track does.
  const auto ref = curvy_states(4000);
  auto est = ref;
  for (std::size_t i = 2000; i < est.size(); ++i) {
    est[i].lat_rad = ref[2000].lat_rad + 1.02 * (ref[i].lat_rad - ref[2000].lat_rad);
    est[i].lon_rad = ref[2000].lon_rad + 1.02 * (ref[i].lon_rad - ref[2000].lon_rad);
  }
  const auto in_range = evaluate_odometry(est, reference_frame_range(ref, 10.0, 0, 1999));
  EXPECT_EQ(in_range.reference_frames, 2000u);
  EXPECT_GT(in_range.result.segments, 500u);
  EXPECT_NEAR(in_range.result.t_rel_pct, 0.0, 1e-9);
  EXPECT_GT(evaluate_odometry(est, ref).result.t_rel_pct, 0.3);
}

TEST(Odometry, MatchFramesInterpolatesTheEstimateLinearly) {
  std::vector<NavState> est;
  for (int i = 0; i < 100; ++i) {
    NavState s;
    s.t_s = 0.01 * i;
    s.h_m = 100.0 + 2.0 * s.t_s;
    est.push_back(s);
  }
  std::vector<NavState> frames(3);
  frames[0].t_s = 0.105;  // between two estimate epochs
  frames[1].t_s = 0.5;
  frames[2].t_s = 1.5;  // beyond the estimate
  const MatchedFrames m = match_frames(est, frames);
  ASSERT_EQ(m.estimate.size(), 2u);
  EXPECT_EQ(m.unmatched, 1u);
  EXPECT_NEAR(m.estimate[0].h_m, 100.21, 1e-9);
  EXPECT_NEAR(m.estimate[1].h_m, 101.0, 1e-9);
}

}  // namespace
}  // namespace dkf::eval
