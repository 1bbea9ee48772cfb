#pragma once
// The track as GIS features, streamed: solution.geojson (RFC 7946 FeatureCollection of LineStrings)
// and solution.kml (KML 2.2 Placemarks), one feature per run of epochs with the same GNSS state.
// A run starts at the last epoch of the one before, so the drawn line is continuous.
#include <cstdio>
#include <filesystem>
#include <string>

#include "filter/epoch_record.hpp"
#include "io/common/atomic_file.hpp"

namespace dkf::io {

struct TrackPoint {
  double t_s = 0.0, lon_deg = 0.0, lat_deg = 0.0, h_m = 0.0;
};

/// Splits the epochs into runs and hands each run's points to begin/point/end; point_step thins
/// the points (the run's first point is always kept).
class TrackFeatures {
 public:
  explicit TrackFeatures(std::size_t point_step) : step_(point_step == 0 ? 1 : point_step) {}
  virtual ~TrackFeatures() = default;
  /// One epoch, in time order; outage: whether it belongs to an outage feature.
  void add(const filter::EpochRecord& e, bool outage);
  /// Closes the last feature.
  void close();

 protected:
  /// first: the run's first point; last: its last point (all of the run's points were seen);
  /// n_points: how many epochs the run holds, the first included.
  virtual void begin(bool outage, const TrackPoint& first) = 0;
  virtual void point(const TrackPoint& p) = 0;
  virtual void end(bool outage, const TrackPoint& first, const TrackPoint& last,
                   std::size_t n_points, std::size_t n_written) = 0;

 private:
  void start_run(bool outage, const TrackPoint& p);
  std::size_t step_;
  bool open_ = false, outage_ = false;
  TrackPoint first_, last_;
  std::size_t n_ = 0, written_ = 0;
};

class GeoJsonTrackWriter final : public TrackFeatures {
 public:
  GeoJsonTrackWriter(const std::filesystem::path& file, std::string filter_name,
                     std::size_t point_step);
  /// Closes the track and renames the file into place.
  void commit();
  /// Closes the track (commit() then only renames): the file, to sync with others (sync_all).
  AtomicFileWriter& finish();

 private:
  void begin(bool outage, const TrackPoint& first) override;
  void point(const TrackPoint& p) override;
  void end(bool outage, const TrackPoint& first, const TrackPoint& last, std::size_t n_points,
           std::size_t n_written) override;
  AtomicFileWriter out_;
  std::string filter_name_;
  std::size_t features_ = 0;
  bool finished_ = false;
};

class KmlTrackWriter final : public TrackFeatures {
 public:
  KmlTrackWriter(const std::filesystem::path& file, const std::string& filter_name,
                 const std::string& dataset, std::size_t point_step);
  ~KmlTrackWriter() override;
  KmlTrackWriter(const KmlTrackWriter&) = delete;
  KmlTrackWriter& operator=(const KmlTrackWriter&) = delete;
  void commit();
  AtomicFileWriter& finish();

 private:
  void begin(bool outage, const TrackPoint& first) override;
  void point(const TrackPoint& p) override;
  void end(bool outage, const TrackPoint& first, const TrackPoint& last, std::size_t n_points,
           std::size_t n_written) override;
  AtomicFileWriter out_;
  // A Placemark's name (with its end time) comes before its coordinates: the feature's points are
  // held until it closes: in memory up to kSpillBytes, beyond that in an anonymous temporary file
  // (so a drive of hours without outages, one feature, does not hold its track in memory). As
  // small as the file's own chunk: 1 MB here (the string's doubling made it 2 MB, and appending it
  // to the file's buffer 1 MB more) was 3 MB of a 2 h drive's peak RSS.
  void spill();
  static constexpr std::size_t kSpillBytes = AtomicFileWriter::kChunkBytes;
  std::string coords_;
  std::FILE* spill_ = nullptr;
  bool finished_ = false;
};

/// Text with &, <, >, " escaped for XML.
std::string xml_escape(const std::string& in);

}  // namespace dkf::io
