// The vehicle-frame velocity pseudo-measurement and the stop updates: their Jacobians against
// central differences of the measurement model under the error-state convention of
// filter/error_state.hpp (estimate minus truth), and what each update does to a filter.
#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "common/units.hpp"
#include "filter/ekf.hpp"
#include "filter/vehicle_measurement.hpp"
#include "geodesy/wgs84.hpp"

using namespace dkf;
using namespace dkf::filter;

namespace {

NavState moving_state() {
  NavState s;
  s.lat_rad = 49.01 * units::kDegToRad;
  s.lon_rad = 8.43 * units::kDegToRad;
  s.h_m = 115.0;
  s.v_n = Vector3d(9.0, -4.0, 0.3);
  s.q_bn = Quaterniond(dcm_from_euler(Vector3d(0.04, -0.03, 2.4)));
  return s;
}

/// The estimate that carries error dx relative to `truth` (position and bias blocks as
/// filter/error_state.hpp defines them).
NavState perturbed(const NavState& truth, const Vec15& dx) {
  NavState s = truth;
  const geodesy::Radii R = geodesy::radii(truth.lat_rad);
  s.lat_rad += dx(kPos) / (R.R_M_m + truth.h_m);
  s.lon_rad += dx(kPos + 1) / ((R.R_N_m + truth.h_m) * std::cos(truth.lat_rad));
  s.h_m -= dx(kPos + 2);
  s.v_n += dx.segment<3>(kVel);
  // C_hat_bn = (I - [dtheta x]) C_bn, i.e. exp(-[dtheta x]) C_bn to first order.
  s.q_bn = (quat_from_rotvec(-dx.segment<3>(kAtt)) * truth.q_bn).normalized();
  return s;
}

VehicleFrame tilted_frame() {
  VehicleFrame vf;
  vf.C_bv = dcm_from_euler(Vector3d(0.01, 0.03, -0.02)).transpose();
  vf.lever_b_m = Vector3d(-1.2, 0.3, 0.9);
  return vf;
}

}  // namespace

TEST(VehicleMeasurement, JacobianMatchesCentralDifferences) {
  const NavState truth = moving_state();
  const Vector3d omega_true(0.02, -0.05, 0.3);
  const VehicleFrame vf = tilted_frame();
  const VehicleVelocity at_truth = vehicle_velocity(truth, omega_true, vf);
  Eigen::Matrix<double, 3, kStates> num = Eigen::Matrix<double, 3, kStates>::Zero();
  const double h = 1e-6;
  for (int j = 0; j < kStates; ++j) {
    if (j >= kBa && j < kBg) continue;  // the accelerometer bias does not enter
    Vec15 dx = Vec15::Zero();
    dx(j) = h;
    // The gyro bias error db = b_hat - b lowers the corrected rate: omega_hat = omega - db.
    const Vector3d om_p = omega_true - dx.segment<3>(kBg), om_m = omega_true + dx.segment<3>(kBg);
    const Vector3d vp = vehicle_velocity(perturbed(truth, dx), om_p, vf).v_v_mps;
    const Vector3d vm = vehicle_velocity(perturbed(truth, -dx), om_m, vf).v_v_mps;
    num.col(j) = (vp - vm) / (2.0 * h);
  }
  const double scale = at_truth.H.cwiseAbs().maxCoeff();
  EXPECT_GT(scale, 1.0);
  EXPECT_LT((num - at_truth.H).cwiseAbs().maxCoeff(), 1e-6 * scale) << "analytic\n"
                                                                    << at_truth.H << "\nnumerical\n"
                                                                    << num;
  // Position does not enter; the lever arm is what couples the gyro bias.
  EXPECT_EQ((at_truth.H.block<3, 3>(0, kPos).norm()), 0.0);
  EXPECT_GT((at_truth.H.block<3, 3>(0, kBg).norm()), 0.5);
}

TEST(VehicleMeasurement, IdentityFrameIsTheClassicalConstraint) {
  // With the IMU's axes as the car's and no lever arm, axes 1 and 2 are C_nb v_n's y and z.
  const NavState s = moving_state();
  const VehicleVelocity v = vehicle_velocity(s, Vector3d(0.1, 0.2, 0.3), VehicleFrame{});
  const Vector3d v_b = s.C_bn().transpose() * s.v_n;
  EXPECT_NEAR((v.v_v_mps - v_b).norm(), 0.0, 1e-12);
}

TEST(VehicleMeasurement, ForwardSpeedUpdatePullsTheSpeedAndLeavesPositionAlone) {
  EkfOptions opt;
  opt.imu = ImuErrorModel::from_datasheet(0.2, 0.05, 2.0, 50.0, 3600, 3600);
  opt.initial.vel_mps = Vector3d::Constant(1.0);
  NavState s = moving_state();
  Ekf ekf(s, opt);
  const double speed = s.v_n.norm();
  const VehicleFrame vf;
  // A speed 0.8 m/s higher than the INS's, along the body x axis as the INS has it.
  const double v_x_ins = (s.C_bn().transpose() * s.v_n).x();
  const UpdateResult r = ekf.update_vehicle_velocity<1>(
      vf, {0}, Eigen::Matrix<double, 1, 1>(v_x_ins + 0.8), Eigen::Matrix<double, 1, 1>(0.1));
  ASSERT_TRUE(r.accepted);
  EXPECT_NEAR(r.innovation.x(), -0.8, 1e-9);
  ekf.feedback();
  const double v_x_after = (ekf.nav().C_bn().transpose() * ekf.nav().v_n).x();
  EXPECT_GT(v_x_after - v_x_ins, 0.6);  // sigma 0.1 against a prior of ~1: most of the way
  EXPECT_LT(v_x_after - v_x_ins, 0.8);
  // No correlation yet between position and velocity: the position stays where it was.
  EXPECT_NEAR(ekf.nav().lat_rad, s.lat_rad, 1e-12);
  EXPECT_NEAR(ekf.nav().v_n.norm(), speed, 0.8);
}

TEST(VehicleMeasurement, ZeroRateUpdateEstimatesTheGyroBias) {
  EkfOptions opt;
  opt.imu = ImuErrorModel::from_datasheet(0.2, 0.05, 50.0, 50.0, 3600, 3600);
  NavState s = moving_state();
  s.v_n.setZero();
  Ekf ekf(s, opt);
  // A still IMU whose gyro reads the earth rate plus a bias of 0.01 rad/s on z.
  const Vector3d bias(0.0, 0.0, 0.01);
  const Vector3d omega_ie_b = s.C_bn().transpose() * geodesy::omega_ie_n(s.lat_rad);
  ImuIncrement inc;
  inc.dt_s = 0.01;
  inc.t_s = 0.01;
  inc.dtheta_b = (omega_ie_b + bias) * inc.dt_s;
  inc.dv_b = -(s.C_bn().transpose() * geodesy::gravity_n(s.lat_rad, s.h_m)) * inc.dt_s;
  ekf.predict(inc);
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(ekf.update_zero_rate(1e-4).accepted);
    ASSERT_TRUE(ekf.update_zero_velocity(0.01).accepted);
    ekf.feedback();
  }
  // The bias estimate takes up the offset (the corrected rate of the last epoch is fixed, so
  // repeated updates converge on it).
  EXPECT_NEAR(ekf.bias().b_gyro_b.z(), 0.01, 5e-4);
  EXPECT_LT(ekf.nav().v_n.norm(), 0.01);
}

// The consider updates (filter/consider_states.hpp) against the dense formulas: the gain of the
// ordinary update with the rows of the states left out zeroed, the Joseph form for that gain. With
// position correlated with velocity and the lateral velocity with the yaw, the ordinary update
// moves the position and the heading and the consider updates do not; their covariance is larger
// (they use less of the measurement) yet symmetric and positive definite.
TEST(VehicleMeasurement, ConsiderUpdatesLeaveTheirStatesAndKeepTheJosephCovariance) {
  EkfOptions opt;
  opt.imu = ImuErrorModel::from_datasheet(0.2, 0.05, 2.0, 50.0, 3600, 3600);
  const NavState s = moving_state();
  Mat15 A = Mat15::Identity();
  for (int i = 0; i < 3; ++i) A(kPos + i, kVel + i) = 0.8;  // position correlated with velocity
  A(kVel + 1, kAtt + 2) = 0.3;
  A(kAtt + 2, kBg + 2) = 0.5;  // the yaw with the z gyro bias
  Vec15 d;
  d << 1.0, 1.0, 1.5, 0.3, 0.3, 0.2, 0.01, 0.01, 0.03, 1e-3, 1e-3, 1e-3, 1e-5, 1e-5, 1e-4;
  const Mat15 P0 = A * d.cwiseAbs2().asDiagonal() * A.transpose();
  const VehicleFrame vf = tilted_frame();
  const Eigen::Vector2d sigma(0.05, 0.1);
  const Eigen::Vector2d v_meas(0.4, -0.2);  // lateral and vertical velocity "measured"
  Ekf plain(s, opt);
  plain.set_covariance(P0);
  ASSERT_TRUE(plain.update_vehicle_velocity<2>(vf, {1, 2}, v_meas, sigma).accepted);

  const VehicleVelocity pred = vehicle_velocity(s, Vector3d::Zero(), vf);
  Eigen::Matrix<double, 2, kStates> H;
  H << pred.H.row(1), pred.H.row(2);
  const Eigen::Vector2d z(pred.v_v_mps(1) - v_meas(0), pred.v_v_mps(2) - v_meas(1));
  const Eigen::Matrix2d R = sigma.cwiseAbs2().asDiagonal();
  const Eigen::Matrix2d S = H * P0 * H.transpose() + R;
  const Eigen::Matrix<double, kStates, 2> K0 = P0 * H.transpose() * S.inverse();
  // The ordinary update does move the position and the heading.
  ASSERT_GT(K0.middleRows<3>(kPos).norm(), 1e-3);
  ASSERT_GT(std::abs(K0(kAtt + 2, 0)), 1e-4);
  ASSERT_GT(std::abs(plain.error_state()(kAtt + 2)), 1e-5);

  const std::vector<int> position{kPos, kPos + 1, kPos + 2}, heading{kAtt + 2, kBg + 2};
  for (const auto& [c, left] :
       {std::make_pair(ConsiderStates{true, false}, position),
        std::make_pair(ConsiderStates{false, true}, heading),
        std::make_pair(ConsiderStates{true, true},
                       std::vector<int>{kPos, kPos + 1, kPos + 2, kAtt + 2, kBg + 2})}) {
    Ekf consider(s, opt);
    consider.set_covariance(P0);
    ASSERT_TRUE(consider.update_vehicle_velocity<2>(vf, {1, 2}, v_meas, sigma, 0.0, c).accepted);
    Eigen::Matrix<double, kStates, 2> K = K0;
    for (int i : left) K.row(i).setZero();
    const Mat15 IKH = Mat15::Identity() - K * H;
    const Mat15 P1 = IKH * P0 * IKH.transpose() + K * R * K.transpose();
    EXPECT_LT((consider.covariance() - P1).cwiseAbs().maxCoeff(), 1e-12 * P1.cwiseAbs().maxCoeff());
    EXPECT_LT((consider.error_state() - K * z).norm(), 1e-12);
    for (int i : left) EXPECT_EQ(consider.error_state()(i), 0.0) << i;
    // What is not left out is corrected as the gain says: the velocity always.
    EXPECT_GT(consider.error_state().segment<3>(kVel).norm(), 1e-4);
    EXPECT_LT((consider.covariance() - consider.covariance().transpose()).norm(), 1e-15);
    EXPECT_EQ(Eigen::LLT<Mat15>(consider.covariance()).info(), Eigen::Success);
    // It uses less of the measurement: every variance at least the ordinary update's.
    EXPECT_TRUE(((consider.covariance() - plain.covariance()).diagonal().array() >= -1e-15).all());
  }
}

#include "filter/heading_measurement.hpp"

// The heading oracle's measurement (eval/reference_motion.hpp): the yaw's Jacobian against central
// differences, on a tilted state where the roll and pitch terms matter; a heading update pulls the
// yaw to the measurement.
TEST(HeadingMeasurement, JacobianMatchesCentralDifferences) {
  NavState truth = moving_state();
  truth.q_bn = Quaterniond(dcm_from_euler(Vector3d(0.25, -0.35, 2.4)));
  const Heading at_truth = heading(truth);
  Eigen::Matrix<double, 1, kStates> num = Eigen::Matrix<double, 1, kStates>::Zero();
  const double h = 1e-6;
  for (int j = 0; j < kStates; ++j) {
    Vec15 dx = Vec15::Zero();
    dx(j) = h;
    num(j) =
        wrap_pi(heading(perturbed(truth, dx)).yaw_rad - heading(perturbed(truth, -dx)).yaw_rad) /
        (2.0 * h);
  }
  EXPECT_NEAR(at_truth.yaw_rad, 2.4, 1e-12);
  EXPECT_LT((num - at_truth.H).cwiseAbs().maxCoeff(), 1e-7) << at_truth.H << "\n" << num;
  // Tilted, the north and east components enter (level, only -dtheta_D would).
  EXPECT_GT(std::abs(at_truth.H(kAtt)) + std::abs(at_truth.H(kAtt + 1)), 0.1);
}

TEST(HeadingMeasurement, UpdatePullsTheYawToTheMeasurement) {
  EkfOptions opt;
  opt.imu = ImuErrorModel::from_datasheet(0.2, 0.05, 2.0, 50.0, 3600, 3600);
  opt.initial.att_rad = Vector3d(0.01, 0.01, 0.1);
  const NavState s = moving_state();
  Ekf ekf(s, opt);
  const double yaw0 = s.rpy().z();
  const UpdateResult r = ekf.update_heading(yaw0 + 0.05, 1e-3);
  ASSERT_TRUE(r.accepted);
  EXPECT_NEAR(r.innovation.x(), -0.05, 1e-12);
  ekf.feedback();
  // Sigma 1 mrad against a prior of 0.1 rad: to within 1 % of the way (and the first-order model).
  EXPECT_NEAR(ekf.nav().rpy().z(), yaw0 + 0.05, 5e-4);
}
