#pragma once
// Writes a filter run's results folder (every file atomically; docs/formats.md describes each):
//   solution.csv      navigation solution per epoch with standard deviations
//   biases.csv        estimated IMU biases per epoch
//   errors.csv        errors against the reference per epoch
//   solution.geojson, solution.kml   the track for GIS viewers (QGIS, Google Earth), outages as
//   separate features outage_study.csv  one row per studied outage; outage_curves.csv: error
//   against time inside each summary.json      every number of the run; summary.md: the same as a
//   short report
//   NavResult.nav, ImuErr.txt   with kfgins: the solution and the biases in KF-GINS's layout
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "eval/ekf_job.hpp"

namespace dkf::io {

struct RunDescription {
  std::string dataset;
  std::string config_file;
  std::string command_line;
  std::string filter_name = "EKF";
  /// output.kfgins: also write NavResult.nav and ImuErr.txt (KF-GINS layout, docs/formats.md).
  bool kfgins = false;
  /// GPS seconds of t_s = 0 when the data set is on GPST (io::gps_time_origin); none: the KF-GINS
  /// files get week 0 and the data set's own t.
  std::optional<double> gps_origin_s;
  /// What was done to the data after reading (Dataset::notes: mounting, offsets, alignment).
  std::vector<std::string> notes;
};

void write_results(const std::filesystem::path& dir, const eval::JobResult& res,
                   const RunDescription& desc);

/// The summary as a terminal-friendly text block (also the body of summary.md).
std::string summary_text(const eval::JobResult& res, const RunDescription& desc);

}  // namespace dkf::io
