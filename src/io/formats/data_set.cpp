#include "io/formats/data_set.hpp"

#include <fmt/format.h>

#include "common/error.hpp"
#include "io/formats/dkf_csv.hpp"
#include "io/formats/stream_sources.hpp"

namespace dkf::io {

const std::vector<DataFormat>& data_formats() {
  static const std::vector<DataFormat> formats{
      {"kitti_oxts",
       "KITTI raw 10 Hz sync folder (oxts/data/*.txt, timestamps.txt)",
       [](const DataConfig& c) { return read_kitti_oxts(c.path, c.kitti); },
       {}},
      {"kitti_csv", "KITTI 100 Hz extract CSV (one line per IMU record)",
       [](const DataConfig& c) { return read_kitti_csv(c.path, c.kitti); }, kitti_csv_opener},
      {"dkf_csv", "dkf's CSV folder (imu.csv, gnss.csv, truth.csv)",
       [](const DataConfig& c) { return read_dataset_csv(c.path); }, dkf_csv_opener},
      // Its files are named in data.imu / data.gnss / data.reference; read_dataset reads it.
      {"files",
       "one file per stream, each in its own format (data.imu, data.gnss, data.reference)",
       {},
       {}},
  };
  return formats;
}

const DataFormat& data_format(const std::string& name, const std::string& what) {
  for (const DataFormat& f : data_formats())
    if (f.name == name) return f;
  throw InputError(fmt::format("{}: '{}' is not a data format (one of {})", what, name,
                               data_format_names(", ")));
}

std::string data_format_names(const std::string& separator) {
  std::string s;
  for (const DataFormat& f : data_formats()) s += (s.empty() ? "" : separator) + f.name;
  return s;
}

namespace {

// data.format files: the streams' own readers, and what they found, as the data set's notes.
Dataset read_files(const DataConfig& cfg) {
  {
    // Only --data can set it here (the YAML rejects data.path with files); ignoring it would run
    // on other files than the user named.
    if (!cfg.path.empty())
      throw InputError(fmt::format(
          "data path '{}' (--data) is not used with data.format files: the files are named in "
          "data.imu.path, data.gnss.path and data.reference.path",
          cfg.path.string()));
    FilesReport rep;
    Dataset ds = load_files_dataset(cfg.files, &rep);
    const TagFitReport& tag = rep.imu.tag;
    if (tag.used)
      ds.notes.push_back(fmt::format(
          "IMU times from the RTKLIB time tags {}: {} of {} pairs, sensor clock rate {:.9f}, fit "
          "residual rms {:.2f} ms, max {:.2f} ms{}",
          tag.tag_file.filename().string(), tag.pairs_used, tag.pairs, tag.rate,
          1e3 * tag.rms_residual_s, 1e3 * tag.max_residual_s,
          tag.crlf_assumed ? " (byte positions matched as CR LF lines)" : ""));
    if (rep.imu.skipped_lines > 0)
      ds.notes.push_back(fmt::format("{} malformed IMU lines skipped", rep.imu.skipped_lines));
    if (rep.gnss_dropped_by_quality > 0)
      ds.notes.push_back(
          fmt::format("{} GNSS epochs dropped by their quality flag", rep.gnss_dropped_by_quality));
    if (rep.gnss_receiver)
      ds.notes.push_back(
          "GNSS receiver log " +
          describe_receiver_report(*rep.gnss_receiver, cfg.files.gnss.path.filename().string()));
    if (rep.reference_receiver)
      ds.notes.push_back("reference receiver log " +
                         describe_receiver_report(*rep.reference_receiver,
                                                  cfg.files.reference.path.filename().string()));
    if (rep.reference_dropped_by_quality > 0)
      ds.notes.push_back(fmt::format("{} reference epochs dropped by their quality flag",
                                     rep.reference_dropped_by_quality));
    return ds;
  }
}

}  // namespace

Dataset read_dataset(const DataConfig& cfg) {
  if (cfg.format == "files") return read_files(cfg);
  const DataFormat& f = data_format(cfg.format, "data.format");
  if (cfg.path.empty())
    throw InputError("data.path is not set (give it in the configuration or with --data)");
  return f.read(cfg);
}

std::optional<double> gps_time_origin(const DataConfig& cfg, const Dataset& ds) {
  // Only the files composition puts t0_source_s on GPST; seconds of week are below one week, GPS
  // seconds of any date after 1980-01-13 above.
  if (cfg.format != "files") return std::nullopt;
  return ds.t0_source_s;
}

}  // namespace dkf::io
