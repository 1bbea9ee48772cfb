#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "common/units.hpp"
#include "filter/ekf.hpp"
#include "geodesy/wgs84.hpp"

using namespace dkf;
using namespace dkf::filter;

namespace {
NavState start() {
  NavState s;
  s.lat_rad = 48.98 * units::kDegToRad;
  s.lon_rad = 8.47 * units::kDegToRad;
  s.h_m = 120.0;
  s.q_bn = Quaterniond(dcm_from_euler(Vector3d(0.0, 0.0, 0.5)));
  return s;
}
GnssFix fix_offset(const NavState& s, const Vector3d& d_ned, double sigma) {
  const geodesy::Radii R = geodesy::radii(s.lat_rad);
  GnssFix f;
  f.lat_rad = s.lat_rad + d_ned.x() / (R.R_M_m + s.h_m);
  f.lon_rad = s.lon_rad + d_ned.y() / ((R.R_N_m + s.h_m) * std::cos(s.lat_rad));
  f.h_m = s.h_m - d_ned.z();
  f.sigma_ned_m = Vector3d::Constant(sigma);
  return f;
}
}  // namespace

TEST(EkfUpdate, PositionUpdateMovesTowardsTheFixByTheKalmanGain) {
  EkfOptions opt;
  opt.imu = ImuErrorModel::from_datasheet(0.2, 0.05, 2.0, 50.0, 3600, 3600);
  opt.initial.pos_m = Vector3d::Constant(2.0);
  Ekf ekf(start(), opt);
  const NavState s0 = ekf.nav();
  // GNSS says we are 3 m further north; prior sigma 2 m, fix sigma 2 m: the estimate moves halfway.
  const UpdateResult r = ekf.update_position(fix_offset(s0, Vector3d(3.0, 0.0, 0.0), 2.0));
  ASSERT_TRUE(r.accepted);
  EXPECT_NEAR(r.innovation.x(), -3.0, 1e-6);
  EXPECT_NEAR(ekf.error_state()(kPos), -1.5, 1e-6);
  EXPECT_NEAR(ekf.covariance()(kPos, kPos), 2.0, 1e-9);  // 4 * 4 / (4 + 4)
  ekf.feedback();
  EXPECT_TRUE(ekf.error_state().isZero());
  const Vector3d moved = geodesy::ned_offset_linear(
      s0.lat_rad, s0.lon_rad, s0.h_m, ekf.nav().lat_rad, ekf.nav().lon_rad, ekf.nav().h_m);
  EXPECT_NEAR(moved.x(), 1.5, 1e-6);
}

TEST(EkfUpdate, LeverArmIsAppliedAndCouplesAttitude) {
  EkfOptions opt;
  opt.imu = ImuErrorModel::from_datasheet(0.2, 0.05, 2.0, 50.0, 3600, 3600);
  opt.lever_arm_b_m = Vector3d(1.0, 0.0, -1.5);
  // An attitude uncertainty large enough that the lever arm's share of the innovation matters.
  opt.initial.att_rad = Vector3d(2.0, 2.0, 5.0) * units::kDegToRad;
  NavState s = start();
  s.q_bn = Quaterniond(dcm_from_euler(Vector3d(0.03, -0.02, 0.5)));
  const Vector3d lever_n = s.C_bn() * opt.lever_arm_b_m;
  // The predicted antenna position minus the true one as a function of the error state (estimate
  // = truth (+) dx, C_hat = exp(-[dtheta x]) C_bn): z(dx) = dp + (C_hat - C_bn) l_b.
  auto z_of = [&](const Vec15& dx) {
    const Matrix3d C_hat = quat_from_rotvec(-dx.segment<3>(kAtt)).toRotationMatrix() * s.C_bn();
    return Vector3d(dx.segment<3>(kPos) + (C_hat - s.C_bn()) * opt.lever_arm_b_m);
  };
  // The analytic measurement matrix (Eq. A4 with the lever arm): [I, 0, (C_bn l_b) x, 0, 0].
  Eigen::Matrix<double, 3, kStates> H = Eigen::Matrix<double, 3, kStates>::Zero();
  H.block<3, 3>(0, kPos).setIdentity();
  H.block<3, 3>(0, kAtt) = skew(lever_n);
  for (int j = 0; j < kStates; ++j) {
    Vec15 d = Vec15::Zero();
    d(j) = 1e-6;
    const Vector3d num = (z_of(d) - z_of(-d)) / 2e-6;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(num(i), H(i, j), 1e-8) << "row " << i << " col " << j;
  }
  ASSERT_GT((H.block<3, 3>(0, kAtt).norm()), 1.0);  // the coupling is there to be tested

  // A fix exactly at the antenna gives a zero innovation.
  {
    Ekf ekf(s, opt);
    const UpdateResult r = ekf.update_position(fix_offset(s, lever_n, 0.1));
    EXPECT_LT(r.innovation.norm(), 1e-6);
  }
  // A fix 0.4 m east and 0.2 m north of the antenna: the update's whole correction, attitude
  // included, is the Kalman gain of that H applied to the innovation, and so is the posterior
  // covariance with its position-attitude cross terms.
  Ekf ekf(s, opt);
  const Mat15 P0 = ekf.covariance();
  const double sigma_fix_m = 0.1;
  const UpdateResult r =
      ekf.update_position(fix_offset(s, lever_n + Vector3d(0.2, 0.4, 0.0), sigma_fix_m));
  ASSERT_TRUE(r.accepted);
  const Eigen::Matrix3d Rm = Eigen::Matrix3d::Identity() * sigma_fix_m * sigma_fix_m;
  const Eigen::Matrix3d S = H * P0 * H.transpose() + Rm;
  const Eigen::Matrix<double, kStates, 3> K = P0 * H.transpose() * S.inverse();
  const Vec15 dx_expected = K * r.innovation;
  EXPECT_NEAR(r.innovation.x(), -0.2, 1e-6);
  EXPECT_NEAR(r.innovation.y(), -0.4, 1e-6);
  for (int j = 0; j < kStates; ++j) EXPECT_NEAR(ekf.error_state()(j), dx_expected(j), 1e-9) << j;
  // The attitude part compared above is no rounding residue: against a 0.5 m position sigma, the
  // lever arm (1.8 m) times the attitude sigma (2-5 deg) explains a few percent of the innovation,
  // a correction of milliradians (7.56e-3 rad, printed), far above the 1e-9 the comparison allows.
  std::printf("attitude correction %.3e rad\n", ekf.error_state().segment<3>(kAtt).norm());
  EXPECT_GT(dx_expected.segment<3>(kAtt).norm(), 1e-4);
  const Mat15 P_expected = (Mat15::Identity() - K * H) * P0;
  EXPECT_LT((ekf.covariance() - P_expected).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT((ekf.covariance().block<3, 3>(kPos, kAtt).cwiseAbs().maxCoeff()), 1e-4);
  // Without the lever arm the same fix leaves the attitude alone.
  EkfOptions no_lever = opt;
  no_lever.lever_arm_b_m.setZero();
  Ekf plain(s, no_lever);
  ASSERT_TRUE(plain.update_position(fix_offset(s, Vector3d(0.2, 0.4, 0.0), sigma_fix_m)).accepted);
  EXPECT_LT(plain.error_state().segment<3>(kAtt).norm(), 1e-15);
}

TEST(EkfUpdate, InnovationGateRejectsAJump) {
  EkfOptions opt;
  opt.imu = ImuErrorModel::from_datasheet(0.2, 0.05, 2.0, 50.0, 3600, 3600);
  opt.innovation_gate_chi2 = 16.27;  // chi-square 3 dof, p = 0.001
  Ekf ekf(start(), opt);
  const UpdateResult r = ekf.update_position(fix_offset(ekf.nav(), Vector3d(50.0, 0.0, 0.0), 0.2));
  EXPECT_FALSE(r.accepted);
  EXPECT_GT(r.nis, 16.27);
  EXPECT_TRUE(ekf.error_state().isZero());
}

TEST(EkfUpdate, NonholonomicJacobianMatchesNumericalDifferentiation) {
  EkfOptions opt;
  opt.imu = ImuErrorModel::from_datasheet(0.2, 0.05, 2.0, 50.0, 3600, 3600);
  NavState s = start();
  s.v_n = Vector3d(8.0, 5.0, 0.3);
  s.q_bn = Quaterniond(dcm_from_euler(Vector3d(0.03, -0.02, 0.6)));
  // v_b as a function of the error state (estimate = truth (+) dx): v_b_hat = C_hat^T v_hat.
  auto vb = [&](const Vec15& dx) {
    const Matrix3d C_hat = quat_from_rotvec(-dx.segment<3>(kAtt)).toRotationMatrix() * s.C_bn();
    return Vector3d(C_hat.transpose() * (s.v_n + dx.segment<3>(kVel)));
  };
  const Matrix3d C_nb = s.C_bn().transpose();
  Eigen::Matrix<double, 2, kStates> H = Eigen::Matrix<double, 2, kStates>::Zero();
  H.block<2, 3>(0, kVel) = C_nb.bottomRows<2>();
  H.block<2, 3>(0, kAtt) = -(C_nb * skew(s.v_n)).bottomRows<2>();
  for (int j = 0; j < kStates; ++j) {
    Vec15 d = Vec15::Zero();
    d(j) = 1e-6;
    const Eigen::Vector2d num = (vb(d) - vb(-d)).tail<2>() / 2e-6;
    EXPECT_NEAR(num(0), H(0, j), 1e-7) << j;
    EXPECT_NEAR(num(1), H(1, j), 1e-7) << j;
  }
  // And the filter's update uses that H: a lateral velocity of 0.5 m/s is pulled towards zero.
  s.v_n += s.C_bn() * Vector3d(0.0, 0.5, 0.0);
  opt.initial.vel_mps = Vector3d::Constant(1.0);
  Ekf ekf(s, opt);
  const UpdateResult r = ekf.update_nonholonomic(0.05, 0.05);
  ASSERT_TRUE(r.accepted);
  ekf.feedback();
  EXPECT_LT(std::abs((ekf.nav().C_bn().transpose() * ekf.nav().v_n).y()), 0.05);
}

// Ekf::update forms the Joseph form by rank-M steps (ekf.cpp). It must equal the textbook
// (I - K H) P (I - K H)' + K R K' for a dense random P and H, for the optimal gain and for a
// consider gain (rows zeroed), where the short form P+ = (I - K H) P would be wrong.
TEST(EkfUpdate, JosephFormByRankStepsEqualsTheDenseFormula) {
  std::srand(11);
  for (int trial = 0; trial < 40; ++trial) {
    EkfOptions opt;
    Ekf ekf(start(), opt);
    const Eigen::Matrix<double, kStates, kStates> L = Mat15::Random();
    const Mat15 P = L * L.transpose() + 0.1 * Mat15::Identity();
    ekf.set_covariance(P);
    const Eigen::Matrix<double, 3, kStates> H = Eigen::Matrix<double, 3, kStates>::Random();
    const Eigen::Vector3d z = Eigen::Vector3d::Random();
    const Eigen::Matrix3d R = Eigen::Vector3d(0.3, 0.5, 0.7).asDiagonal();
    ConsiderStates consider;
    consider.heading = trial % 2 == 1;
    ASSERT_TRUE(ekf.update<3>(H, z, R, 0.0, consider).accepted);
    const Eigen::Matrix3d S = H * P * H.transpose() + R;
    Eigen::Matrix<double, kStates, 3> K = P * H.transpose() * S.inverse();
    consider.apply(K);
    const Mat15 IKH = Mat15::Identity() - K * H;
    const Mat15 want = IKH * P * IKH.transpose() + K * R * K.transpose();
    const double scale = want.cwiseAbs().maxCoeff();
    EXPECT_LT((ekf.covariance() - want).cwiseAbs().maxCoeff(), 1e-12 * scale) << "trial " << trial;
    EXPECT_EQ(ekf.covariance(), ekf.covariance().transpose());
    if (consider.heading) {
      // The short form differs: a test that the consider case is really exercised.
      const Mat15 short_form = IKH * P;
      EXPECT_GT((short_form - want).cwiseAbs().maxCoeff(), 1e-6 * scale);
    }
  }
}
