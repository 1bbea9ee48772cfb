#pragma once
// GPS time as dkf's readers and writers carry it: seconds since the GPS epoch, 1980-01-06 00:00:00
// GPST, and its split into the GPS week and the time of week (IS-GPS-200, 20.3.3.3.3).
#include <cmath>

namespace dkf {

inline constexpr double kGpsSecondsPerWeek = 604800.0;

struct GpsWeekTime {
  int week = 0;
  double tow_s = 0.0;  ///< seconds of the week, [0, 604800)
};

/// The week and time of week of gps_s (seconds since the GPS epoch; before it: week 0).
inline GpsWeekTime gps_week_time(double gps_s) {
  GpsWeekTime t;
  t.week = static_cast<int>(std::floor(gps_s / kGpsSecondsPerWeek));
  if (t.week < 0) t.week = 0;
  t.tow_s = gps_s - t.week * kGpsSecondsPerWeek;
  return t;
}

/// origin (seconds since the GPS epoch) plus an offset dt_s, split into week and time of week
/// without forming origin + dt_s: GPS seconds are near 1.4e9, where a double keeps only about
/// 0.2 us, while the time of week keeps a run's microseconds.
inline GpsWeekTime gps_week_time(double origin_s, double dt_s) {
  GpsWeekTime t = gps_week_time(origin_s);
  t.tow_s += dt_s;
  const double weeks = std::floor(t.tow_s / kGpsSecondsPerWeek);
  t.week += static_cast<int>(weeks);
  t.tow_s -= weeks * kGpsSecondsPerWeek;
  return t;
}

}  // namespace dkf
