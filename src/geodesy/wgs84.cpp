#include "geodesy/wgs84.hpp"

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/NormalGravity.hpp>
#include <cmath>

#include "common/units.hpp"

namespace dkf::geodesy {

Radii radii(double lat_rad) {
  const double s = std::sin(lat_rad);
  const double w2 = 1.0 - kE2 * s * s;
  const double w = std::sqrt(w2);
  return {kA_m * (1.0 - kE2) / (w2 * w), kA_m / w};
}

Radii radii_derivative(double lat_rad) {
  const double s = std::sin(lat_rad), c = std::cos(lat_rad);
  const double w2 = 1.0 - kE2 * s * s;
  const double w = std::sqrt(w2);
  return {3.0 * kA_m * (1.0 - kE2) * kE2 * s * c / (w2 * w2 * w), kA_m * kE2 * s * c / (w2 * w)};
}

Vector3d omega_ie_n(double lat_rad) {
  return {kOmegaIe_radps * std::cos(lat_rad), 0.0, -kOmegaIe_radps * std::sin(lat_rad)};
}

Vector3d omega_en_n(double lat_rad, double h_m, const Vector3d& v_n, const Radii& R) {
  const double rn = R.R_N_m + h_m;
  return {v_n.y() / rn, -v_n.x() / (R.R_M_m + h_m), -v_n.y() * std::tan(lat_rad) / rn};
}

Vector3d gravity_n(double lat_rad, double h_m) {
  double gamma_north = 0.0, gamma_up = 0.0;
  GeographicLib::NormalGravity::WGS84().Gravity(lat_rad * units::kRadToDeg, h_m, gamma_north,
                                                gamma_up);
  return {gamma_north, 0.0, -gamma_up};
}

GravityGradient gravity_gradient(double lat_rad, double h_m) {
  // Somigliana: gamma0 = ge (1 + k s^2) / sqrt(1 - e2 s^2), k = (b gp) / (a ge) - 1.
  constexpr double ge = 9.7803253359, gp = 9.8321849378;
  constexpr double b = kA_m * (1.0 - kF);
  constexpr double k = (b * gp) / (kA_m * ge) - 1.0;
  const double s = std::sin(lat_rad), c = std::cos(lat_rad);
  const double w2 = 1.0 - kE2 * s * s;
  const double dgamma0_ds =
      ge * s * (2.0 * k * w2 + (1.0 + k * s * s) * kE2) / (w2 * std::sqrt(w2));
  const double gamma0 = ge * (1.0 + k * s * s) / std::sqrt(w2);
  // Free-air gradient of the down component, -dg/dh = 2 g / R (1 + f + m - 2 f s^2), Groves
  // Eq. 2.139.
  constexpr double m = kOmegaIe_radps * kOmegaIe_radps * kA_m * kA_m * b / 3.986004418e14;
  const double height_factor =
      1.0 - 2.0 * h_m / kA_m * (1.0 + kF + m - 2.0 * kF * s * s) + 3.0 * h_m * h_m / (kA_m * kA_m);
  const double dgd_dlat = dgamma0_ds * c * height_factor + gamma0 * 8.0 * kF * s * c * h_m / kA_m;
  const double dgd_dh =
      -2.0 * gamma0 / kA_m * (1.0 + kF + m - 2.0 * kF * s * s) + 6.0 * gamma0 * h_m / (kA_m * kA_m);
  return {dgd_dlat, dgd_dh, -2.0 * 8.08e-9 * h_m * std::cos(2.0 * lat_rad),
          -8.08e-9 * std::sin(2.0 * lat_rad)};
}

Vector3d geodetic_to_ecef(double lat_rad, double lon_rad, double h_m) {
  Vector3d p;
  GeographicLib::Geocentric::WGS84().Forward(lat_rad * units::kRadToDeg, lon_rad * units::kRadToDeg,
                                             h_m, p.x(), p.y(), p.z());
  return p;
}

Vector3d ecef_to_geodetic(const Vector3d& p_e) {
  double lat = 0.0, lon = 0.0, h = 0.0;
  GeographicLib::Geocentric::WGS84().Reverse(p_e.x(), p_e.y(), p_e.z(), lat, lon, h);
  return {lat * units::kDegToRad, lon * units::kDegToRad, h};
}

Eigen::Matrix3d C_ne(double lat_rad, double lon_rad) {
  const double sl = std::sin(lat_rad), cl = std::cos(lat_rad);
  const double so = std::sin(lon_rad), co = std::cos(lon_rad);
  Eigen::Matrix3d C;
  C << -sl * co, -so, -cl * co,  //
      -sl * so, co, -cl * so,    //
      cl, 0.0, -sl;
  return C;
}

Vector3d ned_offset_exact(double lat_a, double lon_a, double h_a, double lat_b, double lon_b,
                          double h_b) {
  const Vector3d d_e = geodetic_to_ecef(lat_b, lon_b, h_b) - geodetic_to_ecef(lat_a, lon_a, h_a);
  return C_ne(lat_a, lon_a).transpose() * d_e;
}

Vector3d ned_offset_linear(double lat_a, double lon_a, double h_a, double lat_b, double lon_b,
                           double h_b) {
  const Radii R = radii(lat_a);
  return {(lat_b - lat_a) * (R.R_M_m + h_a), (lon_b - lon_a) * (R.R_N_m + h_a) * std::cos(lat_a),
          -(h_b - h_a)};
}

}  // namespace dkf::geodesy
