// Uses an installed dkf through its public headers and dkf::dkf (tests/install_consumer): one call
// into each library layer and each dependency the link interface must bring along (GeographicLib
// in the geodesy, yaml-cpp in the configuration reader), checked against numbers known
// independently. Exit status 0 when all agree.
#include <cmath>
#include <cstdio>

#include "app/config/config.hpp"
#include "geodesy/wgs84.hpp"

namespace {

int failures = 0;

void check(bool ok, const char* what, double got, double want) {
  std::printf("%-48s %.9g (expected %.9g) %s\n", what, got, want, ok ? "ok" : "FAILED");
  if (!ok) ++failures;
}

}  // namespace

int main() {
  using namespace dkf;
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  const double lat = 45.0 * kDeg, lon = 7.0 * kDeg, h = 250.0;

  // Somigliana's normal gravity on the WGS-84 ellipsoid with the free-air reduction to 250 m:
  // 9.806199 m/s^2 at 45 deg on the ellipsoid, minus 3.086e-6 /s^2 per metre.
  const double s2 = std::sin(lat) * std::sin(lat);
  const double g0 =
      9.7803253359 * (1 + 0.00193185265241 * s2) / std::sqrt(1 - 0.00669437999013 * s2);
  const double g = geodesy::gravity_n(lat, h).z();
  check(std::abs(g - (g0 - 3.086e-6 * h)) < 1e-5, "normal gravity down at 45 deg, 250 m (m/s^2)", g,
        g0 - 3.086e-6 * h);

  // Geodetic -> ECEF (GeographicLib) -> geodetic: the same point back, and the ECEF radius of a
  // point on the equator is the semi-major axis.
  const Eigen::Vector3d p = geodesy::geodetic_to_ecef(lat, lon, h);
  const Eigen::Vector3d back = geodesy::ecef_to_geodetic(p);
  check(std::abs(back.x() - lat) < 1e-12 && std::abs(back.y() - lon) < 1e-12 &&
            std::abs(back.z() - h) < 1e-6,
        "ECEF round trip, height (m)", back.z(), h);
  check(std::abs(geodesy::geodetic_to_ecef(0, 0, 0).x() - 6378137.0) < 1e-6,
        "ECEF x of (0, 0, 0) (m)", geodesy::geodetic_to_ecef(0, 0, 0).x(), 6378137.0);

  // The configuration layer (dkf::io, yaml-cpp): a run configuration from YAML text, one key set.
  const app::RunConfig cfg =
      app::parse_run_config("filter: {innovation_gate_chi2: 16.27}\n", "consumer");
  check(cfg.run.filter.ekf.innovation_gate_chi2 == 16.27,
        "filter.innovation_gate_chi2 read from YAML", cfg.run.filter.ekf.innovation_gate_chi2,
        16.27);

  std::printf("%s\n", failures == 0 ? "consumer: all checks passed" : "consumer: FAILED");
  return failures == 0 ? 0 : 1;
}
