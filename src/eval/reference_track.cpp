#include "eval/reference_track.hpp"

#include <algorithm>

#include "geodesy/wgs84.hpp"

namespace dkf::eval {

NavState interpolate_reference(const NavState& a, const NavState& b, double t) {
  const double w = (t - a.t_s) / (b.t_s - a.t_s);
  NavState r;
  r.t_s = t;
  r.lat_rad = a.lat_rad + w * (b.lat_rad - a.lat_rad);
  r.lon_rad = a.lon_rad + w * (b.lon_rad - a.lon_rad);
  r.h_m = a.h_m + w * (b.h_m - a.h_m);
  r.v_n = a.v_n + w * (b.v_n - a.v_n);
  r.q_bn = a.q_bn.slerp(w, b.q_bn);
  return r;
}

ReferenceTrack::ReferenceTrack(std::vector<NavState> states) : s_(std::move(states)) {
  // A slower reference (an RTK track at 4 Hz) is interpolated across its own interval too.
  std::vector<double> dt;
  for (std::size_t i = 1; i < s_.size(); ++i) dt.push_back(s_[i].t_s - s_[i - 1].t_s);
  if (!dt.empty()) {
    std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
    default_hole_s_ = std::max(default_hole_s_, 1.5 * dt[dt.size() / 2]);
  }
}

std::optional<NavState> ReferenceTrack::at(double t, double max_hole_s) const {
  if (s_.empty() || t < s_.front().t_s - 1e-9 || t > s_.back().t_s + 1e-9) return std::nullopt;
  auto it = std::lower_bound(s_.begin(), s_.end(), t,
                             [](const NavState& a, double v) { return a.t_s < v; });
  if (it == s_.end()) return s_.back();
  if (std::abs(it->t_s - t) < 1e-9 || it == s_.begin()) return *it;
  const NavState& b = *it;
  const NavState& a = *(it - 1);
  if (b.t_s - a.t_s > (max_hole_s > 0.0 ? max_hole_s : default_hole_s_)) return std::nullopt;
  return interpolate_reference(a, b, t);
}

Eigen::Vector3d position_error_ned(const NavState& est, const NavState& ref) {
  return geodesy::ned_offset_linear(ref.lat_rad, ref.lon_rad, ref.h_m, est.lat_rad, est.lon_rad,
                                    est.h_m);
}

Eigen::Vector3d attitude_error(const NavState& est, const NavState& ref) {
  return rotvec_from_quat(est.q_bn * ref.q_bn.conjugate());
}

}  // namespace dkf::eval
