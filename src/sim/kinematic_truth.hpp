#pragma once
// Exact truth and error-free IMU output for a trajectory given by its kinematics.
//
// A trajectory is described by the earth-relative velocity v_n(t), its derivative a_n(t), the
// attitude (roll, pitch, yaw)(t) and the Euler-angle rates. Position follows from integrating v_n
// on the ellipsoid. The IMU output is the inverse of the mechanization equations (Titterton &
// Weston 2004, Eqs. 3.50, 3.52 and 3.69):
//   omega_ib_b = omega_nb_b + C_nb (omega_ie_n + omega_en_n)
//   f_b        = C_nb (a_n - g_n + (2 omega_ie_n + omega_en_n) x v_n)
// Increments are integrals of these over each sample interval (3-point Gauss-Legendre quadrature,
// exact for polynomials of degree 5), so a correct mechanization integrates them back to the truth.
#include <functional>
#include <vector>

#include "common/imu_sample.hpp"
#include "common/nav_state.hpp"

namespace dkf::sim {

struct Kinematics {
  Vector3d v_n = Vector3d::Zero();       ///< m/s, NED
  Vector3d a_n = Vector3d::Zero();       ///< dv_n/dt, m/s^2
  Vector3d rpy = Vector3d::Zero();       ///< rad
  Vector3d rpy_rate = Vector3d::Zero();  ///< d(rpy)/dt, rad/s
};
using KinematicsFn = std::function<Kinematics(double t_s)>;

struct ImuTruth {
  Vector3d omega_ib_b;  ///< rad/s
  Vector3d f_b;         ///< m/s^2
};

/// IMU output at one instant, for a given position and kinematic state.
ImuTruth imu_from_kinematics(double lat_rad, double h_m, const Kinematics& k);

struct TruthRun {
  std::vector<NavState> truth;  ///< at t = 0, dt, 2 dt, ...
  std::vector<ImuSample>
      increments;                ///< kIncrement records closing each interval (truth.size() - 1)
  std::vector<ImuSample> rates;  ///< kRate records at each truth epoch (truth.size())
};

/// Integrates the trajectory from (lat0, lon0, h0) at t = 0 for duration_s at rate_hz.
TruthRun generate_truth(const KinematicsFn& kin, double lat0_rad, double lon0_rad, double h0_m,
                        double duration_s, double rate_hz);

}  // namespace dkf::sim
