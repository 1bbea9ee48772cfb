#include "io/formats/gps_time.hpp"

#include <array>
#include <cmath>

namespace dkf::io {

namespace {

// GPS - UTC from each date on (IERS Bulletin C; GPS time was UTC on 1980-01-06). Written by hand:
// no Debian package offers a leap-second table to C++ (libc's right/ zone files are not installed
// everywhere and need a TZif parser), and the list changes at most twice a year with six months'
// notice. A leap second announced after 2017-01-01 must be added here.
struct Leap {
  CivilDate from;
  int gps_minus_utc_s;
};
constexpr std::array<Leap, 18> kLeaps{{
    {{1981, 7, 1}, 1},
    {{1982, 7, 1}, 2},
    {{1983, 7, 1}, 3},
    {{1985, 7, 1}, 4},
    {{1988, 1, 1}, 5},
    {{1990, 1, 1}, 6},
    {{1991, 1, 1}, 7},
    {{1992, 7, 1}, 8},
    {{1993, 7, 1}, 9},
    {{1994, 7, 1}, 10},
    {{1996, 1, 1}, 11},
    {{1997, 7, 1}, 12},
    {{1999, 1, 1}, 13},
    {{2006, 1, 1}, 14},
    {{2009, 1, 1}, 15},
    {{2012, 7, 1}, 16},
    {{2015, 7, 1}, 17},
    {{2017, 1, 1}, 18},
}};

bool leap_year(int y) {
  return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
}

int days_in_month(int y, int m) {
  constexpr std::array<int, 12> kDays{31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return m == 2 && leap_year(y) ? 29 : kDays[static_cast<std::size_t>(m - 1)];
}

// Days from 0000-03-01 (a year counted from March puts the leap day last).
long days_from_march_zero(const CivilDate& d) {
  const long y = d.month <= 2 ? d.year - 1 : d.year;
  const long m = d.month <= 2 ? d.month + 9 : d.month - 3;  // March = 0
  const long day_of_year = (153 * m + 2) / 5 + d.day - 1;
  return 365 * y + y / 4 - y / 100 + y / 400 + day_of_year;
}

const long kGpsEpochDays = days_from_march_zero({1980, 1, 6});

}  // namespace

long days_since_gps_epoch(const CivilDate& d) {
  return days_from_march_zero(d) - kGpsEpochDays;
}

CivilDate date_from_gps_days(long days) {
  // Counted forward from a year start: the dates of interest are decades, so a loop is cheap.
  CivilDate d{1980, 1, 6};
  long left = days;
  if (left < 0) return d;
  left += 5;  // from 1980-01-01
  d.day = 1;
  while (left >= (leap_year(d.year) ? 366 : 365)) left -= leap_year(d.year) ? 366 : 365, ++d.year;
  while (left >= days_in_month(d.year, d.month)) left -= days_in_month(d.year, d.month), ++d.month;
  d.day = static_cast<int>(left) + 1;
  return d;
}

bool valid_date(const CivilDate& d) {
  return d.year >= 1980 && d.year <= 2200 && d.month >= 1 && d.month <= 12 && d.day >= 1 &&
         d.day <= days_in_month(d.year, d.month);
}

int gps_minus_utc_s(const CivilDate& utc_date) {
  const long days = days_since_gps_epoch(utc_date);
  int leap = 0;
  for (const Leap& l : kLeaps)
    if (days >= days_since_gps_epoch(l.from)) leap = l.gps_minus_utc_s;
  return leap;
}

std::optional<double> gps_seconds_from_utc(const CivilDate& utc_date, double utc_second_of_day) {
  const long days = days_since_gps_epoch(utc_date);
  if (days < 0) return std::nullopt;
  return static_cast<double>(days) * 86400.0 + utc_second_of_day + gps_minus_utc_s(utc_date);
}

double unix_utc_from_gps(int gps_week, double tow_s) {
  // 1980-01-06 is 3657 days after 1970-01-01. The leap count of the GPS day is taken as the UTC
  // day's: they differ only in the last GPS - UTC seconds of a day.
  const long gps_days = 7L * gps_week + static_cast<long>(std::floor(tow_s / 86400.0));
  const int leap = gps_minus_utc_s(date_from_gps_days(gps_days));
  const double whole_s = (3657.0 + 7.0 * gps_week) * 86400.0 - leap;
  return whole_s + tow_s;
}

}  // namespace dkf::io
