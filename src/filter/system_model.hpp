#pragma once
// Continuous-time error-state model dx/dt = F dx + G w (the paper's Eq. A2, completed) and its
// discretisation. F has a fixed block structure (error_state.hpp's order: dp, dv, dtheta, b_acc,
// b_gyro):
//
//        [ F_rr  I     0     0      0     ]
//        [ F_vr  F_vv  F_va  -C_bn  0     ]
//   F =  [ F_ar  F_av  F_aa  0      C_bn  ]
//        [ 0     0     0     -b_a I 0     ]
//        [ 0     0     0     0      -b_g I]
//
// so Phi = [A B; 0 D] with D diagonal. The filter uses that form (ErrorDynamics, Transition,
// propagate_covariance); the dense 15 x 15 matrices (error_dynamics, discretize) are the reference
// the tests compare it with.
#include "common/nav_state.hpp"
#include "filter/error_state.hpp"
#include "filter/imu_error_model.hpp"

namespace dkf::filter {

/// F of Eq. A2 by blocks: F_nav, the 9 x 9 position/velocity/attitude part, the bias couplings
/// (-C_bn into dv, +C_bn into dtheta) and the Gauss-Markov rates beta = 1 / tau.
struct ErrorDynamics {
  Eigen::Matrix<double, 9, 9> F_nav;
  Matrix3d C_bn;
  double beta_acc_per_s = 0.0;
  double beta_gyro_per_s = 0.0;
  Mat15 dense() const;
};

/// The system matrix F of Eq. A2 with every first-order term: the position rows (D of Eq. A2 plus
/// the transport-rate coupling), the velocity rows (specific force [f_n x], Coriolis and transport
/// rate, gravity's dependence on latitude and height), the attitude rows (earth rate and transport
/// rate as functions of position and velocity, -[omega_in x]), the bias couplings (-C_bn to dv,
/// +C_bn to dtheta) and the Gauss-Markov decay -beta. Position/velocity/attitude blocks follow Shin
/// (2001), Eqs. 2.68-2.71; the gravity-latitude term is the one Shin drops. f_b: bias-corrected
/// specific force (m/s^2); omega_ib_b is not needed (F depends on it only through C_bn).
ErrorDynamics error_dynamics_blocks(const NavState& nav, const Eigen::Vector3d& f_b,
                                    const ImuErrorModel& model);
/// The same F as a dense matrix (the reference for tests and the Jacobian check).
Mat15 error_dynamics(const NavState& nav, const Eigen::Vector3d& f_b, const ImuErrorModel& model);

struct DiscreteModel {
  Mat15 Phi;
  Mat15 Qd;
};

/// Phi = I + F dt + (F dt)^2 / 2 with the Gauss-Markov blocks exact (exp(-dt / tau)); Qd by the
/// trapezoidal rule (Phi G Qc G' Phi' + G Qc G') dt / 2, and exact sigma^2 (1 - exp(-2 dt / tau))
/// for the biases, so the bias statistics do not depend on the sample interval. Dense: the
/// reference for Transition.
DiscreteModel discretize(const Mat15& F, const ImuErrorModel& model, double dt_s);

/// What the discrete model takes from the interval alone: D's two decay factors and Qd as the
/// diagonals it is made of. The white noises are isotropic, so G Qc G' is q_a I on dv and q_g I on
/// dtheta, and the trapezoid (Phi G Qc G' Phi' + G Qc G') dt / 2 equals Phi Q0 Phi' + Q0 with Q0 =
/// diag(0, q_a dt/2 I, q_g dt/2 I, 0, 0): propagate_covariance adds Q0 before and after the
/// product instead of forming Qd. The filter keeps these while dt does not change (two exp).
struct IntervalTerms {
  double dt_s = 0.0;
  double decay_acc = 1.0;    ///< exp(-dt / tau_acc)
  double decay_gyro = 1.0;   ///< exp(-dt / tau_gyro)
  double half_q_vel = 0.0;   ///< q_a dt / 2, (m/s)^2
  double half_q_att = 0.0;   ///< q_g dt / 2, rad^2
  double q_acc_bias = 0.0;   ///< sigma_a^2 (1 - exp(-2 dt / tau_acc)), (m/s^2)^2
  double q_gyro_bias = 0.0;  ///< sigma_g^2 (1 - exp(-2 dt / tau_gyro)), (rad/s)^2
};
IntervalTerms interval_terms(const ImuErrorModel& model, double dt_s);

/// The same discrete model as discretize() in the form the filter propagates with: the first
/// nine rows of Phi, [A B], padded to 12 rows (rows 9-11 are zero) so that every column is three
/// 4-wide vectors, and the IntervalTerms.
struct Transition {
  Eigen::Matrix<double, 12, kStates> top;  ///< rows 0-8 of Phi (rows 9-11 zero)
  IntervalTerms terms;
  /// The dense Phi (for the RTS smoother's accumulated transition and for tests).
  Mat15 phi() const;
  /// x <- Phi x.
  void apply(Vec15& x) const;
};

Transition discretize(const ErrorDynamics& F, const IntervalTerms& terms);
inline Transition discretize(const ErrorDynamics& F, const ImuErrorModel& model, double dt_s) {
  return discretize(F, interval_terms(model, dt_s));
}

/// P <- Phi P Phi' + Qd (Eq. 14) for a Transition. Hand-written rather than Eigen products: at
/// these sizes (9 and 15, odd) Eigen either packs the operands for its blocked GEMM or runs an
/// unvectorised coefficient loop, and the dense form (two 15^3 products and a 15 x 15 Qd) took
/// about 1.1 us of a 2.7 us epoch. Here the bias rows of Phi are a diagonal scaling, Qd is three
/// diagonals, only the lower triangle of the navigation block is formed (P stays exactly
/// symmetric), and every product runs on 12-row columns the compiler turns into 4-wide vector
/// operations. tests/filter/test_discretize.cpp compares it with the dense formula.
void propagate_covariance(Mat15& P, const Transition& t);

}  // namespace dkf::filter
