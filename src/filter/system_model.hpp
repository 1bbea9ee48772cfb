#pragma once
// Continuous-time error-state model dx/dt = F dx + G w (the paper's Eq. A2, completed) and its
// discretisation.
#include "common/nav_state.hpp"
#include "filter/error_state.hpp"
#include "filter/imu_error_model.hpp"

namespace dkf::filter {

/// The system matrix F of Eq. A2 with every first-order term: the position rows (D of Eq. A2 plus
/// the transport-rate coupling), the velocity rows (specific force [f_n x], Coriolis and transport
/// rate, gravity's dependence on latitude and height), the attitude rows (earth rate and transport
/// rate as functions of position and velocity, -[omega_in x]), the bias couplings (-C_bn to dv,
/// +C_bn to dtheta) and the Gauss-Markov decay -beta. Position/velocity/attitude blocks follow Shin
/// (2001), Eqs. 2.68-2.71; the gravity-latitude term is the one Shin drops. f_b: bias-corrected
/// specific force (m/s^2); omega_ib_b is not needed (F depends on it only through C_bn).
Mat15 error_dynamics(const NavState& nav, const Eigen::Vector3d& f_b, const ImuErrorModel& model);

struct DiscreteModel {
  Mat15 Phi;
  Mat15 Qd;
};

/// Phi = I + F dt + (F dt)^2 / 2 with the Gauss-Markov blocks exact (exp(-dt / tau)); Qd by the
/// trapezoidal rule (Phi G Qc G' Phi' + G Qc G') dt / 2, and exact sigma^2 (1 - exp(-2 dt / tau))
/// for the biases, so the bias statistics do not depend on the sample interval.
DiscreteModel discretize(const Mat15& F, const ImuErrorModel& model, double dt_s);

/// P <- Phi P Phi' + Qd (Eq. 14), using the structure of this model: the bias rows of Phi are
/// diagonal (exp(-dt / tau)). Written out by blocks because Eigen cannot vectorise a 15 x 15
/// product (225 is odd) and the dense form costs 2 x 15^3 multiplications per IMU epoch; this one
/// costs about half.
void propagate_covariance(Mat15& P, const DiscreteModel& d);

}  // namespace dkf::filter
