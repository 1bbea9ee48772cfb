#pragma once
// The 15-state error vector of the paper's Appendix A (Eq. A1), in this order:
//   dp (NED position error, m), dv (NED velocity error, m/s), dtheta (attitude error, rad),
//   b_acc (accelerometer bias error, m/s^2), b_gyro (gyroscope bias error, rad/s).
// Every error is "estimate minus truth":
//   dp      D (p_hat - p), with D the curvilinear-to-metres map of Eq. A2
//           (R_M + h, (R_N + h) cos(lat), -1)
//   dv      v_hat_n - v_n
//   dtheta  C_hat_bn = (I - [dtheta x]) C_bn (the phi-angle error of Shin 2001, resolved in n)
//   db      b_hat - b, where the IMU outputs f~ = f + b_acc + w_a and w~ = w + b_gyro + w_g
#include <Eigen/Core>

namespace dkf::filter {

inline constexpr int kStates = 15;
inline constexpr int kPos = 0;
inline constexpr int kVel = 3;
inline constexpr int kAtt = 6;
inline constexpr int kBa = 9;
inline constexpr int kBg = 12;

using Vec15 = Eigen::Matrix<double, kStates, 1>;
using Mat15 = Eigen::Matrix<double, kStates, kStates>;

}  // namespace dkf::filter
