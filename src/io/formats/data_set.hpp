#pragma once
// Data sets: what the data: section names (a format and its files) and the readers behind it. The
// formats are registered once (data_formats): the configuration's data.format, the commands'
// --format and the streaming readers all look a name up here, so a format is added in one place.
// The readers take these option structs; they know nothing of the configuration file.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/dataset.hpp"
#include "io/formats/csv_imu.hpp"
#include "io/formats/kitti.hpp"
#include "io/formats/nmea.hpp"
#include "io/formats/receiver_data.hpp"
#include "io/formats/record_source.hpp"
#include "io/formats/rtklib_pos.hpp"
#include "io/formats/ubx.hpp"

namespace dkf::io {

/// data.format files: one file per stream, each in its own format (docs/configuration.md).
struct FilesConfig {
  struct Imu {
    std::filesystem::path path;
    std::string format = "csv";  ///< csv | kfgins | dkf
    CsvImuFormat csv;
  } imu;
  struct Gnss {
    std::filesystem::path path;
    std::string format = "rtklib_pos";  ///< rtklib_pos | kfgins | dkf | nmea | ubx
    RtklibPosOptions rtklib;
    NmeaOptions nmea;
    UbxOptions ubx;
  } gnss;
  struct Reference {
    std::filesystem::path path;         ///< empty: no reference
    std::string format = "rtklib_pos";  ///< rtklib_pos | kfgins_nav | dkf | nmea | ubx
    RtklibPosOptions rtklib;
    NmeaOptions nmea;
    UbxOptions ubx;
  } reference;
  /// GPS week of the seconds-of-week files, needed when they are mixed with dated ones; -1: none.
  int gps_week = -1;
};

struct DataConfig {
  std::string format = "kitti_oxts";  ///< kitti_oxts | kitti_csv | dkf_csv | files
  std::filesystem::path path;         ///< not used by files
  KittiOptions kitti;
  FilesConfig files;
};

/// What loading a data.format files data set found out (the tag fit, skipped lines, time bases).
struct FilesReport {
  CsvImuReport imu;  ///< csv IMU only
  std::size_t gnss_dropped_by_quality = 0;
  std::size_t reference_dropped_by_quality = 0;
  /// data.gnss / data.reference format nmea or ubx: what the receiver reader counted.
  std::optional<ReceiverReport> gnss_receiver;
  std::optional<ReceiverReport> reference_receiver;
  double t0_gps_s = 0.0;         ///< the first IMU time on the common base
  bool seconds_of_week = false;  ///< the common base is seconds of the GPS week (no week known)
};

/// One data-set format: its name (data.format, --format), a line for the user, its reader, and
/// (where the format allows it) a streaming reader that holds no whole data set.
struct DataFormat {
  std::string name;
  std::string description;
  std::function<Dataset(const DataConfig&)> read;
  /// Empty: the format is read whole (then streamed from memory).
  std::function<SourceOpener(const DataConfig&)> open_stream;
};

/// Every format, in the order the documentation lists them.
const std::vector<DataFormat>& data_formats();
/// The format of this name; InputError naming `what` (e.g. "data.format", "--format") and the
/// known names otherwise.
const DataFormat& data_format(const std::string& name, const std::string& what);
/// "kitti_oxts | kitti_csv | dkf_csv | files", for help texts.
std::string data_format_names(const std::string& separator = " | ");

/// Reads the data set, as the files hold it (its preparation: app/data/load_dataset.hpp).
Dataset read_dataset(const DataConfig& cfg);

/// GPS seconds (since 1980-01-06; seconds of week for a week-less KF-GINS set) of t_s = 0 when the
/// data set's times are on GPST (data.format files), for RunDescription::gps_origin_s; else none.
std::optional<double> gps_time_origin(const DataConfig& cfg, const Dataset& ds);

/// data.format files: reads each stream, puts them on one GPS-seconds time base and makes t_s of
/// every stream relative to the first IMU time (Dataset::t0_source_s). `report` may be null.
Dataset load_files_dataset(const FilesConfig& cfg, FilesReport* report = nullptr);
/// The IMU stream of a files data set alone (e.g. a static log for dkf allan), on its own time
/// base; seconds_of_week: whether its times are seconds of the GPS week.
std::vector<ImuSample> read_files_imu(const FilesConfig::Imu& cfg, CsvImuReport* report = nullptr,
                                      bool* seconds_of_week = nullptr);

}  // namespace dkf::io
