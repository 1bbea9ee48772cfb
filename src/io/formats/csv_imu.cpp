#include "io/formats/csv_imu.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "common/rotation.hpp"
#include "common/units.hpp"
#include "io/common/text_reader.hpp"
#include "io/formats/rtklib_timetag.hpp"

namespace dkf::io {

namespace {

struct Record {
  double time = 0.0;  ///< the time column times time_unit_s (a tick, for rtklib_tag)
  Vector3d gyro_file = Vector3d::Zero();
  Vector3d accel_file = Vector3d::Zero();
  std::size_t line = 0;
  std::size_t end_offset = 0;  ///< byte just after the record's line (its newline included)
};

const char* gyro_unit_name(CsvImuFormat::GyroUnit u) {
  switch (u) {
    case CsvImuFormat::GyroUnit::kRadps:
      return "radps";
    case CsvImuFormat::GyroUnit::kDps:
      return "dps";
    case CsvImuFormat::GyroUnit::kRad:
      return "rad";
    case CsvImuFormat::GyroUnit::kDeg:
      return "deg";
  }
  return "?";
}
const char* accel_unit_name(CsvImuFormat::AccelUnit u) {
  switch (u) {
    case CsvImuFormat::AccelUnit::kMps2:
      return "mps2";
    case CsvImuFormat::AccelUnit::kG:
      return "g";
    case CsvImuFormat::AccelUnit::kMps:
      return "mps";
  }
  return "?";
}

Vector3d map_axes(const Vector3d& v_file, const std::array<int, 3>& axes) {
  Vector3d v_b;
  for (int i = 0; i < 3; ++i) v_b(i) = (axes[i] < 0 ? -1.0 : 1.0) * v_file(std::abs(axes[i]) - 1);
  return v_b;
}

// Units and axes to dkf's body frame and SI units, checked like the other readers: values a
// vehicle cannot have mean a unit or column mix-up.
ImuSample to_sample(const Record& r, double t_s, const CsvImuFormat& f, const Location& loc) {
  ImuSample s;
  s.t_s = t_s;
  s.kind = f.kind;
  double gyro_scale = 1.0, accel_scale = 1.0;
  if (f.gyro_unit == CsvImuFormat::GyroUnit::kDps || f.gyro_unit == CsvImuFormat::GyroUnit::kDeg)
    gyro_scale = units::kDegToRad;
  if (f.accel_unit == CsvImuFormat::AccelUnit::kG) accel_scale = units::kStandardGravity;
  s.gyro_b = map_axes(r.gyro_file, f.axes) * gyro_scale;
  s.accel_b = map_axes(r.accel_file, f.axes) * accel_scale;
  if (f.kind == ImuSample::Kind::kRate) {
    const double w = s.gyro_b.cwiseAbs().maxCoeff();
    if (w > 50.0)
      fail(loc, fmt::format("angular rate {:.4g} rad/s is implausible for a vehicle: is gyro_unit "
                            "'{}' right (deg/s read as rad/s?) and are the gyro columns right?",
                            w, gyro_unit_name(f.gyro_unit)));
    const double a = s.accel_b.cwiseAbs().maxCoeff();
    if (a > 500.0)
      fail(loc, fmt::format("specific force {:.4g} m/s^2 is implausible: is accel_unit '{}' right "
                            "and are the accel columns right?",
                            a, accel_unit_name(f.accel_unit)));
  }
  return s;
}

// GPST of each record from the tag pairs: after pair k the logger had written file_pos bytes, so
// the last record that ended at or before file_pos had been received by the pair's time. Only the
// first pair after which a record is complete is used: later pairs only bound it more loosely.
// The fit GPST = a + b * tick is least squares over those (tick, time) points.
std::vector<double> fit_tag_times(const std::vector<Record>& recs, std::size_t file_bytes,
                                  std::size_t lf_count, bool has_cr,
                                  const std::filesystem::path& file, const CsvImuFormat& f,
                                  TagFitReport& rep) {
  rep.used = true;
  rep.tag_file = f.tag_path.empty() ? std::filesystem::path(file.string() + ".tag") : f.tag_path;
  const RtklibTimeTag tag = read_rtklib_timetag(rep.tag_file);
  rep.pairs = tag.pairs.size();
  rep.start_gps_s = tag.start_gps_s();
  const std::size_t last_pos = tag.pairs.back().file_pos;
  // A log written with CR LF whose CRs were stripped later (as the rtklibexplorer CSVs are) has
  // tag positions one byte per line beyond the file's.
  rep.crlf_assumed = !has_cr && last_pos > file_bytes && last_pos <= file_bytes + lf_count;
  if (last_pos > file_bytes && !rep.crlf_assumed)
    throw InputError(fmt::format(
        "{}: the tag positions reach byte {} but {} has only {} bytes (not this file's tag file?)",
        rep.tag_file.string(), last_pos, file.string(), file_bytes));
  std::vector<double> tick, y;  // y: seconds since the tag start
  std::size_t j = 0;            // records ending at or before the current position: [0, j)
  std::size_t last_used = recs.size();
  for (std::size_t k = 0; k < tag.pairs.size(); ++k) {
    const std::size_t pos = tag.pairs[k].file_pos;
    while (j < recs.size() && recs[j].end_offset + (rep.crlf_assumed ? recs[j].line : 0) <= pos)
      ++j;
    if (j == 0 || j - 1 == last_used) continue;
    last_used = j - 1;
    tick.push_back(recs[j - 1].time);
    y.push_back(1e-3 * tag.pairs[k].tick_ms);
  }
  rep.pairs_used = tick.size();
  if (tick.size() < 2)
    throw InputError(
        fmt::format("{}: only {} tag pair(s) mark a complete record of {}: cannot fit "
                    "the sensor clock",
                    rep.tag_file.string(), tick.size(), file.string()));
  // Centred sums keep the fit exact enough with ticks of 1e9 ms.
  double tm = 0.0, ym = 0.0;
  for (std::size_t i = 0; i < tick.size(); ++i) tm += tick[i], ym += y[i];
  tm /= static_cast<double>(tick.size());
  ym /= static_cast<double>(tick.size());
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < tick.size(); ++i) {
    sxx += (tick[i] - tm) * (tick[i] - tm);
    sxy += (tick[i] - tm) * (y[i] - ym);
  }
  if (!(sxx > 0.0))
    throw InputError(fmt::format("{}: every tagged record has the same tick: cannot fit the clock",
                                 file.string()));
  const double b = sxy / sxx;
  double ss = 0.0, mx = 0.0;
  for (std::size_t i = 0; i < tick.size(); ++i) {
    const double e = y[i] - (ym + b * (tick[i] - tm));
    ss += e * e;
    mx = std::max(mx, std::abs(e));
  }
  rep.rate = b;
  rep.offset_s = rep.start_gps_s + ym - b * tm;
  rep.rms_residual_s = std::sqrt(ss / static_cast<double>(tick.size()));
  rep.max_residual_s = mx;
  // A clock off by more than 1 % is no crystal's drift: the tick unit is wrong.
  if (std::abs(b - 1.0) > 0.01)
    throw InputError(
        fmt::format("{}: the sensor clock runs at {:.6g} x GPST against the tag "
                    "times: is time_unit right (ticks in ms, us, ns?)",
                    file.string(), b));
  std::vector<double> t(recs.size());
  for (std::size_t i = 0; i < recs.size(); ++i)
    t[i] = rep.start_gps_s + (ym + b * (recs[i].time - tm)) + f.time_offset_s;
  return t;
}

}  // namespace

int parse_axis_token(const std::string& text) {
  std::string_view s = trim(text);
  int sign = 1;
  if (!s.empty() && (s.front() == '-' || s.front() == '+')) {
    sign = s.front() == '-' ? -1 : 1;
    s.remove_prefix(1);
  }
  if (s == "x" || s == "X") return sign * 1;
  if (s == "y" || s == "Y") return sign * 2;
  if (s == "z" || s == "Z") return sign * 3;
  return 0;
}

std::string check_axes(const std::array<int, 3>& axes) {
  std::array<int, 4> used{};
  for (int a : axes) {
    if (a == 0 || std::abs(a) > 3)
      return "each body axis needs one of x, y, z with an optional sign";
    ++used[std::abs(a)];
  }
  if (used[1] != 1 || used[2] != 1 || used[3] != 1)
    return "not a permutation: each file axis x, y, z must be used exactly once";
  return {};
}

std::string check_csv_imu_format(const CsvImuFormat& f) {
  using A = CsvImuFormat::AccelUnit;
  using G = CsvImuFormat::GyroUnit;
  const bool rate = f.kind == ImuSample::Kind::kRate;
  if (rate && f.accel_unit == A::kMps) return "accel_unit mps (increments) with kind rate";
  if (!rate && f.accel_unit != A::kMps) return "kind increment needs accel_unit mps";
  if (rate && (f.gyro_unit == G::kRad || f.gyro_unit == G::kDeg))
    return "gyro_unit rad/deg (increments) with kind rate";
  if (!rate && (f.gyro_unit == G::kRadps || f.gyro_unit == G::kDps))
    return "kind increment needs gyro_unit rad or deg";
  if (std::string e = check_axes(f.axes); !e.empty()) return "axes: " + e;
  if (!(f.time_unit_s > 0.0)) return "time unit must be positive";
  if (!std::isfinite(f.time_offset_s)) return "time_offset_s must be finite";
  std::vector<std::size_t> cols{f.time_column};
  cols.insert(cols.end(), f.gyro_columns.begin(), f.gyro_columns.end());
  cols.insert(cols.end(), f.accel_columns.begin(), f.accel_columns.end());
  std::vector<std::size_t> sorted = cols;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
    return "the time, gyro and accel columns must be 7 different columns";
  if (f.field_count != 0 && sorted.back() >= f.field_count)
    return fmt::format("column {} is beyond field_count {}", sorted.back(), f.field_count);
  if (f.delimiter == '\n' || f.delimiter == '\r' || f.delimiter == '\0')
    return "the delimiter cannot be a line break";
  return {};
}

CsvImuData read_csv_imu(const std::filesystem::path& file, const CsvImuFormat& f) {
  if (const std::string e = check_csv_imu_format(f); !e.empty())
    throw InputError(fmt::format("{}: CSV IMU format: {}", file.string(), e));
  const std::string text = read_file(file);
  const std::size_t n_fields =
      f.field_count != 0
          ? f.field_count
          : 1 + std::max({f.time_column,
                          *std::max_element(f.gyro_columns.begin(), f.gyro_columns.end()),
                          *std::max_element(f.accel_columns.begin(), f.accel_columns.end())});
  CsvImuData out;
  std::vector<Record> recs;
  std::size_t start = 0, line_no = 0, lf_count = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    const bool has_lf = end != std::string::npos;
    if (!has_lf) end = text.size();
    ++line_no;
    lf_count += has_lf ? 1 : 0;
    std::string_view line(text.data() + start, end - start);
    const std::size_t end_offset = has_lf ? end + 1 : end;
    start = end_offset;
    if (line_no <= f.header_lines) continue;
    line = trim(line);
    if (line.empty()) continue;
    if (!f.comment_prefix.empty() && line.substr(0, f.comment_prefix.size()) == f.comment_prefix)
      continue;
    const Location loc{file.string(), line_no};
    const auto fields = split_fields(line, f.delimiter);
    if (fields.size() != n_fields) {
      if (f.skip_malformed_lines) {
        ++out.report.skipped_lines;
        if (out.report.skipped_line_numbers.size() < 20)
          out.report.skipped_line_numbers.push_back(line_no);
        continue;
      }
      fail(loc, fmt::format("expected {} fields, found {}{}", n_fields, fields.size(),
                            " (a cut record? option skip_malformed_lines skips such lines)"));
    }
    Record r;
    r.time = parse_double(fields[f.time_column], loc, "time") * f.time_unit_s;
    for (int i = 0; i < 3; ++i) {
      r.gyro_file(i) =
          parse_double(fields[f.gyro_columns[i]], loc, fmt::format("gyro {}", "xyz"[i]));
      r.accel_file(i) =
          parse_double(fields[f.accel_columns[i]], loc, fmt::format("accel {}", "xyz"[i]));
    }
    r.line = line_no;
    r.end_offset = end_offset;
    recs.push_back(r);
  }
  if (recs.empty())
    throw InputError(fmt::format("{}: no IMU records (empty file?)", file.string()));
  std::vector<double> t(recs.size());
  if (f.time_source == CsvImuFormat::TimeSource::kRtklibTag) {
    const bool has_cr = text.find('\r') != std::string::npos;
    t = fit_tag_times(recs, text.size(), lf_count, has_cr, file, f, out.report.tag);
  } else {
    const double base = f.time_base == CsvImuFormat::TimeBase::kUnixGpst ? -kUnixToGpsEpochS : 0.0;
    for (std::size_t i = 0; i < recs.size(); ++i) t[i] = recs[i].time + base + f.time_offset_s;
    out.report.seconds_of_week = f.time_base == CsvImuFormat::TimeBase::kGpsSow;
  }
  out.samples.reserve(recs.size());
  for (std::size_t i = 0; i < recs.size(); ++i)
    out.samples.push_back(to_sample(recs[i], t[i], f, {file.string(), recs[i].line}));
  out.report.records = out.samples.size();
  return out;
}

}  // namespace dkf::io
