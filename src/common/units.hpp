#pragma once
// Unit conversions for the units inertial navigation specifications use.
#include <cmath>

namespace dkf::units {

inline constexpr double kDegToRad = M_PI / 180.0;
inline constexpr double kRadToDeg = 180.0 / M_PI;
inline constexpr double kSecondsPerHour = 3600.0;
inline constexpr double kMilliGalToMps2 = 1e-5;        // 1 Gal = 1 cm/s^2
inline constexpr double kKnotToMps = 1852.0 / 3600.0;  // 1 knot = 1 nautical mile (1852 m) per hour
inline constexpr double kStandardGravity = 9.80665;

/// Gyro bias: deg/h -> rad/s.
inline constexpr double deg_per_h(double v) {
  return v * kDegToRad / kSecondsPerHour;
}
/// Angle random walk: deg/sqrt(h) -> rad/sqrt(s) (white rate-noise density).
inline double deg_per_sqrt_h(double v) {
  return v * kDegToRad / std::sqrt(kSecondsPerHour);
}
/// Velocity random walk: m/s/sqrt(h) -> m/s/sqrt(s) (white specific-force noise density).
inline double mps_per_sqrt_h(double v) {
  return v / std::sqrt(kSecondsPerHour);
}
/// Accelerometer bias: mGal -> m/s^2.
inline constexpr double mgal(double v) {
  return v * kMilliGalToMps2;
}

}  // namespace dkf::units
