#include "eval/odometry_stream.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/units.hpp"

namespace dkf::eval {

namespace {

// Rotation angle of R (rad). The devkit takes acos(clamp((trace - 1) / 2, -1, 1)); atan2 of the
// sine and cosine parts is the same angle without the clamp and keeps its precision near zero,
// where acos loses half the digits (the devkit computes in float).
double rotation_angle_rad(const Matrix3d& R) {
  const Vector3d s(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  return std::atan2(0.5 * s.norm(), 0.5 * (R.trace() - 1.0));
}

// Relative pose inv(A) B of two poses, as (rotation, translation).
Pose relative(const Pose& a, const Pose& b) {
  Pose r;
  r.R_bl = a.R_bl.transpose() * b.R_bl;
  r.p_l_m = a.R_bl.transpose() * (b.p_l_m - a.p_l_m);
  return r;
}

}  // namespace

SegmentErrors::SegmentErrors(const OdometryOptions& options) : opt_(options) {
  if (opt_.frame_step == 0)
    throw std::invalid_argument("relative_pose_error: frame_step must be at least 1");
  for (double L : opt_.lengths_m)
    if (!(L > 0.0)) throw std::invalid_argument("relative_pose_error: lengths must be positive");
  t_sum_.assign(opt_.lengths_m.size(), 0.0);
  r_sum_.assign(opt_.lengths_m.size(), 0.0);
  n_.assign(opt_.lengths_m.size(), 0);
  next_.assign(opt_.lengths_m.size(), 0);
}

void SegmentErrors::add(const Pose& est, const Pose& ref) {
  const std::size_t i = n_frames_++;
  // Path length along the reference (devkit trajectoryDistances).
  if (i > 0) dist_m_ = dist_m_ + (ref.p_l_m - last_ref_.p_l_m).norm();
  last_ref_ = ref;
  // devkit lastFrameFromSegmentLength: a segment ends at the first frame strictly beyond
  // dist[f] + L.
  // For each length the first frames resolve in order (their path lengths do not decrease), so
  // the scan starts at the first open one and stops at the first that the path has not passed.
  for (std::size_t k = 0; k < opt_.lengths_m.size(); ++k) {
    const double L = opt_.lengths_m[k];
    std::size_t j = next_[k];
    for (; j < open_.size() && dist_m_ > open_[j].dist_m + L; ++j) {
      FirstFrame& f = open_[j];
      const Pose dP = relative(f.est, est);
      const Pose dG = relative(f.ref, ref);
      const Pose E = relative(dP, dG);  // inv(dP) * dG
      f.err[k] = std::make_pair(E.p_l_m.norm() / L, rotation_angle_rad(E.R_bl) / L);
      --f.open;
    }
    next_[k] = j;
  }
  // A first frame's segments close in order of their last frames, which do not decrease with the
  // first frame: the sums below run in the devkit's order.
  while (!open_.empty() && open_.front().open == 0) {
    close(open_.front());
    open_.pop_front();
    for (auto& j : next_) --j;  // every length has passed the front one
  }
  if (i % opt_.frame_step == 0 && !opt_.lengths_m.empty()) {
    FirstFrame f;
    f.est = est;
    f.ref = ref;
    f.dist_m = dist_m_;
    f.err.assign(opt_.lengths_m.size(), std::nullopt);
    f.open = opt_.lengths_m.size();
    open_.push_back(std::move(f));
  }
}

void SegmentErrors::close(const FirstFrame& f) {
  for (std::size_t k = 0; k < f.err.size(); ++k) {
    if (!f.err[k]) continue;  // the devkit skips a length no frame reaches
    const auto [t_err, r_err] = *f.err[k];
    t_sum_[k] += t_err;
    r_sum_[k] += r_err;
    ++n_[k];
    t_all_ += t_err;
    r_all_ += r_err;
    ++segments_;
  }
}

OdometryResult SegmentErrors::finish() {
  for (const FirstFrame& f : open_) close(f);
  open_.clear();
  OdometryResult res;
  res.frames = n_frames_;
  res.path_length_m = n_frames_ ? dist_m_ : 0.0;
  res.segments = segments_;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr double kPerHundredMetres = units::kRadToDeg * 100.0;
  res.t_rel_pct = res.segments ? 100.0 * t_all_ / static_cast<double>(res.segments) : nan;
  res.r_rel_deg_per_100m =
      res.segments ? kPerHundredMetres * r_all_ / static_cast<double>(res.segments) : nan;
  for (std::size_t k = 0; k < opt_.lengths_m.size(); ++k) {
    LengthError e;
    e.length_m = opt_.lengths_m[k];
    e.segments = n_[k];
    const double c = static_cast<double>(n_[k]);
    e.t_rel_pct = n_[k] ? 100.0 * t_sum_[k] / c : nan;
    e.r_rel_deg_per_100m = n_[k] ? kPerHundredMetres * r_sum_[k] / c : nan;
    res.per_length.push_back(e);
  }
  return res;
}

OdometryStream::OdometryStream(double reference_median_dt_s, std::size_t reference_states,
                               double estimate_hole_s, double rate_hz,
                               const OdometryOptions& options)
    : frame_s_(rate_hz > 0.0 ? 1.0 / rate_hz : 0.0), hole_s_(estimate_hole_s), seg_(options) {
  if (!(rate_hz > 0.0)) throw std::invalid_argument("reference_frames: rate_hz must be positive");
  // 0.9: a 10 Hz stream whose intervals jitter a little below 0.1 s is still taken whole.
  decimate_ = !(reference_states < 2 || reference_median_dt_s >= 0.9 * frame_s_);
}

// reference_frames: the state nearest each grid time t0 + k / rate_hz, within half a frame.
void OdometryStream::add_reference(const NavState& s) {
  last_ref_t_ = s.t_s;
  if (!decimate_) {
    frame(s);
    return;
  }
  if (!t0_) t0_ = s.t_s;
  ref_.push_back(s);
  for (;;) {
    const double t = *t0_ + static_cast<double>(k_) * frame_s_;
    if (ref_.back().t_s < t) break;  // the first state at or after t is still to come
    while (ref_.size() >= 2 && ref_[1].t_s < t) ref_.pop_front();
    const auto it = std::lower_bound(ref_.begin(), ref_.end(), t,
                                     [](const NavState& a, double v) { return a.t_s < v; });
    auto best = it;
    if (it != ref_.begin() && t - (it - 1)->t_s < best->t_s - t) best = it - 1;
    ++k_;
    if (std::abs(best->t_s - t) < 0.5 * frame_s_) frame(*best);
  }
}

void OdometryStream::frame(const NavState& r) {
  ++ref_frames_;
  frames_.push_back(r);
  match_ready(false);
}

void OdometryStream::add_estimate(const NavState& s) {
  if (!est_first_t_) est_first_t_ = s.t_s;
  est_.push_back(s);
  match_ready(false);
  // Keep the estimate from the last state before the earliest frame still to come.
  std::optional<double> floor;
  if (!frames_.empty())
    floor = frames_.front().t_s;
  else if (decimate_ && !ref_.empty())
    floor = ref_.front().t_s;
  else if (last_ref_t_)
    floor = *last_ref_t_;
  if (floor)
    while (est_.size() >= 2 && est_[1].t_s < *floor) est_.pop_front();
}

void OdometryStream::match_ready(bool at_end) {
  while (!frames_.empty()) {
    const NavState r = frames_.front();
    if (!at_end && (est_.empty() || est_.back().t_s < r.t_s)) return;
    frames_.pop_front();
    match(r);
  }
}

// match_frames: the estimate at the frame's time as ReferenceTrack::at interpolates it.
void OdometryStream::match(const NavState& r) {
  const double t = r.t_s;
  if (est_.empty() || t < *est_first_t_ - 1e-9 || t > est_.back().t_s + 1e-9) {
    ++unmatched_;
    return;
  }
  while (est_.size() >= 2 && est_[1].t_s < t) est_.pop_front();
  auto it = std::lower_bound(est_.begin(), est_.end(), t,
                             [](const NavState& a, double v) { return a.t_s < v; });
  NavState e;
  if (it == est_.end()) {
    e = est_.back();
  } else if (std::abs(it->t_s - t) < 1e-9 || it == est_.begin()) {
    e = *it;
  } else {
    const NavState& b = *it;
    const NavState& a = *(it - 1);
    if (b.t_s - a.t_s > hole_s_) {
      ++unmatched_;
      return;
    }
    const double w = (t - a.t_s) / (b.t_s - a.t_s);
    e.t_s = t;
    e.lat_rad = a.lat_rad + w * (b.lat_rad - a.lat_rad);
    e.lon_rad = a.lon_rad + w * (b.lon_rad - a.lon_rad);
    e.h_m = a.h_m + w * (b.h_m - a.h_m);
    e.v_n = a.v_n + w * (b.v_n - a.v_n);
    e.q_bn = a.q_bn.slerp(w, b.q_bn);
  }
  if (!origin_) origin_ = r;
  seg_.add(pose_in_local_level(e, *origin_), pose_in_local_level(r, *origin_));
}

OdometryEvaluation OdometryStream::finish() {
  if (decimate_ && !ref_.empty()) {
    const double t_end = ref_.back().t_s;
    for (;; ++k_) {
      const double t = *t0_ + static_cast<double>(k_) * frame_s_;
      if (t > t_end + 0.5 * frame_s_) break;
      if (std::abs(ref_.back().t_s - t) < 0.5 * frame_s_) frame(ref_.back());
    }
  }
  match_ready(true);
  OdometryEvaluation ev;
  ev.result = seg_.finish();
  ev.reference_frames = ref_frames_;
  ev.unmatched_frames = unmatched_;
  return ev;
}

}  // namespace dkf::eval
