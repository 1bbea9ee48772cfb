#include <gtest/gtest.h>

#include <GeographicLib/Ellipsoid.hpp>

#include "common/units.hpp"
#include "geodesy/wgs84.hpp"

using namespace dkf;
using namespace dkf::geodesy;

TEST(Wgs84, RadiiMatchGeographicLib) {
  const auto& ell = GeographicLib::Ellipsoid::WGS84();
  for (double lat_deg : {0.0, 23.0, 48.98, 70.0, -45.0}) {
    const Radii R = radii(lat_deg * units::kDegToRad);
    EXPECT_NEAR(R.R_M_m, ell.MeridionalCurvatureRadius(lat_deg), 1e-6);
    EXPECT_NEAR(R.R_N_m, ell.TransverseCurvatureRadius(lat_deg), 1e-6);
  }
}

TEST(Wgs84, NormalGravityAtEquatorAndPole) {
  // WGS-84 defining values of normal gravity on the ellipsoid (NIMA TR8350.2, Table 3.4).
  EXPECT_NEAR(gravity_n(0.0, 0.0).z(), 9.7803253359, 1e-8);
  EXPECT_NEAR(gravity_n(M_PI / 2 - 1e-12, 0.0).z(), 9.8321849378, 1e-8);
  EXPECT_NEAR(gravity_n(0.8, 0.0).x(), 0.0, 1e-12);
  EXPECT_EQ(gravity_n(0.8, 100.0).y(), 0.0);
}

TEST(Wgs84, GravityGradientMatchesNumericalDerivative) {
  for (double lat : {0.1, 0.855, 1.2}) {
    for (double h : {0.0, 120.0, 3000.0}) {
      const GravityGradient gg = gravity_gradient(lat, h);
      const double dlat = 1e-4, dh = 1.0;
      const double num_lat =
          (gravity_n(lat + dlat, h).z() - gravity_n(lat - dlat, h).z()) / (2 * dlat);
      const double num_h = (gravity_n(lat, h + dh).z() - gravity_n(lat, h - dh).z()) / (2 * dh);
      EXPECT_NEAR(gg.dgd_dlat, num_lat, 1e-4 * std::abs(num_lat) + 1e-7) << lat << " " << h;
      EXPECT_NEAR(gg.dgd_dh, num_h, 1e-3 * std::abs(num_h)) << lat << " " << h;
    }
  }
}

TEST(Wgs84, EcefRoundTrip) {
  const double lat = 48.9876 * units::kDegToRad, lon = 8.4697 * units::kDegToRad, h = 121.1;
  const Vector3d p = geodetic_to_ecef(lat, lon, h);
  const Vector3d llh = ecef_to_geodetic(p);
  EXPECT_NEAR(llh.x(), lat, 1e-12);
  EXPECT_NEAR(llh.y(), lon, 1e-12);
  EXPECT_NEAR(llh.z(), h, 1e-6);
}

TEST(Wgs84, NedOffsetsAgreeForShortBaselines) {
  const double lat = 48.9876 * units::kDegToRad, lon = 8.4697 * units::kDegToRad, h = 121.1;
  const Radii R = radii(lat);
  // 100 m north, 50 m east, 2 m up.
  const double lat_b = lat + 100.0 / (R.R_M_m + h),
               lon_b = lon + 50.0 / ((R.R_N_m + h) * std::cos(lat));
  const Vector3d lin = ned_offset_linear(lat, lon, h, lat_b, lon_b, h + 2.0);
  const Vector3d ex = ned_offset_exact(lat, lon, h, lat_b, lon_b, h + 2.0);
  EXPECT_NEAR(lin.x(), 100.0, 1e-9);
  EXPECT_NEAR(lin.y(), 50.0, 1e-9);
  EXPECT_NEAR(lin.z(), -2.0, 1e-12);
  EXPECT_LT((lin - ex).norm(), 2e-3);  // curvature: d^2 / (2 R) is about 1 mm at 110 m
}

TEST(Wgs84, EarthAndTransportRate) {
  const double lat = 0.85;
  EXPECT_NEAR(omega_ie_n(lat).norm(), kOmegaIe_radps, 1e-18);
  const Radii R = radii(lat);
  const Vector3d w = omega_en_n(lat, 0.0, Vector3d(10.0, 0.0, 0.0), R);
  EXPECT_NEAR(w.y(), -10.0 / R.R_M_m, 1e-15);
  EXPECT_EQ(w.x(), 0.0);
}

TEST(Wgs84, RadiiDerivativeMatchesNumerical) {
  for (double lat : {0.3, 0.855, -1.1}) {
    const Radii d = radii_derivative(lat);
    const double e = 1e-5;
    EXPECT_NEAR(d.R_M_m, (radii(lat + e).R_M_m - radii(lat - e).R_M_m) / (2 * e), 1e-3);
    EXPECT_NEAR(d.R_N_m, (radii(lat + e).R_N_m - radii(lat - e).R_N_m) / (2 * e), 1e-3);
  }
}

TEST(Wgs84, ClosedFormNormalGravityEqualsGeographicLib) {
  // The mechanization's closed form against GeographicLib's general path, pole to pole, from below
  // the ellipsoid to aircraft heights: equal to rounding (9.8 m/s^2 has an ulp of 1.8e-15).
  int compared = 0;
  for (double lat = -89.95; lat < 90.0; lat += 0.37) {
    for (double h : {-400.0, 0.0, 35.0, 120.0, 1500.0, 9000.0}) {
      const Eigen::Vector3d ref = gravity_n(lat * M_PI / 180.0, h);
      const Eigen::Vector3d g = normal_gravity_n(LatitudeTrig(lat * M_PI / 180.0), h);
      EXPECT_LT((g - ref).cwiseAbs().maxCoeff(), 2e-14) << lat << " " << h;
      EXPECT_EQ(g.y(), 0.0);
      ++compared;
    }
  }
  EXPECT_GT(compared, 2800);
}
