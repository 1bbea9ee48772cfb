#pragma once
// The velocity of a point of the vehicle, resolved in the vehicle frame, as the INS predicts it,
// and its Jacobian with respect to the 15-state error (filter/error_state.hpp):
//   v_v = C_bv (C_nb v_n + omega_nb_b x l_b)
// (Shin 2001, section 4.3, with the lever arm; omega_nb is taken as the bias-corrected gyro rate:
// the earth and transport rates are below 1e-4 rad/s on a car, 1e-4 m/s with a 1 m lever arm).
// With dtheta, dv and db defined as estimate minus truth:
//   C_nb_hat = C_nb (I + [dtheta x])  =>  d(C_nb v_n) = C_nb dv - C_nb [v_n x] dtheta
//   omega_hat = omega - db_g          =>  d(omega x l) = [l x] db_g
#include <Eigen/Core>

#include "common/nav_state.hpp"
#include "filter/error_state.hpp"
#include "filter/motion_source.hpp"

namespace dkf::filter {

struct VehicleVelocity {
  Eigen::Vector3d v_v_mps = Eigen::Vector3d::Zero();  ///< forward, right, down
  Eigen::Matrix<double, 3, kStates> H = Eigen::Matrix<double, 3, kStates>::Zero();
};

/// omega_b_radps: the bias-corrected body rate.
VehicleVelocity vehicle_velocity(const NavState& nav, const Eigen::Vector3d& omega_b_radps,
                                 const VehicleFrame& vf);

}  // namespace dkf::filter
