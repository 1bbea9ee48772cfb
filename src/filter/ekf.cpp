#include "filter/ekf.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

#include "filter/heading_measurement.hpp"
#include "filter/system_model.hpp"
#include "filter/vehicle_measurement.hpp"
#include "geodesy/wgs84.hpp"

namespace dkf::filter {

namespace g = dkf::geodesy;
using Eigen::Vector3d;

Ekf::Ekf(const NavState& initial, const EkfOptions& options)
    : opt_(options), ins_(initial), bias_(options.initial_bias) {
  const InitialSigmas& s = opt_.initial;
  const double sa = s.acc_bias_mps2 > 0.0 ? s.acc_bias_mps2 : opt_.imu.acc_bias_sigma_mps2;
  const double sg = s.gyro_bias_radps > 0.0 ? s.gyro_bias_radps : opt_.imu.gyro_bias_sigma_radps;
  Vec15 var;
  var << s.pos_m.cwiseAbs2(), s.vel_mps.cwiseAbs2(), s.att_rad.cwiseAbs2(),
      Vector3d::Constant(sa * sa), Vector3d::Constant(sg * sg);
  P_ = var.asDiagonal();
  gm_on_ = opt_.gnss_gm.enabled();
  // The process is stationary: it starts at its steady-state variance.
  if (gm_on_) P_gg_ = opt_.gnss_gm.sigma_gm_pos_m.cwiseAbs2().asDiagonal();
}

void Ekf::propagate_gnss_error(double dt_s) {
  if (gm_on_) propagate_gnss_error(nullptr, dt_s);
}

void Ekf::propagate_gnss_error(const Transition* Phi, double dt_s) {
  if (dt_s != gm_dt_s_) {
    gm_dt_s_ = dt_s;
    for (int i = 0; i < 3; ++i) {
      // Exact discretisation of a first-order Gauss-Markov process (as for the IMU biases,
      // system_model.hpp): phi = exp(-dt / tau), q = sigma^2 (1 - phi^2).
      const double tau = opt_.gnss_gm.tau_gm_s(i), sigma = opt_.gnss_gm.sigma_gm_pos_m(i);
      gm_decay_(i) = std::exp(-dt_s / tau);
      gm_q_m2_(i) = sigma * sigma * (1.0 - gm_decay_(i) * gm_decay_(i));
    }
  }
  // Augmented Phi_a = diag(Phi, D): P_xg <- Phi P_xg D, P_gg <- D P_gg D + Q_g, g <- D g.
  for (int c = 0; c < 3; ++c) {
    Vec15 col = P_xg_.col(c);
    if (Phi) Phi->apply(col);
    P_xg_.col(c) = col * gm_decay_(c);
  }
  P_gg_ = gm_decay_.asDiagonal() * P_gg_ * gm_decay_.asDiagonal();
  P_gg_.diagonal() += gm_q_m2_;
  g_n_m_ = g_n_m_.cwiseProduct(gm_decay_);
}

void Ekf::set_white_noise(double arw_rad_per_sqrt_s, double vrw_mps_per_sqrt_s) {
  if (arw_rad_per_sqrt_s == opt_.imu.arw_rad_per_sqrt_s &&
      vrw_mps_per_sqrt_s == opt_.imu.vrw_mps_per_sqrt_s)
    return;
  opt_.imu.arw_rad_per_sqrt_s = arw_rad_per_sqrt_s;
  opt_.imu.vrw_mps_per_sqrt_s = vrw_mps_per_sqrt_s;
  interval_ = IntervalTerms{};  // dt 0: recomputed from the new densities at the next predict
}

void Ekf::predict(const ImuIncrement& raw) {
  ImuIncrement inc = raw;
  inc.dtheta_b -= bias_.b_gyro_b * raw.dt_s;
  inc.dv_b -= bias_.b_acc_b * raw.dt_s;
  f_b_ = inc.dv_b / raw.dt_s;
  omega_b_ = inc.dtheta_b / raw.dt_s;
  omega_raw_b_ = raw.dtheta_b / raw.dt_s;
  // F at the start of the interval (the state the errors refer to), as in a first-order-hold EKF.
  // F and Phi by blocks (system_model.hpp): the dense 15 x 15 forms are the tests' reference.
  if (navigation_only_ && !track_transition_ && !gm_on_ && dx_.isZero(0.0)) {
    ins_.propagate(inc);
    return;
  }
  if (interval_.dt_s != raw.dt_s) interval_ = interval_terms(opt_.imu, raw.dt_s);
  const Transition Phi = discretize(error_dynamics_blocks(ins_.state(), f_b_, opt_.imu), interval_);
  ins_.propagate(inc);
  Phi.apply(dx_);
  if (track_transition_) Phi_acc_ = Phi.phi() * Phi_acc_;
  propagate_covariance(P_, Phi);  // Eq. 14
  if (gm_on_) propagate_gnss_error(&Phi, raw.dt_s);
}

template <int M>
UpdateResult Ekf::update_augmented(const Eigen::Matrix<double, M, kStates>& H,
                                   const Eigen::Matrix<double, M, 3>& H_g,
                                   const Eigen::Matrix<double, M, 1>& z,
                                   const Eigen::Matrix<double, M, M>& R, double gate_chi2,
                                   ConsiderStates consider) {
  // The same update as update() on the augmented state [dx; g] (18 states), formed only at
  // updates: Eqs. 15-17 with the Joseph form.
  constexpr int N = kStates + 3;
  using MatN = Eigen::Matrix<double, N, N>;
  UpdateResult res;
  Eigen::Matrix<double, M, N> Ha;
  Ha << H, H_g;
  Eigen::Matrix<double, N, 1> xa;
  xa << dx_, g_n_m_;
  MatN Pa;
  Pa << P_, P_xg_, P_xg_.transpose(), P_gg_;
  const Eigen::Matrix<double, M, 1> y = z - Ha * xa;
  res.innovation.template head<M>() = y;
  const Eigen::Matrix<double, N, M> PHt = Pa * Ha.transpose();
  const Eigen::Matrix<double, M, M> S = Ha * PHt + R;
  const Eigen::LLT<Eigen::Matrix<double, M, M>> llt(S);
  if (llt.info() != Eigen::Success) return res;
  res.nis = y.dot(llt.solve(y));
  res.innovation_var.template head<M>() = S.diagonal();
  if (gate_chi2 > 0.0 && res.nis > gate_chi2) return res;
  Eigen::Matrix<double, N, M> K = llt.solve(PHt.transpose()).transpose();
  consider.apply(K);
  xa += K * y;
  const MatN IKH = MatN::Identity() - K * Ha;
  Pa = IKH * Pa * IKH.transpose() + K * R * K.transpose();
  // eval(): written in place, the lower triangle would average the already averaged upper one
  // (Eigen does not copy for an aliased transpose), and P would not be symmetric.
  Pa = (0.5 * (Pa + Pa.transpose())).eval();
  dx_ = xa.template head<kStates>();
  g_n_m_ = xa.template tail<3>();
  P_ = Pa.template topLeftCorner<kStates, kStates>();
  P_xg_ = Pa.template topRightCorner<kStates, 3>();
  P_gg_ = Pa.template bottomRightCorner<3, 3>();
  res.accepted = true;
  return res;
}

template <int M>
UpdateResult Ekf::update(const Eigen::Matrix<double, M, kStates>& H,
                         const Eigen::Matrix<double, M, 1>& z, const Eigen::Matrix<double, M, M>& R,
                         double gate_chi2, ConsiderStates consider) {
  if (navigation_only_)
    throw std::logic_error("Ekf: a measurement update while navigation-only (set_navigation_only)");
  if (gm_on_)
    return update_augmented<M>(H, Eigen::Matrix<double, M, 3>::Zero(), z, R, gate_chi2, consider);
  UpdateResult res;
  const Eigen::Matrix<double, M, 1> y = z - H * dx_;
  // Every product below is 15 x 15 x M at most and written lazyProduct: Eigen would run the 15 x
  // 15 ones through its blocked GEMM (packing both operands), which took 17k instructions of a GNSS
  // epoch.
  const Eigen::Matrix<double, kStates, M> PHt = P_.lazyProduct(H.transpose());
  const Eigen::Matrix<double, M, M> S = H.lazyProduct(PHt) + R;
  const Eigen::LLT<Eigen::Matrix<double, M, M>> llt(S);
  if (llt.info() != Eigen::Success) return res;
  res.nis = y.dot(llt.solve(y));
  res.innovation_var.template head<M>() = S.diagonal();
  if (gate_chi2 > 0.0 && res.nis > gate_chi2) return res;
  Eigen::Matrix<double, kStates, M> K = llt.solve(PHt.transpose()).transpose();  // Eq. 17
  // A consider update (update_vehicle_velocity): the Joseph form below is exact for any gain.
  consider.apply(K);
  dx_ += K * y;  // Eq. 15
  // Joseph form (Eq. 16, written correctly), P+ = (I - K H) P (I - K H)' + K R K', by rank-M
  // steps instead of two 15 x 15 x 15 products: with A = (I - K H) P = P - K (P H')',
  // P+ = A - (A H') K' + K R K' = A + (K R - A H') K', for any K (the consider gain included).
  const Mat15 A = P_ - K.lazyProduct(PHt.transpose());
  const Eigen::Matrix<double, kStates, M> B = K.lazyProduct(R) - A.lazyProduct(H.transpose());
  P_ = A + B.lazyProduct(K.transpose());
  P_ = (0.5 * (P_ + P_.transpose())).eval();  // eval(): see update_augmented
  res.accepted = true;
  return res;
}

UpdateResult Ekf::update_position(const GnssFix& fix, double dt_since_fix_s,
                                  std::optional<double> gate_chi2) {
  const NavState& nav = ins_.state();
  const g::Radii R = g::radii(nav.lat_rad);
  const double rm = R.R_M_m + nav.h_m, rn = R.R_N_m + nav.h_m, c = std::cos(nav.lat_rad);
  const Vector3d lever_n = nav.C_bn() * opt_.lever_arm_b_m;
  // Antenna position predicted by the INS at the time of the fix, minus the fix (Eq. A3 with our
  // sign).
  const Vector3d ant_n = lever_n - nav.v_n * dt_since_fix_s;
  Eigen::Vector3d z((nav.lat_rad - fix.lat_rad) * rm + ant_n.x(),
                    (nav.lon_rad - fix.lon_rad) * rn * c + ant_n.y(),
                    -(nav.h_m - fix.h_m) + ant_n.z());
  Eigen::Matrix<double, 3, kStates> H =
      Eigen::Matrix<double, 3, kStates>::Zero();  // Eq. A4, with lever arm
  H.block<3, 3>(0, kPos).setIdentity();
  H.block<3, 3>(0, kAtt) = skew(lever_n);
  const Eigen::Matrix3d Rm = fix.sigma_ned_m.cwiseAbs2().asDiagonal();
  const double gate = gate_chi2.value_or(opt_.innovation_gate_chi2);
  // The fix is truth + g + white noise, so z = dp + [lever x] dtheta - g - v.
  UpdateResult r = gm_on_ ? update_augmented<3>(H, -Eigen::Matrix3d::Identity(), z, Rm, gate)
                          : update<3>(H, z, Rm, gate);
  // With the block on, the innovation is z + g (the fix corrected by the estimated error).
  if (!gm_on_) r.innovation = z;
  return r;
}

UpdateResult Ekf::update_velocity(const Vector3d& v_n_meas, const Vector3d& sigma_mps,
                                  std::optional<double> gate_chi2) {
  Eigen::Matrix<double, 3, kStates> H = Eigen::Matrix<double, 3, kStates>::Zero();
  H.block<3, 3>(0, kVel).setIdentity();
  const Vector3d z = ins_.state().v_n - v_n_meas;
  const Eigen::Matrix3d Rm = sigma_mps.cwiseAbs2().asDiagonal();
  UpdateResult r = update<3>(H, z, Rm, gate_chi2.value_or(opt_.innovation_gate_chi2));
  r.innovation = z;
  return r;
}

UpdateResult Ekf::update_nonholonomic(double sigma_lateral_mps, double sigma_vertical_mps) {
  return update_vehicle_velocity<2>(VehicleFrame{}, {1, 2}, Eigen::Vector2d::Zero(),
                                    Eigen::Vector2d(sigma_lateral_mps, sigma_vertical_mps));
}

template <int M>
UpdateResult Ekf::update_vehicle_velocity(const VehicleFrame& vf, const std::array<int, M>& axes,
                                          const Eigen::Matrix<double, M, 1>& v_meas_mps,
                                          const Eigen::Matrix<double, M, 1>& sigma_mps,
                                          double gate_chi2, ConsiderStates consider) {
  const VehicleVelocity pred = vehicle_velocity(ins_.state(), corrected_omega_b(), vf);
  Eigen::Matrix<double, M, kStates> H;
  Eigen::Matrix<double, M, 1> z;
  for (int i = 0; i < M; ++i) {
    H.row(i) = pred.H.row(axes[i]);
    z(i) = pred.v_v_mps(axes[i]) - v_meas_mps(i);
  }
  const Eigen::Matrix<double, M, M> R = sigma_mps.cwiseAbs2().asDiagonal();
  UpdateResult r = update<M>(H, z, R, gate_chi2, consider);
  r.innovation.template head<M>() = z;
  return r;
}

UpdateResult Ekf::update_zero_velocity(double sigma_mps) {
  Eigen::Matrix<double, 3, kStates> H = Eigen::Matrix<double, 3, kStates>::Zero();
  H.block<3, 3>(0, kVel).setIdentity();
  const Vector3d z = ins_.state().v_n;
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity() * (sigma_mps * sigma_mps);
  UpdateResult r = update<3>(H, z, R, 0.0);
  r.innovation = z;
  return r;
}

UpdateResult Ekf::update_zero_rate(double sigma_radps) {
  const NavState& nav = ins_.state();
  const Vector3d omega_ie_n = g::omega_ie_n(nav.lat_rad);
  const Vector3d z = nav.C_bn().transpose() * omega_ie_n - corrected_omega_b();
  Eigen::Matrix<double, 3, kStates> H = Eigen::Matrix<double, 3, kStates>::Zero();
  H.block<3, 3>(0, kBg).setIdentity();
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity() * (sigma_radps * sigma_radps);
  UpdateResult r = update<3>(H, z, R, 0.0);
  r.innovation = z;
  return r;
}

UpdateResult Ekf::update_heading(double yaw_rad, double sigma_rad) {
  const Heading h = heading(ins_.state());
  const Eigen::Matrix<double, 1, 1> z(wrap_pi(h.yaw_rad - yaw_rad));
  const Eigen::Matrix<double, 1, 1> R(sigma_rad * sigma_rad);
  UpdateResult r = update<1>(h.H, z, R, 0.0);
  r.innovation(0) = z(0);
  return r;
}

template UpdateResult Ekf::update_vehicle_velocity<1>(const VehicleFrame&,
                                                      const std::array<int, 1>&,
                                                      const Eigen::Matrix<double, 1, 1>&,
                                                      const Eigen::Matrix<double, 1, 1>&, double,
                                                      ConsiderStates);
template UpdateResult Ekf::update_vehicle_velocity<2>(const VehicleFrame&,
                                                      const std::array<int, 2>&,
                                                      const Eigen::Matrix<double, 2, 1>&,
                                                      const Eigen::Matrix<double, 2, 1>&, double,
                                                      ConsiderStates);
template UpdateResult Ekf::update_vehicle_velocity<3>(const VehicleFrame&,
                                                      const std::array<int, 3>&,
                                                      const Eigen::Matrix<double, 3, 1>&,
                                                      const Eigen::Matrix<double, 3, 1>&, double,
                                                      ConsiderStates);

template UpdateResult Ekf::update<1>(const Eigen::Matrix<double, 1, kStates>&,
                                     const Eigen::Matrix<double, 1, 1>&,
                                     const Eigen::Matrix<double, 1, 1>&, double, ConsiderStates);
template UpdateResult Ekf::update<2>(const Eigen::Matrix<double, 2, kStates>&,
                                     const Eigen::Matrix<double, 2, 1>&,
                                     const Eigen::Matrix<double, 2, 2>&, double, ConsiderStates);
template UpdateResult Ekf::update<3>(const Eigen::Matrix<double, 3, kStates>&,
                                     const Eigen::Matrix<double, 3, 1>&,
                                     const Eigen::Matrix<double, 3, 3>&, double, ConsiderStates);

void Ekf::feedback() {
  NavState s = ins_.state();
  const g::Radii R = g::radii(s.lat_rad);
  s.lat_rad -= dx_(kPos) / (R.R_M_m + s.h_m);
  s.lon_rad -= dx_(kPos + 1) / ((R.R_N_m + s.h_m) * std::cos(s.lat_rad));
  s.h_m += dx_(kPos + 2);
  s.v_n -= dx_.segment<3>(kVel);
  // C_hat = (I - [phi x]) C  =>  C = exp([phi x]) C_hat.
  s.q_bn = (quat_from_rotvec(dx_.segment<3>(kAtt)) * s.q_bn).normalized();
  ins_.set_state(s);
  bias_.b_acc_b -= dx_.segment<3>(kBa);
  bias_.b_gyro_b -= dx_.segment<3>(kBg);
  dx_.setZero();
}

}  // namespace dkf::filter
