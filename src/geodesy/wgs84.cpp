#include "geodesy/wgs84.hpp"

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/NormalGravity.hpp>
#include <cmath>

#include "common/units.hpp"

namespace dkf::geodesy {

Radii radii(const LatitudeTrig& lat) {
  const double s = lat.sin_lat;
  const double w2 = 1.0 - kE2 * s * s;
  const double w = std::sqrt(w2);
  return {kA_m * (1.0 - kE2) / (w2 * w), kA_m / w};
}

Radii radii_derivative(const LatitudeTrig& lat) {
  const double s = lat.sin_lat, c = lat.cos_lat;
  const double w2 = 1.0 - kE2 * s * s;
  const double w = std::sqrt(w2);
  return {3.0 * kA_m * (1.0 - kE2) * kE2 * s * c / (w2 * w2 * w), kA_m * kE2 * s * c / (w2 * w)};
}

Vector3d omega_ie_n(const LatitudeTrig& lat) {
  return {kOmegaIe_radps * lat.cos_lat, 0.0, -kOmegaIe_radps * lat.sin_lat};
}

Vector3d omega_en_n(const LatitudeTrig& lat, double h_m, const Vector3d& v_n, const Radii& R) {
  const double rn = R.R_N_m + h_m;
  return {v_n.y() / rn, -v_n.x() / (R.R_M_m + h_m), -v_n.y() * lat.tan_lat() / rn};
}

Vector3d gravity_n(double lat_rad, double h_m) {
  double gamma_north = 0.0, gamma_up = 0.0;
  GeographicLib::NormalGravity::WGS84().Gravity(lat_rad * units::kRadToDeg, h_m, gamma_north,
                                                gamma_up);
  return {gamma_north, 0.0, -gamma_up};
}

namespace {

// WGS-84 as GeographicLib's NormalGravity::WGS84() defines it (the defining constants of NIMA
// TR8350.2: GM and omega; a and f as kA_m, kF).
constexpr double kGM_m3ps2 = 3.986004418e14;
constexpr double kOmegaWgs84_radps = 7.292115e-5;

// The functions q(u) and q'(u) of Heiskanen & Moritz (chapter 2), as power series in
// x = E / u: q = x^3 sum_m c_m x^(2m-2) with c_m = (-1)^(m+1) 2m / ((2m+1)(2m+3)), and
// q' = x^2 sum_m d_m x^(2m-2) with d_m = (-1)^(m+1) 6 / ((2m+1)(2m+3)), m >= 1. The closed forms
// (1 + 3 u^2/E^2) atan(E/u) - 3 u/E and the like lose four digits to cancellation near the
// ellipsoid (x = 0.082); ten terms of the series are exact to rounding there (x^20 < 1e-21).
constexpr int kTerms = 10;
constexpr double series(double y, bool prime) {
  double sum = 0.0;
  for (int m = kTerms; m >= 1; --m) {
    const double sign = m % 2 ? 1.0 : -1.0;
    const double den = (2.0 * m + 1.0) * (2.0 * m + 3.0);
    sum = sign * (prime ? 6.0 : 2.0 * m) / den + y * sum;
  }
  return sum;
}

struct EllipsoidalConstants {
  double E2;        ///< linear eccentricity squared, a^2 - b^2
  double E;         ///< linear eccentricity
  double inv_q0;    ///< 1 / q(b)
  double omega2a2;  ///< omega^2 a^2
};

EllipsoidalConstants ellipsoidal_constants() {
  const double b = kA_m * (1.0 - kF);
  EllipsoidalConstants k{};
  k.E2 = (kA_m - b) * (kA_m + b);
  k.E = std::sqrt(k.E2);
  const double x0 = k.E / b;
  k.inv_q0 = 1.0 / (x0 * x0 * x0 * series(x0 * x0, false));
  k.omega2a2 = kOmegaWgs84_radps * kOmegaWgs84_radps * kA_m * kA_m;
  return k;
}

const EllipsoidalConstants kEll = ellipsoidal_constants();

}  // namespace

Vector3d normal_gravity_n(const LatitudeTrig& lat, double h_m) {
  const double s = lat.sin_lat, c = lat.cos_lat;
  constexpr double w2 = kOmegaWgs84_radps * kOmegaWgs84_radps;
  // Distance from the axis and height above the equator plane (the meridian plane's coordinates).
  const double N = kA_m / std::sqrt(1.0 - kE2 * s * s);
  const double rho = (N + h_m) * c, z = (N * (1.0 - kE2) + h_m) * s;
  // Ellipsoidal-harmonic coordinates: rho = sqrt(u^2 + E^2) cos(beta), z = u sin(beta).
  const double D = rho * rho + z * z - kEll.E2;
  const double u2 = 0.5 * (D + std::sqrt(D * D + 4.0 * kEll.E2 * z * z));
  const double u = std::sqrt(u2), v2 = u2 + kEll.E2, v = std::sqrt(v2);
  const double cb_ = u * rho, sb_ = z * v, nb = 1.0 / std::sqrt(cb_ * cb_ + sb_ * sb_);
  const double cb = cb_ * nb, sb = sb_ * nb;
  const double x = kEll.E / u, y = x * x;
  const double q_q0 = x * y * series(y, false) * kEll.inv_q0;
  const double qp_q0 = y * series(y, true) * kEll.inv_q0;
  // 1 / w, w = sqrt((u^2 + E^2 sin^2 beta) / (u^2 + E^2)): the scale of the coordinate lines.
  const double iw = std::sqrt(v2 / (u2 + kEll.E2 * sb * sb));
  // Gravity along the u and beta lines: the gradient of the normal potential U = GM/E atan(E/u) +
  // omega^2 a^2 q/q0 (sin^2 beta - 1/3) / 2 + omega^2 (u^2 + E^2) cos^2 beta / 2.
  const double g_u =
      iw * (-kGM_m3ps2 / v2 - kEll.omega2a2 * kEll.E / v2 * qp_q0 * (0.5 * sb * sb - 1.0 / 6.0) +
            w2 * u * cb * cb);
  const double g_b = iw * (kEll.omega2a2 / v * q_q0 - w2 * v) * sb * cb;
  // Into the meridian plane (unit vectors e_u = (u cos(beta) / v, sin(beta)) / w, e_beta =
  // (-sin(beta), u cos(beta) / v) / w), then onto geodetic up (c, s) and north (-s, c).
  const double ucb_v = u * cb / v;
  const double g_rho = iw * (g_u * ucb_v - g_b * sb), g_z = iw * (g_u * sb + g_b * ucb_v);
  const double g_up = g_rho * c + g_z * s, g_north = -g_rho * s + g_z * c;
  return {g_north, 0.0, -g_up};
}

GravityGradient gravity_gradient(const LatitudeTrig& lat, double h_m) {
  // Somigliana: gamma0 = ge (1 + k s^2) / sqrt(1 - e2 s^2), k = (b gp) / (a ge) - 1.
  constexpr double ge = 9.7803253359, gp = 9.8321849378;
  constexpr double b = kA_m * (1.0 - kF);
  constexpr double k = (b * gp) / (kA_m * ge) - 1.0;
  const double s = lat.sin_lat, c = lat.cos_lat;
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
  const double cos_2lat = c * c - s * s, sin_2lat = 2.0 * s * c;
  return {dgd_dlat, dgd_dh, -2.0 * 8.08e-9 * h_m * cos_2lat, -8.08e-9 * sin_2lat};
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
