#include "filter/system_model.hpp"

#include <cmath>

#include "geodesy/wgs84.hpp"

namespace dkf::filter {

namespace g = dkf::geodesy;
using Eigen::Vector3d;

Mat15 error_dynamics(const NavState& nav, const Vector3d& f_b, const ImuErrorModel& model) {
  const double lat = nav.lat_rad, h = nav.h_m;
  const g::Radii R = g::radii(lat);
  const double rm = R.R_M_m + h, rn = R.R_N_m + h;
  const double vn = nav.v_n.x(), ve = nav.v_n.y(), vd = nav.v_n.z();
  const double s = std::sin(lat), c = std::cos(lat), t = std::tan(lat);
  const double we = g::kOmegaIe_radps;
  const Matrix3d C_bn = nav.C_bn();
  const Vector3d f_n = C_bn * f_b;
  const Vector3d w_ie = g::omega_ie_n(lat);
  const Vector3d w_en = g::omega_en_n(lat, h, nav.v_n, R);
  const g::GravityGradient gg = g::gravity_gradient(lat, h);

  Mat15 F = Mat15::Zero();
  // Position rows: d(dp)/dt = F_rr dp + dv.
  F.block<3, 3>(kPos, kPos) << -vd / rm, 0.0, vn / rm,  //
      ve * t / rn, -(vd + vn * t) / rn, ve / rn,        //
      0.0, 0.0, 0.0;
  F.block<3, 3>(kPos, kVel).setIdentity();

  // Velocity rows: d(dv)/dt = F_vr dp + F_vv dv + [f_n x] dtheta - C_bn db_acc.
  Matrix3d F_vr;
  F_vr << -2.0 * ve * we * c / rm - ve * ve / (rm * rn * c * c), 0.0,
      vn * vd / (rm * rm) - ve * ve * t / (rn * rn),
      2.0 * we * (vn * c - vd * s) / rm + vn * ve / (rm * rn * c * c), 0.0,
      (ve * vd + vn * ve * t) / (rn * rn), 2.0 * we * ve * s / rm + gg.dgd_dlat / rm, 0.0,
      -ve * ve / (rn * rn) - vn * vn / (rm * rm) - gg.dgd_dh;
  // North gravity off the ellipsoid (Shin drops it too): dg_N = dgn_dlat dlat + dgn_dh dh.
  F_vr(0, 0) += gg.dgn_dlat / rm;
  F_vr(0, 2) -= gg.dgn_dh;
  // The transport rate also changes with latitude through the radii of curvature (Shin drops these
  // terms, of order v R' / R^3, about 3e-15 s^-1 per metre at car speeds).
  const g::Radii dR = g::radii_derivative(lat);
  const Vector3d dwen_dpn(-ve * dR.R_N_m / (rn * rn * rm), vn * dR.R_M_m / (rm * rm * rm),
                          ve * t * dR.R_N_m / (rn * rn * rm));
  F_vr.col(0) -= dwen_dpn.cross(nav.v_n);
  F.block<3, 3>(kVel, kPos) = F_vr;
  Matrix3d F_vv;
  F_vv << vd / rm, -2.0 * (we * s + ve * t / rn), vn / rm,                     //
      2.0 * we * s + ve * t / rn, (vd + vn * t) / rn, 2.0 * we * c + ve / rn,  //
      -2.0 * vn / rm, -2.0 * (we * c + ve / rn), 0.0;
  F.block<3, 3>(kVel, kVel) = F_vv;
  F.block<3, 3>(kVel, kAtt) = skew(f_n);
  F.block<3, 3>(kVel, kBa) = -C_bn;

  // Attitude rows: d(dtheta)/dt = F_pr dp + F_pv dv - [omega_in x] dtheta + C_bn db_gyro.
  Matrix3d F_pr;
  F_pr << -we * s / rm, 0.0, ve / (rn * rn),  //
      0.0, 0.0, -vn / (rm * rm),              //
      -we * c / rm - ve / (rm * rn * c * c), 0.0, -ve * t / (rn * rn);
  F_pr.col(0) += dwen_dpn;
  F.block<3, 3>(kAtt, kPos) = F_pr;
  Matrix3d F_pv;
  F_pv << 0.0, 1.0 / rn, 0.0,  //
      -1.0 / rm, 0.0, 0.0,     //
      0.0, -t / rn, 0.0;
  F.block<3, 3>(kAtt, kVel) = F_pv;
  F.block<3, 3>(kAtt, kAtt) = -skew(w_ie + w_en);
  F.block<3, 3>(kAtt, kBg) = C_bn;

  // First-order Gauss-Markov biases: db/dt = -beta db + w.
  F.block<3, 3>(kBa, kBa) = -Matrix3d::Identity() / model.acc_bias_tau_s;
  F.block<3, 3>(kBg, kBg) = -Matrix3d::Identity() / model.gyro_bias_tau_s;
  return F;
}

DiscreteModel discretize(const Mat15& F, const ImuErrorModel& model, double dt_s) {
  // F = [Fa Fb; 0 Fd] with Fd diagonal (Gauss-Markov), so (F dt)^2 = [Fa^2  Fa Fb + Fb Fd; 0  Fd^2]
  // dt^2.
  DiscreteModel d;
  const Eigen::Matrix<double, 9, 9> Fa = F.topLeftCorner<9, 9>() * dt_s;
  const Eigen::Matrix<double, 9, 6> Fb = F.topRightCorner<9, 6>() * dt_s;
  const Eigen::Matrix<double, 6, 1> fd = F.bottomRightCorner<6, 6>().diagonal() * dt_s;
  d.Phi.setIdentity();
  d.Phi.topLeftCorner<9, 9>() += Fa + 0.5 * Fa * Fa;
  d.Phi.topRightCorner<9, 6>() = Fb + 0.5 * (Fa * Fb + Fb * fd.asDiagonal());
  d.Phi.bottomLeftCorner<6, 9>().setZero();
  const double ea = std::exp(-dt_s / model.acc_bias_tau_s),
               eg = std::exp(-dt_s / model.gyro_bias_tau_s);
  d.Phi.block<3, 3>(kBa, kBa) = ea * Matrix3d::Identity();
  d.Phi.block<3, 3>(kBg, kBg) = eg * Matrix3d::Identity();

  // Trapezoidal Qd = (Phi G Qc G' Phi' + G Qc G') dt / 2. The white noises are isotropic, so
  // G Qc G' = q_a I on dv and q_g I on dtheta, and Phi G Qc G' Phi' = q_a Phi_v Phi_v' + q_g Phi_a
  // Phi_a' with Phi_v, Phi_a the velocity and attitude columns (zero in the bias rows).
  const double q_a = model.vrw_mps_per_sqrt_s * model.vrw_mps_per_sqrt_s;
  const double q_g = model.arw_rad_per_sqrt_s * model.arw_rad_per_sqrt_s;
  const Eigen::Matrix<double, 9, 3> Pv = d.Phi.block<9, 3>(0, kVel);
  const Eigen::Matrix<double, 9, 3> Pa = d.Phi.block<9, 3>(0, kAtt);
  d.Qd.setZero();
  d.Qd.topLeftCorner<9, 9>() = 0.5 * dt_s * (q_a * Pv * Pv.transpose() + q_g * Pa * Pa.transpose());
  d.Qd.block<3, 3>(kVel, kVel).diagonal().array() += 0.5 * dt_s * q_a;
  d.Qd.block<3, 3>(kAtt, kAtt).diagonal().array() += 0.5 * dt_s * q_g;
  // The biases' own driving noise, exact for a first-order Gauss-Markov process over dt.
  const double sa2 = model.acc_bias_sigma_mps2 * model.acc_bias_sigma_mps2;
  const double sg2 = model.gyro_bias_sigma_radps * model.gyro_bias_sigma_radps;
  d.Qd.block<3, 3>(kBa, kBa) = sa2 * (1.0 - ea * ea) * Matrix3d::Identity();
  d.Qd.block<3, 3>(kBg, kBg) = sg2 * (1.0 - eg * eg) * Matrix3d::Identity();
  return d;
}

void propagate_covariance(Mat15& P, const DiscreteModel& d) {
  // Phi = [A B; 0 D], D diagonal; P = [P11 P12; P12' P22].
  const Eigen::Matrix<double, 9, 9> A = d.Phi.topLeftCorner<9, 9>();
  const Eigen::Matrix<double, 9, 6> B = d.Phi.topRightCorner<9, 6>();
  const Eigen::Matrix<double, 6, 1> D = d.Phi.bottomRightCorner<6, 6>().diagonal();
  const Eigen::Matrix<double, 9, 9> P11 = P.topLeftCorner<9, 9>();
  const Eigen::Matrix<double, 9, 6> P12 = P.topRightCorner<9, 6>();
  const Eigen::Matrix<double, 6, 6> P22 = P.bottomRightCorner<6, 6>();
  const Eigen::Matrix<double, 9, 9> M = A * P11 + B * P12.transpose();
  const Eigen::Matrix<double, 9, 6> N = A * P12 + B * P22;
  const Eigen::Matrix<double, 9, 9> TL = M * A.transpose() + N * B.transpose();
  const Eigen::Matrix<double, 9, 6> TR = N * D.asDiagonal();
  P.topLeftCorner<9, 9>() = 0.5 * (TL + TL.transpose());
  P.topRightCorner<9, 6>() = TR;
  P.bottomLeftCorner<6, 9>() = TR.transpose();
  P.bottomRightCorner<6, 6>() = D.asDiagonal() * P22 * D.asDiagonal();
  P += d.Qd;
}

}  // namespace dkf::filter
