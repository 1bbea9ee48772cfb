// Loading a data.format: files data set: each stream with its reader, all on one GPS time base.
#include <fmt/format.h>

#include <algorithm>

#include "common/error.hpp"
#include "io/formats/data_set.hpp"
#include "io/formats/dkf_csv.hpp"
#include "io/formats/kfgins.hpp"

namespace dkf::io {

namespace {

// Each stream's times are either GPS seconds since 1980-01-06 ("absolute") or seconds of the GPS
// week; dkf's own CSV files keep whatever base they were written with, taken as absolute.
struct Stream {
  bool seconds_of_week = false;
  std::string what;  ///< for messages: "data.imu (file)"
};

[[noreturn]] void unknown_format(const std::string& key, const std::string& format) {
  throw InputError(fmt::format("{}: '{}' is not a format of this stream", key, format));
}

void span_check(double a0, double a1, const std::string& a, double b0, double b1,
                const std::string& b) {
  // Streams on different time bases (seconds of week against dated, a forgotten offset) do not
  // overlap at all; say so rather than let the filter run on nothing.
  if (b1 < a0 || b0 > a1)
    throw InputError(
        fmt::format("{} spans {:.3f} .. {:.3f} s and {} spans {:.3f} .. {:.3f} s: they "
                    "do not overlap (different time bases? see data.gps_week and the "
                    "CSV time_base / time_offset_s)",
                    a, a0, a1, b, b0, b1));
}

}  // namespace

std::vector<ImuSample> read_files_imu(const FilesConfig::Imu& cfg, CsvImuReport* report,
                                      bool* seconds_of_week) {
  std::vector<ImuSample> out;
  bool sow = false;
  if (cfg.format == "csv") {
    CsvImuData d = read_csv_imu(cfg.path, cfg.csv);
    out = std::move(d.samples);
    if (report) *report = d.report;
    sow = d.report.seconds_of_week;
  } else if (cfg.format == "dkf") {
    out = read_imu_csv(cfg.path);
  } else if (cfg.format == "kfgins") {
    out = read_kfgins_imu(cfg.path);
    sow = true;
  } else {
    unknown_format("data.imu.format", cfg.format);
  }
  if (out.empty()) throw InputError(fmt::format("{}: no IMU records", cfg.path.string()));
  if (seconds_of_week) *seconds_of_week = sow;
  return out;
}

Dataset load_files_dataset(const FilesConfig& cfg, FilesReport* report) {
  FilesReport rep;
  Dataset ds;
  ds.name =
      fmt::format("{} + {}", cfg.imu.path.filename().string(), cfg.gnss.path.filename().string());
  Stream imu{false, fmt::format("data.imu ({})", cfg.imu.path.string())};
  Stream gnss{false, fmt::format("data.gnss ({})", cfg.gnss.path.string())};
  Stream ref{false, fmt::format("data.reference ({})", cfg.reference.path.string())};
  ds.imu = read_files_imu(cfg.imu, &rep.imu, &imu.seconds_of_week);
  if (cfg.gnss.format == "rtklib_pos") {
    RtklibPosData d = read_rtklib_pos(cfg.gnss.path, cfg.gnss.rtklib);
    ds.gnss = std::move(d.fixes);
    rep.gnss_dropped_by_quality = d.dropped_by_quality;
  } else if (cfg.gnss.format == "nmea" || cfg.gnss.format == "ubx") {
    ReceiverData d = cfg.gnss.format == "nmea" ? read_nmea(cfg.gnss.path, cfg.gnss.nmea)
                                               : read_ubx(cfg.gnss.path, cfg.gnss.ubx);
    ds.gnss = std::move(d.fixes);
    rep.gnss_dropped_by_quality = d.report.dropped_by_quality;
    rep.gnss_receiver = d.report;
  } else if (cfg.gnss.format == "dkf") {
    ds.gnss = read_gnss_csv(cfg.gnss.path);
  } else if (cfg.gnss.format == "kfgins") {
    ds.gnss = read_kfgins_gnss(cfg.gnss.path);
    gnss.seconds_of_week = true;
  } else {
    unknown_format("data.gnss.format", cfg.gnss.format);
  }
  if (ds.gnss.empty()) throw InputError(fmt::format("{}: no GNSS fixes", cfg.gnss.path.string()));
  const bool with_ref = !cfg.reference.path.empty();
  if (with_ref) {
    if (cfg.reference.format == "rtklib_pos") {
      const RtklibPosData d = read_rtklib_pos(cfg.reference.path, cfg.reference.rtklib);
      ds.reference = rtklib_reference_track(d);
      ds.reference_has_velocity = d.has_velocity;
      ds.reference_has_attitude = false;
      rep.reference_dropped_by_quality = d.dropped_by_quality;
    } else if (cfg.reference.format == "nmea" || cfg.reference.format == "ubx") {
      const ReceiverData d = cfg.reference.format == "nmea"
                                 ? read_nmea(cfg.reference.path, cfg.reference.nmea)
                                 : read_ubx(cfg.reference.path, cfg.reference.ubx);
      ds.reference = receiver_reference_track(d);
      ds.reference_has_velocity = !d.fixes.empty() && d.fixes.front().has_velocity();
      ds.reference_has_attitude = false;
      rep.reference_dropped_by_quality = d.report.dropped_by_quality;
      rep.reference_receiver = d.report;
    } else if (cfg.reference.format == "dkf") {
      ds.reference = read_truth_csv(cfg.reference.path);
    } else if (cfg.reference.format == "kfgins_nav") {
      KfginsNav nav = read_kfgins_nav(cfg.reference.path);
      ds.reference = std::move(nav.states);
      ref.seconds_of_week = !nav.has_week;
    } else {
      unknown_format("data.reference.format", cfg.reference.format);
    }
  }

  // One time base: seconds of week become absolute with data.gps_week; mixing without it is an
  // error since the streams would be a week's worth of seconds apart.
  const bool any_sow =
      imu.seconds_of_week || gnss.seconds_of_week || (with_ref && ref.seconds_of_week);
  const bool any_abs =
      !imu.seconds_of_week || !gnss.seconds_of_week || (with_ref && !ref.seconds_of_week);
  if (any_sow && any_abs && cfg.gps_week < 0)
    throw InputError(
        "data.gps_week: needed: some data files give seconds of the GPS week, others dated GPS "
        "times");
  const double week_s = cfg.gps_week >= 0 ? cfg.gps_week * 604800.0 : 0.0;
  auto shift = [&](bool sow, auto& records) {
    if (sow && cfg.gps_week >= 0)
      for (auto& x : records) x.t_s += week_s;
  };
  shift(imu.seconds_of_week, ds.imu);
  shift(gnss.seconds_of_week, ds.gnss);
  shift(ref.seconds_of_week, ds.reference);
  rep.seconds_of_week = any_sow && cfg.gps_week < 0;

  const double t0 = ds.imu.front().t_s;
  double imu_min = t0, imu_max = t0;
  for (const auto& s : ds.imu)
    imu_min = std::min(imu_min, s.t_s), imu_max = std::max(imu_max, s.t_s);
  span_check(imu_min, imu_max, imu.what, ds.gnss.front().t_s, ds.gnss.back().t_s, gnss.what);
  if (with_ref && !ds.reference.empty())
    span_check(imu_min, imu_max, imu.what, ds.reference.front().t_s, ds.reference.back().t_s,
               ref.what);
  for (auto& s : ds.imu) s.t_s -= t0;
  for (auto& f : ds.gnss) f.t_s -= t0;
  for (auto& s : ds.reference) s.t_s -= t0;
  ds.t0_source_s = t0;
  rep.t0_gps_s = t0;
  if (report) *report = rep;
  return ds;
}

}  // namespace dkf::io
