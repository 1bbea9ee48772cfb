#include "eval/odometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/units.hpp"
#include "eval/odometry_stream.hpp"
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

}  // namespace

Pose pose_in_local_level(const NavState& s, const NavState& origin) {
  const Matrix3d C_el = geodesy::C_ne(origin.lat_rad, origin.lon_rad).transpose();
  Pose p;
  p.p_l_m = geodesy::ned_offset_exact(origin.lat_rad, origin.lon_rad, origin.h_m, s.lat_rad,
                                      s.lon_rad, s.h_m);
  p.R_bl = C_el * geodesy::C_ne(s.lat_rad, s.lon_rad) * s.C_bn();
  return p;
}

std::vector<Pose> poses_in_local_level(const std::vector<NavState>& states,
                                       const NavState& origin) {
  std::vector<Pose> out;
  out.reserve(states.size());
  for (const auto& s : states) out.push_back(pose_in_local_level(s, origin));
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

std::vector<NavState> reference_frame_range(const std::vector<NavState>& reference, double rate_hz,
                                            std::size_t first, std::size_t last) {
  if (first > last) throw std::invalid_argument("reference_frame_range: first frame after last");
  if (reference.empty()) throw std::invalid_argument("reference_frame_range: empty reference");
  // Frames of the whole reference, so that the range keeps the drive's own frame grid (a frame
  // range is then kept whole by reference_frames, being at the rate already).
  const std::vector<NavState> frames = reference_frames(reference, rate_hz);
  const double t0 = reference.front().t_s;
  std::vector<NavState> out;
  for (const auto& f : frames) {
    const double k = std::round((f.t_s - t0) * rate_hz);
    if (k >= static_cast<double>(first) && k <= static_cast<double>(last)) out.push_back(f);
  }
  if (out.empty())
    throw std::invalid_argument("reference_frame_range: no reference frame in the range");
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
  SegmentErrors seg(options);
  for (std::size_t i = 0; i < reference.size(); ++i) seg.add(estimate[i], reference[i]);
  return seg.finish();
}

OdometryEvaluation evaluate_odometry(const std::vector<NavState>& estimate,
                                     const std::vector<NavState>& reference, double rate_hz,
                                     const OdometryOptions& options) {
  // ReferenceTrack's default hole for the estimate (match_frames interpolates it so).
  const double hole_s = std::max(0.25, 1.5 * median_interval_s(estimate));
  OdometryStream s(median_interval_s(reference), reference.size(), hole_s, rate_hz, options);
  for (const auto& r : reference) s.add_reference(r);
  for (const auto& e : estimate) s.add_estimate(e);
  return s.finish();
}

}  // namespace dkf::eval
