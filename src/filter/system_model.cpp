#include "filter/system_model.hpp"

#include <cmath>

#include "geodesy/wgs84.hpp"

namespace dkf::filter {

namespace g = dkf::geodesy;
using Eigen::Vector3d;
using Mat9 = Eigen::Matrix<double, 9, 9>;

ErrorDynamics error_dynamics_blocks(const NavState& nav, const Vector3d& f_b,
                                    const ImuErrorModel& model) {
  const double h = nav.h_m;
  // One sine and cosine of the latitude serve every term below (geodesy::LatitudeTrig).
  const g::LatitudeTrig lat(nav.lat_rad);
  const g::Radii R = g::radii(lat);
  const double rm = R.R_M_m + h, rn = R.R_N_m + h;
  const double vn = nav.v_n.x(), ve = nav.v_n.y(), vd = nav.v_n.z();
  const double s = lat.sin_lat, c = lat.cos_lat, t = lat.tan_lat();
  // Reciprocals once: written with divisions the terms below cost some thirty of them.
  const double irm = 1.0 / rm, irn = 1.0 / rn, irm2 = irm * irm, irn2 = irn * irn;
  const double irmrn_c2 = irm * irn / (c * c);
  const double we = g::kOmegaIe_radps;
  ErrorDynamics E;
  E.C_bn = nav.C_bn();
  const Vector3d f_n = E.C_bn * f_b;
  const Vector3d w_ie = g::omega_ie_n(lat);
  const Vector3d w_en = g::omega_en_n(lat, h, nav.v_n, R);
  const g::GravityGradient gg = g::gravity_gradient(lat, h);

  Mat9& F = E.F_nav;
  F.setZero();
  // Position rows: d(dp)/dt = F_rr dp + dv.
  F.block<3, 3>(kPos, kPos) << -vd * irm, 0.0, vn * irm,  //
      ve * t * irn, -(vd + vn * t) * irn, ve * irn,       //
      0.0, 0.0, 0.0;
  F.block<3, 3>(kPos, kVel).setIdentity();

  // Velocity rows: d(dv)/dt = F_vr dp + F_vv dv + [f_n x] dtheta - C_bn db_acc.
  Matrix3d F_vr;
  F_vr << -2.0 * ve * we * c * irm - ve * ve * irmrn_c2, 0.0,
      vn * vd * irm2 - ve * ve * t * irn2,  //
      2.0 * we * (vn * c - vd * s) * irm + vn * ve * irmrn_c2, 0.0,
      (ve * vd + vn * ve * t) * irn2,  //
      2.0 * we * ve * s * irm + gg.dgd_dlat * irm, 0.0,
      -ve * ve * irn2 - vn * vn * irm2 - gg.dgd_dh;
  // North gravity off the ellipsoid (Shin drops it too): dg_N = dgn_dlat dlat + dgn_dh dh.
  F_vr(0, 0) += gg.dgn_dlat * irm;
  F_vr(0, 2) -= gg.dgn_dh;
  // The transport rate also changes with latitude through the radii of curvature (Shin drops these
  // terms, of order v R' / R^3, about 3e-15 s^-1 per metre at car speeds).
  const g::Radii dR = g::radii_derivative(lat);
  const Vector3d dwen_dpn(-ve * dR.R_N_m * irn2 * irm, vn * dR.R_M_m * irm2 * irm,
                          ve * t * dR.R_N_m * irn2 * irm);
  F_vr.col(0) -= dwen_dpn.cross(nav.v_n);
  F.block<3, 3>(kVel, kPos) = F_vr;
  Matrix3d F_vv;
  F_vv << vd * irm, -2.0 * (we * s + ve * t * irn), vn * irm,                     //
      2.0 * we * s + ve * t * irn, (vd + vn * t) * irn, 2.0 * we * c + ve * irn,  //
      -2.0 * vn * irm, -2.0 * (we * c + ve * irn), 0.0;
  F.block<3, 3>(kVel, kVel) = F_vv;
  F.block<3, 3>(kVel, kAtt) = skew(f_n);

  // Attitude rows: d(dtheta)/dt = F_pr dp + F_pv dv - [omega_in x] dtheta + C_bn db_gyro.
  Matrix3d F_pr;
  F_pr << -we * s * irm, 0.0, ve * irn2,  //
      0.0, 0.0, -vn * irm2,               //
      -we * c * irm - ve * irmrn_c2, 0.0, -ve * t * irn2;
  F_pr.col(0) += dwen_dpn;
  F.block<3, 3>(kAtt, kPos) = F_pr;
  Matrix3d F_pv;
  F_pv << 0.0, irn, 0.0,  //
      -irm, 0.0, 0.0,     //
      0.0, -t * irn, 0.0;
  F.block<3, 3>(kAtt, kVel) = F_pv;
  F.block<3, 3>(kAtt, kAtt) = -skew(w_ie + w_en);

  // First-order Gauss-Markov biases: db/dt = -beta db + w.
  E.beta_acc_per_s = 1.0 / model.acc_bias_tau_s;
  E.beta_gyro_per_s = 1.0 / model.gyro_bias_tau_s;
  return E;
}

Mat15 ErrorDynamics::dense() const {
  Mat15 F = Mat15::Zero();
  F.topLeftCorner<9, 9>() = F_nav;
  F.block<3, 3>(kVel, kBa) = -C_bn;
  F.block<3, 3>(kAtt, kBg) = C_bn;
  F.block<3, 3>(kBa, kBa) = -beta_acc_per_s * Matrix3d::Identity();
  F.block<3, 3>(kBg, kBg) = -beta_gyro_per_s * Matrix3d::Identity();
  return F;
}

Mat15 error_dynamics(const NavState& nav, const Vector3d& f_b, const ImuErrorModel& model) {
  return error_dynamics_blocks(nav, f_b, model).dense();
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

namespace {

// The kernels below work on columns of 12 doubles (9 rows and 3 of zero padding), which the
// compiler turns into three 4-wide vector operations. Column-major, as Eigen stores its matrices.
constexpr int kRows = 12;

// J output columns at once: out[:, jj] = sum_k cols[:, k] w(k, jj), w(k, jj) = w[k * k_stride +
// jj * j_stride], over the rows from First on (a multiple of 4; the lower triangle of a symmetric
// product needs only those). Several columns at once because one column is a chain of dependent
// multiply-adds, K long, that waits on the FPU's latency; 3 columns x 3 vectors keep 9 independent
// accumulators in registers.
template <int First, int K, int J>
inline void combine(double* __restrict out, const double* __restrict cols,
                    const double* __restrict w, int k_stride, int j_stride) {
  constexpr int n = kRows - First;
  double acc[J][n] = {};
  for (int k = 0; k < K; ++k) {
    const double* c = cols + k * kRows + First;
#pragma GCC unroll 4
    for (int jj = 0; jj < J; ++jj) {
      const double wk = w[k * k_stride + jj * j_stride];
#pragma GCC unroll 12
      for (int i = 0; i < n; ++i) acc[jj][i] += c[i] * wk;
    }
  }
  for (int jj = 0; jj < J; ++jj)
    for (int i = 0; i < n; ++i) out[jj * kRows + First + i] = acc[jj][i];
}

}  // namespace

IntervalTerms interval_terms(const ImuErrorModel& model, double dt_s) {
  IntervalTerms t;
  t.dt_s = dt_s;
  t.decay_acc = std::exp(-dt_s / model.acc_bias_tau_s);
  t.decay_gyro = std::exp(-dt_s / model.gyro_bias_tau_s);
  t.half_q_vel = 0.5 * dt_s * model.vrw_mps_per_sqrt_s * model.vrw_mps_per_sqrt_s;
  t.half_q_att = 0.5 * dt_s * model.arw_rad_per_sqrt_s * model.arw_rad_per_sqrt_s;
  t.q_acc_bias =
      model.acc_bias_sigma_mps2 * model.acc_bias_sigma_mps2 * (1.0 - t.decay_acc * t.decay_acc);
  t.q_gyro_bias = model.gyro_bias_sigma_radps * model.gyro_bias_sigma_radps *
                  (1.0 - t.decay_gyro * t.decay_gyro);
  return t;
}

Transition discretize(const ErrorDynamics& F, const IntervalTerms& terms) {
  const double dt_s = terms.dt_s;
  // The same second-order Phi as the dense discretize(): with E = F_nav dt and Fb dt = [0 0; -C 0;
  // 0 C] dt, A = I + E + E^2 / 2 and B = Fb dt + (E Fb dt + Fb dt Fd dt) / 2. E Fb dt needs only
  // E's velocity and attitude columns times C_bn.
  Transition t;
  Eigen::Matrix<double, kRows, 9> E = Eigen::Matrix<double, kRows, 9>::Zero();
  E.topRows<9>() = F.F_nav * dt_s;
  Eigen::Matrix<double, kRows, 9> E2;
  for (int j = 0; j < 9; j += 3) combine<0, 9, 3>(&E2(0, j), E.data(), &E(0, j), 1, kRows);
  t.top.setZero();
  t.top.leftCols<9>() = E + 0.5 * E2;
  t.top.leftCols<9>().topRows<9>().diagonal().array() += 1.0;
  const Matrix3d C_dt = F.C_bn * dt_s;
  Eigen::Matrix<double, kRows, 3> EC;
  const double fa = -F.beta_acc_per_s * dt_s, fg = -F.beta_gyro_per_s * dt_s;
  // Accelerometer-bias columns: Fb dt = -C dt in the velocity rows.
  combine<0, 3, 3>(EC.data(), &E(0, kVel), C_dt.data(), 1, 3);
  t.top.middleCols<3>(kBa) = -0.5 * EC;
  t.top.block<3, 3>(kVel, kBa) -= (1.0 + 0.5 * fa) * C_dt;
  // Gyro-bias columns: Fb dt = +C dt in the attitude rows.
  combine<0, 3, 3>(EC.data(), &E(0, kAtt), C_dt.data(), 1, 3);
  t.top.middleCols<3>(kBg) = 0.5 * EC;
  t.top.block<3, 3>(kAtt, kBg) += (1.0 + 0.5 * fg) * C_dt;

  t.terms = terms;
  return t;
}

Mat15 Transition::phi() const {
  Mat15 Phi = Mat15::Zero();
  Phi.topRows<9>() = top.topRows<9>();
  Phi.block<3, 3>(kBa, kBa).diagonal().setConstant(terms.decay_acc);
  Phi.block<3, 3>(kBg, kBg).diagonal().setConstant(terms.decay_gyro);
  return Phi;
}

void Transition::apply(Vec15& x) const {
  double nav[kRows];
  combine<0, kStates, 1>(nav, top.data(), x.data(), 1, 0);
  x.head<9>() = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(nav);
  x.segment<3>(kBa) *= terms.decay_acc;
  x.segment<3>(kBg) *= terms.decay_gyro;
}

void propagate_covariance(Mat15& P, const Transition& phi) {
  const IntervalTerms& t = phi.terms;
  // P + Q0 (the trapezoid's first half, see IntervalTerms).
  P.diagonal().segment<3>(kVel).array() += t.half_q_vel;
  P.diagonal().segment<3>(kAtt).array() += t.half_q_att;
  // X = [A B] P: the navigation rows of Phi P (12 x 15, padded). The bias rows of Phi P are D P.
  Eigen::Matrix<double, kRows, kStates> X;
  for (int j = 0; j < kStates; j += 3)
    combine<0, kStates, 3>(&X(0, j), phi.top.data(), &P(0, j), 1, kStates);
  // Navigation block X [A B]' (symmetric: the lower triangle; columns 6-8 from row 4 on).
  // Column j weights the columns of X by row j of [A B] (stride 12 in the padded storage).
  Eigen::Matrix<double, kRows, 9> TL;
  combine<0, kStates, 3>(&TL(0, 0), X.data(), &phi.top(0, 0), kRows, 1);
  combine<0, kStates, 3>(&TL(0, 3), X.data(), &phi.top(3, 0), kRows, 1);
  combine<4, kStates, 3>(&TL(0, 6), X.data(), &phi.top(6, 0), kRows, 1);
  for (int j = 0; j < 9; ++j)
    for (int i = j; i < 9; ++i) P(i, j) = P(j, i) = TL(i, j);
  // Navigation-bias block (X's bias columns times D) and the bias block D P_bb D.
  const double d[6] = {t.decay_acc,  t.decay_acc,  t.decay_acc,
                       t.decay_gyro, t.decay_gyro, t.decay_gyro};
  for (int j = 0; j < 6; ++j) {
    for (int i = 0; i < 9; ++i) P(i, kBa + j) = P(kBa + j, i) = X(i, kBa + j) * d[j];
    for (int i = 0; i < 6; ++i) P(kBa + i, kBa + j) *= d[i] * d[j];
  }
  // + Q0 again, and the biases' driving noise.
  P.diagonal().segment<3>(kVel).array() += t.half_q_vel;
  P.diagonal().segment<3>(kAtt).array() += t.half_q_att;
  P.diagonal().segment<3>(kBa).array() += t.q_acc_bias;
  P.diagonal().segment<3>(kBg).array() += t.q_gyro_bias;
}

}  // namespace dkf::filter
