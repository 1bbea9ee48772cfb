#pragma once
// The INS heading (yaw of the z-y-x Euler angles of C_bn) and its Jacobian with respect to the
// 15-state error (filter/error_state.hpp). With C_bn_hat = (I - [dtheta x]) C_bn and
// yaw = atan2(C10, C00), a first-order expansion gives
//   d yaw = -dtheta_D + C20 (C00 dtheta_N + C10 dtheta_E) / (C00^2 + C10^2),
// which is -dtheta_D for a level vehicle. Used by the evaluation's heading oracle
// (eval/reference_motion.hpp), not by any shipped configuration.
#include <Eigen/Core>

#include "common/nav_state.hpp"
#include "filter/error_state.hpp"

namespace dkf::filter {

struct Heading {
  double yaw_rad = 0.0;
  Eigen::Matrix<double, 1, kStates> H = Eigen::Matrix<double, 1, kStates>::Zero();
};

Heading heading(const NavState& nav);

}  // namespace dkf::filter
