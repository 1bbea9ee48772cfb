#pragma once
// WGS-84 earth model for navigation in the local-level NED frame.
// Radii of curvature and rates: Groves, Principles of GNSS, Inertial, and Multisensor Integrated
// Navigation Systems, 2nd ed. (2013), Eqs. 2.105-2.106 (radii), 5.41-5.44 (earth rate and transport
// rate in n).
#include <Eigen/Core>
#include <cmath>

namespace dkf::geodesy {

using Eigen::Vector3d;

inline constexpr double kA_m = 6378137.0;                  ///< semi-major axis
inline constexpr double kF = 1.0 / 298.257223563;          ///< flattening
inline constexpr double kE2 = kF * (2.0 - kF);             ///< first eccentricity squared
inline constexpr double kOmegaIe_radps = 7.2921151467e-5;  ///< earth rotation rate

/// The sine and cosine of a latitude. The functions below take it as well as the latitude, so that
/// the mechanization and the error model, which evaluate several of them at one latitude every IMU
/// epoch, pay for one sine and cosine instead of one trigonometric call per function (tan = s / c).
struct LatitudeTrig {
  double sin_lat;
  double cos_lat;
  explicit LatitudeTrig(double lat_rad) : sin_lat(std::sin(lat_rad)), cos_lat(std::cos(lat_rad)) {}
  double tan_lat() const { return sin_lat / cos_lat; }
};

/// Meridian (north-south) radius R_M and prime-vertical (east-west) radius R_N at a latitude.
struct Radii {
  double R_M_m;
  double R_N_m;
};
Radii radii(const LatitudeTrig& lat);
inline Radii radii(double lat_rad) {
  return radii(LatitudeTrig(lat_rad));
}
/// d(R_M)/d(lat) and d(R_N)/d(lat), m/rad.
Radii radii_derivative(const LatitudeTrig& lat);
inline Radii radii_derivative(double lat_rad) {
  return radii_derivative(LatitudeTrig(lat_rad));
}

/// Earth rotation rate resolved in NED.
Vector3d omega_ie_n(const LatitudeTrig& lat);
inline Vector3d omega_ie_n(double lat_rad) {
  return omega_ie_n(LatitudeTrig(lat_rad));
}

/// Transport rate: rotation of NED relative to the earth caused by motion over the curved
/// ellipsoid.
Vector3d omega_en_n(const LatitudeTrig& lat, double h_m, const Vector3d& v_n, const Radii& R);
inline Vector3d omega_en_n(double lat_rad, double h_m, const Vector3d& v_n, const Radii& R) {
  return omega_en_n(LatitudeTrig(lat_rad), h_m, v_n, R);
}

/// Normal gravity (gravitation plus centrifugal) in NED at a latitude and ellipsoidal height, from
/// GeographicLib's closed-form WGS-84 normal gravity field. Includes its small northerly component.
Vector3d gravity_n(double lat_rad, double h_m);
/// The same normal gravity from its closed form in ellipsoidal-harmonic coordinates (the gradient
/// of the normal potential: Heiskanen & Moritz, Physical Geodesy, 1967, chapter 2; NIMA TR8350.2,
/// 3rd ed., 2000, chapter 4), with the constants GeographicLib's WGS-84 model uses. The
/// mechanization calls this every epoch: about a third of the cost of GeographicLib's general path,
/// and equal to it within 2e-14 m/s^2 (tests/geodesy/test_wgs84.cpp).
Vector3d normal_gravity_n(const LatitudeTrig& lat, double h_m);

/// Partial derivatives of the down component of normal gravity with respect to latitude (per rad)
/// and height (per m), for the error-state model. Somigliana's formula with the free-air gradient
/// (Groves Eqs. 2.134, 2.139).
/// The north component of normal gravity off the ellipsoid, g_N = -8.08e-9 h sin(2 lat) m/s^2
/// (Groves Eq. 2.140), contributes dgn_dlat and dgn_dh (accurate to about 1 %; the terms are below
/// 1e-8 s^-2).
struct GravityGradient {
  double dgd_dlat;
  double dgd_dh;
  double dgn_dlat;
  double dgn_dh;
};
GravityGradient gravity_gradient(const LatitudeTrig& lat, double h_m);
inline GravityGradient gravity_gradient(double lat_rad, double h_m) {
  return gravity_gradient(LatitudeTrig(lat_rad), h_m);
}

/// Geodetic (lat, lon, h) <-> earth-centred earth-fixed coordinates, through
/// GeographicLib::Geocentric.
Vector3d geodetic_to_ecef(double lat_rad, double lon_rad, double h_m);
Vector3d ecef_to_geodetic(const Vector3d& p_e);  ///< returns (lat_rad, lon_rad, h_m)

/// Rotation from NED at (lat, lon) to ECEF axes: p_e offset = C_ne * p_n offset.
Eigen::Matrix3d C_ne(double lat_rad, double lon_rad);

/// Offset of point b from point a in the NED frame of a, exact (through ECEF).
Vector3d ned_offset_exact(double lat_a, double lon_a, double h_a, double lat_b, double lon_b,
                          double h_b);

/// Offset of b from a in NED using the curvilinear linearisation of the filter (R_M, R_N at a). It
/// is the error definition the EKF uses for its position states; accurate to (distance / earth
/// radius)^2.
Vector3d ned_offset_linear(double lat_a, double lon_a, double h_a, double lat_b, double lon_b,
                           double h_b);

}  // namespace dkf::geodesy
