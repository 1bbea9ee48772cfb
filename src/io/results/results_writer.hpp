#pragma once
// Writes a filter run's results folder (docs/formats.md describes each file):
//   solution.csv      navigation solution per epoch with standard deviations
//   biases.csv        estimated IMU biases per epoch
//   errors.csv        errors against the reference per epoch
//   solution.geojson, solution.kml   the track for GIS viewers (QGIS, Google Earth), outages as
//                     separate features
//   outage_study.csv  one row per studied outage; outage_curves.csv: error against time inside each
//   summary.json      every number of the run; summary.md: the same as a short report
//   NavResult.nav, ImuErr.txt   with kfgins: the solution and the biases in KF-GINS's layout
//   motion.csv        with a motion source: the pseudo-measurements applied
//   gnss_innovations.csv  every GNSS update tried: innovation, its sigma, NIS, gate, used/rejected
// The per-epoch files are streamed: ResultsWriter takes one epoch at a time and writes rows out in
// chunks, so memory does not grow with the drive. The folder is replaced as a whole
// (io/common/staged_folder.hpp): a run killed while writing leaves the earlier run's folder as it
// was.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/job.hpp"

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
  /// The configured outage windows (filter::OutageSchedule::windows), where the GIS track splits
  /// into GNSS and outage features. Empty: write_results takes JobResult::configured_outages (which
  /// leaves out a window without a reference epoch in it).
  std::vector<filter::Outage> outage_windows;
  /// Also write motion.csv (the motion pseudo-measurements applied), and what produced them.
  bool motion_csv = false;
  std::string motion_source = "none";
};

/// What the streaming writer must know before the first epoch.
struct TrackLayout {
  /// Every how many epochs the GIS track takes a point (write_results: 1 up to 20000 epochs, 10
  /// above, as a viewer needs no more).
  std::size_t point_step = 1;
  /// Where the track splits: an epoch at t_s is in an outage feature when start_s <= t_s < end_s
  /// for one of them (the rule of filter::OutageSchedule::in_outage). Not the per-epoch in_outage
  /// flag: the runner sets it only where a fix was due, so at 100 Hz IMU and 10 Hz GNSS it is on at
  /// one epoch in ten and the track would alternate.
  std::vector<filter::Outage> outages;
};

/// The results folder, one epoch at a time. append() each epoch in time order, then finish() with
/// the run's totals (JobResult's records and errors are not read there, so a streaming caller may
/// leave them empty). The files go to a temporary sibling folder; finish() swaps it into place
/// (io/common/staged_folder.hpp: files in dir that the writer does not own are kept). Until
/// finish() returns, the folder at dir is the earlier run's (or absent); destroyed before, it
/// leaves it so.
class ResultsWriter {
 public:
  ResultsWriter(const std::filesystem::path& dir, const RunDescription& desc,
                const TrackLayout& layout);
  ~ResultsWriter();
  ResultsWriter(const ResultsWriter&) = delete;
  ResultsWriter& operator=(const ResultsWriter&) = delete;

  void append(const filter::EpochRecord& rec, const pipeline::EpochError& err);
  /// One studied outage as the run closes its branch (pipeline::OutageOutput): its error curve goes
  /// to outage_curves.csv, in the windows' order (one that closes before an earlier window is kept
  /// until that has closed). May be called on another thread than append(), never at the same time
  /// as finish(). Without these calls finish() writes the curves from the JobResult.
  void outage_closed(std::size_t window, const eval::OutageResult* result);
  /// Writes the totals' files and swaps the folder in; returns the names of every file written, in
  /// the order summary.json lists them.
  std::vector<std::string> finish(const pipeline::JobResult& totals);

 private:
  struct Files;
  std::unique_ptr<Files> files_;
};

/// The whole result at once: a loop over ResultsWriter. Returns the names of the files written.
std::vector<std::string> write_results(const std::filesystem::path& dir,
                                       const pipeline::JobResult& res, const RunDescription& desc);

/// The summary as a terminal-friendly text block (also the body of summary.md); files: the names
/// of the files written beside it (none: the line is left out).
std::string summary_text(const pipeline::JobResult& res, const RunDescription& desc,
                         const std::vector<std::string>& files = {});

}  // namespace dkf::io
