#pragma once
// Range checks shared by the readers: a value outside its physical range is an input error at its
// line.
#include <fmt/format.h>

#include <cmath>

#include "common/imu_sample.hpp"
#include "io/common/text_reader.hpp"

namespace dkf::io {

inline double check_latitude(double lat_deg, const Location& loc) {
  if (!(std::abs(lat_deg) <= 90.0))
    fail(loc, fmt::format("latitude {} deg is outside [-90, 90]", lat_deg));
  return lat_deg;
}
inline double check_longitude(double lon_deg, const Location& loc) {
  if (!(lon_deg >= -180.0 && lon_deg <= 360.0))
    fail(loc, fmt::format("longitude {} deg is outside [-180, 360]", lon_deg));
  return lon_deg;
}
inline double check_height(double h_m, const Location& loc) {
  if (!(h_m > -12000.0 && h_m < 1.0e6)) fail(loc, fmt::format("height {} m is not plausible", h_m));
  return h_m;
}
inline double check_sigma(double s, const Location& loc, const char* what) {
  if (!(s > 0.0)) fail(loc, fmt::format("{} = {} must be positive", what, s));
  return s;
}
/// Rates above 50 rad/s or specific forces above 50 g are no vehicle's: a unit or column mix-up.
inline void check_imu_plausible(const ImuSample& s, const Location& loc) {
  if (s.kind != ImuSample::Kind::kRate) return;
  if (s.gyro_b.cwiseAbs().maxCoeff() > 50.0)
    fail(loc, fmt::format("angular rate {} rad/s is implausible (deg/s given as rad/s?)",
                          s.gyro_b.cwiseAbs().maxCoeff()));
  if (s.accel_b.cwiseAbs().maxCoeff() > 500.0)
    fail(loc,
         fmt::format("specific force {} m/s^2 is implausible", s.accel_b.cwiseAbs().maxCoeff()));
}

}  // namespace dkf::io
