// Training targets of the motion model: the vehicle frame recovered from a reference whose IMU is
// turned in the car, the constrained point recovered from an IMU behind it, targets in that frame
// and at that point, stops, and segments split at data gaps.
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.hpp"
#include "motion/motion_data.hpp"

using namespace dkf;
using namespace dkf::motion;

namespace {

/// A car driving a slow S-curve at 8 m/s with the IMU yawed by 2 deg and pitched by -1.5 deg
/// in it, stopping for 3 s in the middle; 100 Hz, no errors. The IMU sits behind_m behind the
/// point of the car that does not slip (its lateral velocity is zero), so in the turns the IMU
/// itself moves sideways.
Dataset turned_imu_drive(const Eigen::Matrix3d& C_vb /* vehicle -> IMU body */,
                         double behind_m = 0.0, double velocity_lag_s = 0.0) {
  Dataset ds;
  ds.name = "synthetic";
  for (int i = 0; i < 3000; ++i) {
    const double t = i * 0.01;
    const bool stopped = t > 12.0 && t < 15.0;
    const double speed = stopped ? 0.0 : 8.0;
    const double heading = 0.3 * std::sin(0.2 * t);
    const double yaw_rate = 0.06 * std::cos(0.2 * t);
    const Eigen::Matrix3d C_vn = dcm_from_euler(Eigen::Vector3d(0.0, 0.02, heading));
    NavState s;
    s.t_s = t;
    s.lat_rad = 0.8;
    // v_imu = v_point - omega x r, r = (behind_m, 0, 0) from the IMU to the point (vehicle axes).
    // A reference whose velocity lags its attitude: the velocity of velocity_lag_s before.
    const Eigen::Matrix3d C_vn_late =
        dcm_from_euler(Eigen::Vector3d(0.0, 0.02, 0.3 * std::sin(0.2 * (t - velocity_lag_s))));
    s.v_n = C_vn_late * Eigen::Vector3d(speed, -yaw_rate * behind_m, 0.0);
    s.q_bn = Quaterniond(C_vn * C_vb.transpose());
    ds.reference.push_back(s);
    ImuSample m;
    m.t_s = t;
    m.gyro_b = C_vb * Eigen::Vector3d(0.0, 0.0, yaw_rate);
    m.accel_b = Eigen::Vector3d(0.0, 0.0, -9.81);
    ds.imu.push_back(m);
  }
  return ds;
}

}  // namespace

TEST(MotionData, RecoversTheImuRotationInTheVehicle) {
  const Eigen::Matrix3d C_vb = dcm_from_euler(Eigen::Vector3d(0.0, -1.5, 2.0) * M_PI / 180.0);
  const Dataset ds = turned_imu_drive(C_vb);
  const Eigen::Matrix3d C_bv = estimate_C_bv({&ds});
  // The forward axis is recovered (roll about it is not observable from velocity).
  const Eigen::Vector3d fwd_b = C_bv.transpose() * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d truth_b = C_vb * Eigen::Vector3d::UnitX();
  EXPECT_LT(std::acos(std::min(1.0, fwd_b.dot(truth_b))), 1e-6);
  // Targets in that frame: no lateral or vertical velocity anywhere, the speed forward.
  filter::VehicleFrame vf;
  vf.C_bv = C_bv;
  const MotionData md = build_motion_data(ds, ds.imu, vf, {});
  ASSERT_EQ(md.segments.size(), 1u);
  double max_lat = 0.0;
  int stops = 0;
  for (std::size_t i = 0; i < md.segments[0].y.size(); ++i) {
    const HeadTarget& t = md.segments[0].y[i];
    ASSERT_TRUE(md.segments[0].valid[i]);
    max_lat = std::max({max_lat, std::abs(t.v_lat_mps), std::abs(t.v_up_mps)});
    if (t.stationary > 0.5) {
      ++stops;
      EXPECT_NEAR(t.v_fwd_mps, 0.0, 1e-9);
    } else {
      EXPECT_NEAR(t.v_fwd_mps, 8.0, 1e-6);
    }
  }
  EXPECT_LT(max_lat, 1e-6);
  EXPECT_NEAR(stops, 300, 2);
  // With the IMU's own axes the lateral velocity is the yaw offset's share of the speed.
  const MotionData raw = build_motion_data(ds, ds.imu, filter::VehicleFrame{}, {});
  EXPECT_NEAR(std::abs(raw.segments[0].y[0].v_lat_mps), 8.0 * std::sin(2.0 * M_PI / 180.0), 0.01);
}

TEST(MotionData, RecoversThePointThatDoesNotSlipAndTakesTheTargetsThere) {
  const Eigen::Matrix3d C_vb = dcm_from_euler(Eigen::Vector3d(0.0, -1.5, 2.0) * M_PI / 180.0);
  const Dataset ds = turned_imu_drive(C_vb, 0.7);
  const Eigen::Matrix3d C_bv = C_vb.transpose();
  EXPECT_NEAR(estimate_forward_lever_m({{&ds, &ds.imu}}, C_bv), 0.7, 1e-9);
  // At the IMU, the turns show as lateral velocity (yaw rate x 0.7 m, up to 0.042 m/s) ...
  filter::VehicleFrame vf;
  vf.C_bv = C_bv;
  const auto max_lateral = [](const MotionData& md) {
    double m = 0.0;
    for (const HeadTarget& t : md.segments.at(0).y)
      m = std::max({m, std::abs(t.v_lat_mps), std::abs(t.v_up_mps)});
    return m;
  };
  EXPECT_NEAR(max_lateral(build_motion_data(ds, ds.imu, vf, {})), 0.06 * 0.7, 1e-4);
  // ... and at the point, none.
  vf.lever_b_m = C_vb * Eigen::Vector3d(0.7, 0.0, 0.0);
  EXPECT_LT(max_lateral(build_motion_data(ds, ds.imu, vf, {})), 1e-9);
  // An IMU at the point: no offset.
  const Dataset at_point = turned_imu_drive(C_vb);
  EXPECT_NEAR(estimate_forward_lever_m({{&at_point, &at_point.imu}}, C_bv), 0.0, 1e-9);
}

TEST(MotionData, FindsAReferenceWhoseVelocityLagsItsAttitudeAndTakesTheTargetsWithout) {
  const Dataset ds = turned_imu_drive(Eigen::Matrix3d::Identity(), 0.0, 0.1);
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  EXPECT_NEAR(estimate_attitude_lead_s({&ds}, I), 0.1, 1e-9);
  const Dataset consistent = turned_imu_drive(I);
  EXPECT_NEAR(estimate_attitude_lead_s({&consistent}, I), 0.0, 1e-9);
  const auto max_lateral = [](const MotionData& md) {
    double m = 0.0;
    for (std::size_t i = 0; i < md.segments.at(0).y.size(); ++i)
      if (md.segments[0].valid[i]) m = std::max(m, std::abs(md.segments[0].y[i].v_lat_mps));
    return m;
  };
  // The lag shows as lateral velocity (8 m/s x 0.06 rad/s x 0.1 s, up to 0.048 m/s) ...
  EXPECT_NEAR(max_lateral(build_motion_data(ds, ds.imu, filter::VehicleFrame{}, {})), 0.048, 2e-3);
  // ... and with the attitude taken 0.1 s earlier it is gone (records before the reference's
  // first 0.1 s have no attitude and are not scored).
  MotionDataOptions o;
  o.attitude_lead_s = 0.1;
  const MotionData md = build_motion_data(ds, ds.imu, filter::VehicleFrame{}, o);
  EXPECT_LT(max_lateral(md), 1e-6);
  EXPECT_EQ(md.valid_records(), md.records() - 10);
}

TEST(MotionData, SplitsAtGapsAndMarksRecordsWithoutReference) {
  Dataset ds = turned_imu_drive(Eigen::Matrix3d::Identity());
  // A 1 s hole in the IMU and a reference that ends early.
  ds.imu.erase(ds.imu.begin() + 1000, ds.imu.begin() + 1100);
  ds.reference.resize(2500);
  MotionDataOptions o;
  o.max_gap_s = 0.25;
  const MotionData md = build_motion_data(ds, ds.imu, filter::VehicleFrame{}, o);
  ASSERT_EQ(md.segments.size(), 2u);
  EXPECT_EQ(md.segments[0].y.size(), 1000u);
  EXPECT_EQ(md.records(), 2900u);
  EXPECT_NEAR(static_cast<double>(md.valid_records()), 2400.0, 2.0);
  EXPECT_NEAR(md.median_dt_s, 0.01, 1e-9);
}

TEST(MotionData, RefusesAReferenceWithoutAttitude) {
  Dataset ds = turned_imu_drive(Eigen::Matrix3d::Identity());
  ds.reference_has_attitude = false;
  EXPECT_THROW(build_motion_data(ds, ds.imu, filter::VehicleFrame{}, {}), InputError);
  Dataset still;
  still.reference.resize(10);
  EXPECT_THROW(estimate_C_bv({&still}), InputError);
  // Without a turn (or without motion) the offset of the point cannot be told.
  Dataset straight = turned_imu_drive(Eigen::Matrix3d::Identity());
  for (ImuSample& m : straight.imu) m.gyro_b.setZero();
  EXPECT_THROW(estimate_forward_lever_m({{&straight, &straight.imu}}, Eigen::Matrix3d::Identity()),
               InputError);
  EXPECT_THROW(estimate_forward_lever_m({{&still, &still.imu}}, Eigen::Matrix3d::Identity()),
               InputError);
  // Nor the reference's attitude lead without a moving reference (an empty one included).
  const Dataset empty;
  EXPECT_THROW(estimate_attitude_lead_s({&still}, Eigen::Matrix3d::Identity()), InputError);
  EXPECT_THROW(estimate_attitude_lead_s({&empty}, Eigen::Matrix3d::Identity()), InputError);
}
