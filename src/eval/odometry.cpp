#include "eval/odometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/units.hpp"
#include "eval/reference_track.hpp"
#include "geodesy/wgs84.hpp"

namespace dkf::eval {

namespace {

double median_interval_s(const std::vector<NavState>& s) {
  std::vector<double> dt;
  for (std::size_t i = 1; i < s.size(); ++i) dt.push_back(s[i].t_s - s[i - 1].t_s);
  if (dt.empty()) return 0.0;
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  return dt[dt.size() / 2];
}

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

std::vector<Pose> poses_in_local_level(const std::vector<NavState>& states,
                                       const NavState& origin) {
  const Matrix3d C_el = geodesy::C_ne(origin.lat_rad, origin.lon_rad).transpose();
  std::vector<Pose> out;
  out.reserve(states.size());
  for (const auto& s : states) {
    Pose p;
    p.p_l_m = geodesy::ned_offset_exact(origin.lat_rad, origin.lon_rad, origin.h_m, s.lat_rad,
                                        s.lon_rad, s.h_m);
    p.R_bl = C_el * geodesy::C_ne(s.lat_rad, s.lon_rad) * s.C_bn();
    out.push_back(p);
  }
  return out;
}

std::vector<NavState> reference_frames(const std::vector<NavState>& reference, double rate_hz) {
  if (!(rate_hz > 0.0)) throw std::invalid_argument("reference_frames: rate_hz must be positive");
  const double frame_s = 1.0 / rate_hz;
  // 0.9: a 10 Hz stream whose intervals jitter a little below 0.1 s is still taken whole.
  if (reference.size() < 2 || median_interval_s(reference) >= 0.9 * frame_s) return reference;
  std::vector<NavState> out;
  const double t0 = reference.front().t_s;
  const double t_end = reference.back().t_s;
  auto it = reference.begin();
  for (std::size_t k = 0;; ++k) {
    const double t = t0 + static_cast<double>(k) * frame_s;
    if (t > t_end + 0.5 * frame_s) break;
    it = std::lower_bound(it, reference.end(), t,
                          [](const NavState& a, double v) { return a.t_s < v; });
    auto best = reference.end();
    if (it != reference.end()) best = it;
    if (it != reference.begin() && (best == reference.end() || t - (it - 1)->t_s < best->t_s - t))
      best = it - 1;
    if (best != reference.end() && std::abs(best->t_s - t) < 0.5 * frame_s) out.push_back(*best);
  }
  return out;
}

MatchedFrames match_frames(const std::vector<NavState>& estimate,
                           const std::vector<NavState>& reference_frames) {
  MatchedFrames m;
  const ReferenceTrack track(estimate);
  for (const auto& r : reference_frames) {
    const auto e = track.at(r.t_s);
    if (!e) {
      ++m.unmatched;
      continue;
    }
    m.estimate.push_back(*e);
    m.reference.push_back(r);
  }
  return m;
}

OdometryResult relative_pose_error(const std::vector<Pose>& estimate,
                                   const std::vector<Pose>& reference,
                                   const OdometryOptions& options) {
  if (estimate.size() != reference.size())
    throw std::invalid_argument("relative_pose_error: estimate and reference differ in size");
  if (options.frame_step == 0)
    throw std::invalid_argument("relative_pose_error: frame_step must be at least 1");
  for (double L : options.lengths_m)
    if (!(L > 0.0)) throw std::invalid_argument("relative_pose_error: lengths must be positive");

  OdometryResult res;
  res.frames = reference.size();
  // Path length along the reference (devkit trajectoryDistances).
  std::vector<double> dist(reference.size(), 0.0);
  for (std::size_t i = 1; i < reference.size(); ++i)
    dist[i] = dist[i - 1] + (reference[i].p_l_m - reference[i - 1].p_l_m).norm();
  res.path_length_m = dist.empty() ? 0.0 : dist.back();

  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> t_sum(options.lengths_m.size(), 0.0), r_sum(options.lengths_m.size(), 0.0);
  std::vector<std::size_t> n(options.lengths_m.size(), 0);
  double t_all = 0.0, r_all = 0.0;
  for (std::size_t f = 0; f < reference.size(); f += options.frame_step) {
    for (std::size_t k = 0; k < options.lengths_m.size(); ++k) {
      const double L = options.lengths_m[k];
      // devkit lastFrameFromSegmentLength: the first frame strictly beyond dist[f] + L.
      const auto it =
          std::upper_bound(dist.begin() + static_cast<std::ptrdiff_t>(f), dist.end(), dist[f] + L);
      if (it == dist.end()) continue;  // the devkit skips a length no frame reaches
      const std::size_t l = static_cast<std::size_t>(it - dist.begin());
      const Pose dP = relative(estimate[f], estimate[l]);
      const Pose dG = relative(reference[f], reference[l]);
      const Pose E = relative(dP, dG);  // inv(dP) * dG
      const double t_err = E.p_l_m.norm() / L;
      const double r_err = rotation_angle_rad(E.R_bl) / L;
      t_sum[k] += t_err;
      r_sum[k] += r_err;
      ++n[k];
      t_all += t_err;
      r_all += r_err;
      ++res.segments;
    }
  }
  constexpr double kPerHundredMetres = units::kRadToDeg * 100.0;
  res.t_rel_pct = res.segments ? 100.0 * t_all / static_cast<double>(res.segments) : nan;
  res.r_rel_deg_per_100m =
      res.segments ? kPerHundredMetres * r_all / static_cast<double>(res.segments) : nan;
  for (std::size_t k = 0; k < options.lengths_m.size(); ++k) {
    LengthError e;
    e.length_m = options.lengths_m[k];
    e.segments = n[k];
    const double c = static_cast<double>(n[k]);
    e.t_rel_pct = n[k] ? 100.0 * t_sum[k] / c : nan;
    e.r_rel_deg_per_100m = n[k] ? kPerHundredMetres * r_sum[k] / c : nan;
    res.per_length.push_back(e);
  }
  return res;
}

OdometryEvaluation evaluate_odometry(const std::vector<NavState>& estimate,
                                     const std::vector<NavState>& reference, double rate_hz,
                                     const OdometryOptions& options) {
  OdometryEvaluation ev;
  const std::vector<NavState> frames = reference_frames(reference, rate_hz);
  ev.reference_frames = frames.size();
  const MatchedFrames m = match_frames(estimate, frames);
  ev.unmatched_frames = m.unmatched;
  if (m.reference.empty()) {
    ev.result = relative_pose_error({}, {}, options);
    return ev;
  }
  const NavState& origin = m.reference.front();
  ev.result = relative_pose_error(poses_in_local_level(m.estimate, origin),
                                  poses_in_local_level(m.reference, origin), options);
  return ev;
}

}  // namespace dkf::eval
