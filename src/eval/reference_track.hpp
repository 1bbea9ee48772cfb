#pragma once
// The reference solution as a function of time (linear interpolation between records, slerp for
// attitude).
#include <optional>
#include <vector>

#include "common/nav_state.hpp"

namespace dkf::eval {

/// The state at t between two reference states a (before) and b (after): positions and velocity
/// linear, attitude by slerp. Shared by ReferenceTrack and the streaming ReferenceWindow.
NavState interpolate_reference(const NavState& a, const NavState& b, double t);

class ReferenceTrack {
 public:
  explicit ReferenceTrack(std::vector<NavState> states);
  /// The reference at t, or nothing outside its span or across a hole longer than max_hole_s
  /// (<= 0: 0.25 s, or 1.5 times the reference's median interval if that is longer).
  std::optional<NavState> at(double t_s, double max_hole_s = 0.0) const;
  bool empty() const { return s_.empty(); }
  const std::vector<NavState>& states() const { return s_; }

 private:
  std::vector<NavState> s_;
  double default_hole_s_ = 0.25;
};

/// Position error of est against ref in ref's NED frame (m).
Eigen::Vector3d position_error_ned(const NavState& est, const NavState& ref);
/// Attitude error (rotation vector of C_est C_ref^T, rad) and velocity error (m/s).
Eigen::Vector3d attitude_error(const NavState& est, const NavState& ref);

}  // namespace dkf::eval
