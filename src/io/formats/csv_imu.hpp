#pragma once
// A generic reader for IMU logs in delimited text, described by a CsvImuFormat (from the YAML
// configuration, docs/configuration.md): which column holds the time, the gyro and the accel
// values, their units, and how the file's sensor axes map onto dkf's front-right-down body axes.
// The time is either a column (in a given unit and time base) or the sensor's own tick, mapped to
// GPST through an RTKLIB time-tag file (the host's reception times of the logged bytes).
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "common/imu_sample.hpp"

namespace dkf::io {

struct CsvImuFormat {
  enum class AccelUnit { kMps2, kG, kMps };          ///< rates: m/s^2, g; increments: m/s
  enum class GyroUnit { kRadps, kDps, kRad, kDeg };  ///< rates: rad/s, deg/s; increments: rad, deg
  enum class TimeSource { kColumn, kRtklibTag };
  /// What the time column counts from (time_source column): GPS seconds since 1980-01-06, seconds
  /// of the GPS week, or GPST as unix-style seconds since 1970-01-01 (RTKLIB's converters).
  enum class TimeBase { kGps, kGpsSow, kUnixGpst };

  char delimiter = ',';              ///< ',' ';' '\t' or ' ' (' ': any run of blanks)
  std::size_t header_lines = 0;      ///< lines skipped at the top
  std::string comment_prefix = "#";  ///< lines starting with it are skipped; empty: none
  /// Fields a record has; 0: the highest column used + 1.
  std::size_t field_count = 0;
  std::size_t time_column = 0;  ///< 0-based
  std::array<std::size_t, 3> gyro_columns{1, 2, 3};
  std::array<std::size_t, 3> accel_columns{4, 5, 6};
  ImuSample::Kind kind = ImuSample::Kind::kRate;
  AccelUnit accel_unit = AccelUnit::kMps2;
  GyroUnit gyro_unit = GyroUnit::kRadps;
  /// For body axis x, y, z: the file axis (1 = x, 2 = y, 3 = z) with its sign; {-1, 2, -3} means
  /// body_x = -file_x, body_y = file_y, body_z = -file_z. Applied to gyro and accel alike.
  std::array<int, 3> axes{1, 2, 3};
  double time_unit_s = 1.0;    ///< seconds per unit of the time column (s, ms, us, ns)
  double time_offset_s = 0.0;  ///< added to every time (after the tag fit, if any)
  TimeSource time_source = TimeSource::kColumn;
  TimeBase time_base = TimeBase::kGps;  ///< time_source column only
  std::filesystem::path tag_path;       ///< time_source rtklib_tag; empty: "<file>.tag"
  /// Skip (and count) records with the wrong number of fields instead of failing: loggers cut the
  /// first and last record of a serial stream.
  bool skip_malformed_lines = false;
};

/// "-x" "y" "+z" -> -1, 2, 3; 0 when the text is none of x, y, z with an optional sign.
int parse_axis_token(const std::string& text);
/// Empty when axes is a signed permutation of the file axes, else what is wrong with it.
std::string check_axes(const std::array<int, 3>& axes);
/// Empty when the format is consistent (units fit the kind, axes, delimiter), else the problem.
std::string check_csv_imu_format(const CsvImuFormat& fmt);

/// The least-squares fit GPST = a + b * tick over the tag pairs (time_source rtklib_tag).
struct TagFitReport {
  bool used = false;
  std::filesystem::path tag_file;
  std::size_t pairs = 0;       ///< in the tag file
  std::size_t pairs_used = 0;  ///< pairs after which a new record was complete
  double start_gps_s = 0.0;    ///< the tag file's start time
  double offset_s = 0.0;       ///< a (GPS seconds at tick 0)
  double rate = 1.0;           ///< b: GPST seconds per sensor-clock second
  double rms_residual_s = 0.0;
  double max_residual_s = 0.0;
  /// The tag's byte counts exceed the file by one byte per line: the log was written with CR LF and
  /// the CRs removed since; the positions are matched as if each line still had its CR.
  bool crlf_assumed = false;
};

struct CsvImuReport {
  std::size_t records = 0;
  std::size_t skipped_lines = 0;                  ///< wrong field count (skip_malformed_lines)
  std::vector<std::size_t> skipped_line_numbers;  ///< the first 20 of them, 1-based
  bool seconds_of_week = false;                   ///< sample times are seconds of the GPS week
  TagFitReport tag;
};

struct CsvImuData {
  /// t_s: GPS seconds since 1980-01-06 (tag, or time_base gps / unix_gpst), or seconds of the
  /// week (time_base gps_sow). Body FRD, SI units.
  std::vector<ImuSample> samples;
  CsvImuReport report;
};

CsvImuData read_csv_imu(const std::filesystem::path& file, const CsvImuFormat& fmt);

}  // namespace dkf::io
