#pragma once
// The KITTI odometry metric (eval/odometry.hpp) on tracks that arrive one state at a time: the
// reference frames decimated, the estimate interpolated at them and every (first frame, length)
// segment scored as soon as the reference path passes its length, so only the first frames whose
// segments are still open are held (those within the longest length, 800 m, of path behind the
// current frame: memory grows with the distance a first frame waits for, not with the drive). The
// sums are taken in the devkit's order (first frame, then length): the numbers are those of the
// whole-track functions, which are loops over these classes.
#include <deque>
#include <optional>

#include "eval/odometry.hpp"

namespace dkf::eval {

/// relative_pose_error, frame by frame.
class SegmentErrors {
 public:
  /// Throws std::invalid_argument when frame_step is 0 or a length is not positive.
  explicit SegmentErrors(const OdometryOptions& options);
  /// The next frame-matched pair of poses.
  void add(const Pose& estimate, const Pose& reference);
  OdometryResult finish();

 private:
  struct FirstFrame {
    Pose est, ref;
    double dist_m = 0.0;
    std::vector<std::optional<std::pair<double, double>>> err;  ///< (t_err, r_err) per length
    std::size_t open = 0;                                       ///< lengths not reached yet
  };
  void close(const FirstFrame& f);
  OdometryOptions opt_;
  std::deque<FirstFrame> open_;
  std::vector<std::size_t> next_;  ///< per length: the first open first frame not yet resolved
  std::size_t n_frames_ = 0;
  double dist_m_ = 0.0;
  Pose last_ref_;
  std::vector<double> t_sum_, r_sum_;
  std::vector<std::size_t> n_;
  double t_all_ = 0.0, r_all_ = 0.0;
  std::size_t segments_ = 0;
};

/// evaluate_odometry, state by state.
class OdometryStream {
 public:
  /// reference_median_dt_s: the reference's median interval (decides the decimation, as
  /// reference_frames); estimate_hole_s: the longest interval of the estimate interpolated across
  /// (ReferenceTrack's default for the estimate: 0.25 s or 1.5 times its median interval).
  OdometryStream(double reference_median_dt_s, std::size_t reference_states, double estimate_hole_s,
                 double rate_hz = 10.0, const OdometryOptions& options = {});
  /// Every reference state, in time order.
  void add_reference(const NavState& s);
  /// Every estimate epoch, in time order.
  void add_estimate(const NavState& s);
  OdometryEvaluation finish();

 private:
  void frame(const NavState& r);
  void match_ready(bool at_end);
  void match(const NavState& r);
  double frame_s_;
  bool decimate_;
  double hole_s_;
  // Decimation (reference_frames): the grid point waiting for the first state at or after it.
  std::optional<double> t0_, last_ref_t_;
  std::size_t k_ = 0;
  std::deque<NavState> ref_;
  // Matching (match_frames): frames waiting for the estimate to pass them, the estimate around.
  std::deque<NavState> frames_;
  std::deque<NavState> est_;
  std::optional<double> est_first_t_;
  std::optional<NavState> origin_;
  Matrix3d C_el_ = Matrix3d::Identity();
  SegmentErrors seg_;
  std::size_t ref_frames_ = 0, unmatched_ = 0;
};

}  // namespace dkf::eval
