#pragma once
// Attitude helpers. Conventions used throughout dkf:
//   n: local-level navigation frame, north-east-down (NED).
//   b: body frame, front-right-down (FRD).
//   C_bn rotates a body vector into n: v_n = C_bn * v_b; q_bn is the same rotation as a unit
//   quaternion. Euler angles (roll, pitch, yaw) are the aerospace z-y-x sequence: C_bn = Rz(yaw) *
//   Ry(pitch) * Rx(roll) (Titterton & Weston, Strapdown Inertial Navigation Technology, 2nd ed.,
//   Eq. 3.47).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dkf {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

/// Cross-product matrix: skew(a) * b == a.cross(b).
inline Matrix3d skew(const Vector3d& a) {
  Matrix3d S;
  S << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return S;
}

/// Quaternion of a rotation vector (axis * angle, rad), exact for any angle.
inline Quaterniond quat_from_rotvec(const Vector3d& phi) {
  const double angle = phi.norm();
  if (angle < 1e-8) {
    // Second-order series keeps the small-angle case accurate to double precision.
    const double half_sq = 0.25 * angle * angle;
    Quaterniond q(1.0 - 0.5 * half_sq, 0.5 * phi.x(), 0.5 * phi.y(), 0.5 * phi.z());
    return q.normalized();
  }
  const double half = 0.5 * angle;
  const double s = std::sin(half) / angle;
  return Quaterniond(std::cos(half), s * phi.x(), s * phi.y(), s * phi.z());
}

/// Rotation vector of a unit quaternion (inverse of quat_from_rotvec), angle in [0, pi].
inline Vector3d rotvec_from_quat(Quaterniond q) {
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;
  return 2.0 * std::atan2(s, q.w()) * v / s;
}

/// C_bn from roll, pitch, yaw (rad), z-y-x sequence.
inline Matrix3d dcm_from_euler(const Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vector3d::UnitX()))
      .toRotationMatrix();
}

/// Roll, pitch, yaw (rad) of C_bn; yaw in (-pi, pi]. Pitch is clamped at +-90 deg.
inline Vector3d euler_from_dcm(const Matrix3d& C_bn) {
  const double s = std::clamp(-C_bn(2, 0), -1.0, 1.0);
  return Vector3d(std::atan2(C_bn(2, 1), C_bn(2, 2)), std::asin(s),
                  std::atan2(C_bn(1, 0), C_bn(0, 0)));
}

/// Wraps an angle to (-pi, pi].
inline double wrap_pi(double a) {
  constexpr double kTwoPi = 6.283185307179586476925;
  a = std::fmod(a + M_PI, kTwoPi);
  if (a <= 0.0) a += kTwoPi;
  return a - M_PI;
}

}  // namespace dkf
