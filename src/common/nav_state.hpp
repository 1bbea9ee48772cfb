#pragma once
#include "common/rotation.hpp"

namespace dkf {

/// Position, velocity and attitude of the IMU on the WGS-84 ellipsoid.
struct NavState {
  double t_s = 0.0;
  double lat_rad = 0.0;
  double lon_rad = 0.0;
  double h_m = 0.0;
  Vector3d v_n = Vector3d::Zero();             ///< m/s, NED, earth-relative
  Quaterniond q_bn = Quaterniond::Identity();  ///< body (FRD) -> navigation (NED)

  Matrix3d C_bn() const { return q_bn.toRotationMatrix(); }
  Vector3d rpy() const { return euler_from_dcm(C_bn()); }
};

/// Accelerometer and gyroscope biases as the filter estimates them (subtracted from the raw IMU
/// output).
struct ImuBias {
  Vector3d b_acc_b = Vector3d::Zero();   ///< m/s^2
  Vector3d b_gyro_b = Vector3d::Zero();  ///< rad/s
};

}  // namespace dkf
