#pragma once
// The KITTI odometry benchmark's relative error (t_rel, r_rel): the devkit's evaluate_odometry
// (Geiger et al., "Are we ready for autonomous driving? The KITTI vision benchmark suite", CVPR
// 2012; devkit_odometry, calcSequenceErrors). For every first frame f in steps of frame_step and
// every length L, the last frame l is the first whose path length along the reference from f is
// greater than L (segments that no frame reaches are skipped); with 4x4 poses P (estimate) and G
// (reference) in one frame,
//   E = inv(inv(P_f) P_l) * (inv(G_f) G_l),   t_err = |trans(E)| / L,   r_err = angle(rot(E)) / L,
// and t_rel, r_rel are the means over all (f, L). Pure computation: no files.
#include <cstddef>
#include <vector>

#include "common/nav_state.hpp"

namespace dkf::eval {

/// A body pose in a local level frame l (NED axes of the tangent plane at one origin).
struct Pose {
  Matrix3d R_bl = Matrix3d::Identity();  ///< body (FRD) -> l
  Vector3d p_l_m = Vector3d::Zero();     ///< body origin in l, m from the origin
};

/// One state's pose in the NED tangent plane at `origin` (as poses_in_local_level).
Pose pose_in_local_level(const NavState& state, const NavState& origin);

/// Poses of `states` in the NED tangent plane at `origin` (its lat, lon, h). Exact: positions go
/// through ECEF, and the attitude is turned from each state's own NED axes to the origin's
/// (R_bl = C_ne(origin)^T C_ne(state) C_bn), so relative poses are those of the rigid ECEF motion.
std::vector<Pose> poses_in_local_level(const std::vector<NavState>& states, const NavState& origin);

/// The reference's frames at `rate_hz` (the devkit counts frames at 10 Hz): a reference at that
/// rate or slower is kept whole; a faster one (KITTI's 100 Hz OXTS stream) is decimated to the
/// epoch nearest each time t0 + k / rate_hz (t0: its first epoch), skipping grid times with no
/// epoch within half a frame interval.
std::vector<NavState> reference_frames(const std::vector<NavState>& reference, double rate_hz);

/// The reference's frames (as reference_frames gives them) numbered first..last inclusive, frame k
/// being the one at t0 + k / rate_hz (t0: the reference's first epoch); grid times with no epoch
/// are skipped as there. A KITTI odometry sequence is such a range of its raw drive's 10 Hz frames.
/// Throws std::invalid_argument when first > last, the rate is not positive or no frame is in the
/// range.
std::vector<NavState> reference_frame_range(const std::vector<NavState>& reference, double rate_hz,
                                            std::size_t first, std::size_t last);

/// The estimate at given frame times, interpolated linearly in time between its two neighbouring
/// epochs (latitude, longitude, height; slerp for attitude), as eval::ReferenceTrack does.
struct MatchedFrames {
  std::vector<NavState> estimate;
  std::vector<NavState> reference;
  /// Reference frames left out: outside the estimate's span or across a hole in it longer than
  /// 0.25 s (or 1.5 times its median interval).
  std::size_t unmatched = 0;
};
MatchedFrames match_frames(const std::vector<NavState>& estimate,
                           const std::vector<NavState>& reference_frames);

struct OdometryOptions {
  std::size_t frame_step = 10;  ///< first frames every frame_step frames (1 s at 10 Hz)
  std::vector<double> lengths_m = {100, 200, 300, 400, 500, 600, 700, 800};
};

struct LengthError {
  double length_m = 0.0;
  std::size_t segments = 0;
  double t_rel_pct = 0.0;           ///< mean t_err over this length's segments, %; NaN: none
  double r_rel_deg_per_100m = 0.0;  ///< mean r_err, deg per 100 m; NaN: none
};

struct OdometryResult {
  std::size_t frames = 0;
  double path_length_m = 0.0;  ///< along the reference
  std::size_t segments = 0;    ///< (f, L) pairs evaluated; 0: the track is shorter than every L
  double t_rel_pct =
      0.0;  ///< mean over all segments (all lengths pooled, as the devkit); NaN: none
  double r_rel_deg_per_100m = 0.0;
  std::vector<LengthError> per_length;  ///< in the order of OdometryOptions::lengths_m
};

/// The devkit's metric over frame-matched poses (estimate[i] and reference[i] at one time). Throws
/// std::invalid_argument when the sizes differ, frame_step is 0 or a length is not positive.
OdometryResult relative_pose_error(const std::vector<Pose>& estimate,
                                   const std::vector<Pose>& reference,
                                   const OdometryOptions& options = {});

/// The whole chain for NavState tracks: reference frames at rate_hz, the estimate matched to them,
/// both as poses in the tangent plane at the first reference frame, the metric.
struct OdometryEvaluation {
  OdometryResult result;
  std::size_t reference_frames = 0;
  std::size_t unmatched_frames = 0;
};
OdometryEvaluation evaluate_odometry(const std::vector<NavState>& estimate,
                                     const std::vector<NavState>& reference, double rate_hz = 10.0,
                                     const OdometryOptions& options = {});

}  // namespace dkf::eval
