#pragma once
#include <Eigen/Core>

namespace dkf {

/// One IMU record as a data file gives it. KITTI's OXTS gives instantaneous rates; most logging INS
/// give increments integrated over the interval that ends at t_s. Both are in the body frame (FRD).
struct ImuSample {
  enum class Kind { kRate, kIncrement };
  double t_s = 0.0;
  Kind kind = Kind::kRate;
  Eigen::Vector3d gyro_b = Eigen::Vector3d::Zero();   ///< rad/s (kRate) or rad (kIncrement)
  Eigen::Vector3d accel_b = Eigen::Vector3d::Zero();  ///< m/s^2 (kRate) or m/s (kIncrement)
};

/// Angular and velocity increments over (t_s - dt_s, t_s], the form the mechanization integrates.
struct ImuIncrement {
  double t_s = 0.0;
  double dt_s = 0.0;
  Eigen::Vector3d dtheta_b = Eigen::Vector3d::Zero();  ///< rad
  Eigen::Vector3d dv_b = Eigen::Vector3d::Zero();      ///< m/s
};

/// A GNSS position fix of the antenna, geodetic WGS-84, with its standard deviation per NED axis.
struct GnssFix {
  double t_s = 0.0;
  double lat_rad = 0.0;
  double lon_rad = 0.0;
  double h_m = 0.0;
  Eigen::Vector3d sigma_ned_m = Eigen::Vector3d::Constant(1.0);
  /// Velocity (NED, m/s) when the receiver gives one (Doppler), with its standard deviation; sigma
  /// 0 = none.
  Eigen::Vector3d v_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d sigma_v_mps = Eigen::Vector3d::Zero();
  bool has_velocity() const { return sigma_v_mps.minCoeff() > 0.0; }
  /// The receiver's solution quality where the format has one (RTKLIB's Q: 1 fix, 2 float, 3
  /// SBAS, 4 DGPS, 5 single, 6 PPP); 0: not given.
  int quality = 0;
};

}  // namespace dkf
