#pragma once
// UTC calendar times to GPS time (seconds since 1980-01-06 00:00:00 GPST, the base RtklibPosData
// uses), for the receiver readers: NMEA 0183 times are UTC, and UBX NAV-PVT's UTC date gives the
// GPS week that its time of week lacks.
#include <optional>

namespace dkf::io {

/// A UTC (or GPST) calendar date.
struct CivilDate {
  int year = 0;
  int month = 0;  ///< 1..12
  int day = 0;    ///< 1..31
  bool operator==(const CivilDate&) const = default;
};

/// Days from 1980-01-06 to the date (negative before), proleptic Gregorian calendar.
long days_since_gps_epoch(const CivilDate& d);
/// The date `days` after 1980-01-06.
CivilDate date_from_gps_days(long days);
/// Whether the date exists (month 1..12, day within the month, year 1980..2200).
bool valid_date(const CivilDate& d);

/// GPS - UTC in whole seconds at a UTC date: the leap seconds since 1980-01-06 (18 since
/// 2017-01-01). Before 1980-01-06: 0.
int gps_minus_utc_s(const CivilDate& utc_date);

/// GPS seconds since 1980-01-06 of a UTC date and time of day (s, may reach 86400 in a leap
/// second); std::nullopt before the GPS epoch.
std::optional<double> gps_seconds_from_utc(const CivilDate& utc_date, double utc_second_of_day);

/// POSIX time (seconds since 1970-01-01 00:00:00 UTC, leap seconds not counted) of a GPS week and
/// time of week: the UTC of results files, as a number any library turns into a date. Within the
/// GPS - UTC seconds before a UTC midnight where a leap second was inserted, off by that second.
double unix_utc_from_gps(int gps_week, double tow_s);

}  // namespace dkf::io
