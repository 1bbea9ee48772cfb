#pragma once
// Readers for the KITTI raw OXTS (RT3003) data, in its two forms:
//  * the 10 Hz sync folders as downloaded: <drive>_sync/oxts/{data/NNNNNNNNNN.txt, timestamps.txt},
//  each data
//    file one line of 30 values (dataformat.txt); the drive folder or the oxts folder may be given;
//  * the 100 Hz extract stream as CSV (data/kitti/extract_100hz/README.md):
//    t_s,time_of_day_s,wx,wy,wz,ax,ay,az,lat_deg,lon_deg,alt_m,roll,pitch,yaw,ve,vn,vu
// KITTI's body frame is x forward, y left, z up and its attitude rotates it into east-north-up with
// R = Rz(yaw) Ry(pitch) Rx(roll), yaw 0 = east. Both readers convert to dkf's front-right-down body
// and north-east-down navigation frames. The OXTS position is both the GNSS input and the reference
// (it is the unit's own GNSS/INS solution at the IMU: lever arm already applied).
#include <array>
#include <filesystem>
#include <memory>
#include <string>

#include "common/dataset.hpp"
#include "io/common/text_reader.hpp"

namespace dkf::io {

struct KittiOptions {
  /// GNSS standard deviation (N, E, D), m: used as is for the 100 Hz CSV (it has no accuracy
  /// column) and as the floor for the sync folders' per-epoch pos_accuracy when use_pos_accuracy is
  /// set.
  Eigen::Vector3d gnss_sigma_m = Eigen::Vector3d(0.3, 0.3, 0.6);
  bool use_pos_accuracy = true;
  /// Vertical sigma as a multiple of pos_accuracy (it is a horizontal figure).
  double vertical_factor = 2.0;
  /// Velocity fixes: the OXTS velocity with vel_accuracy (sync folders; floored by
  /// gnss_sigma_v_mps) or gnss_sigma_v_mps (CSV). Used by the filter only when filter.gnss_velocity
  /// is on.
  Eigen::Vector3d gnss_sigma_v_mps = Eigen::Vector3d(0.05, 0.05, 0.1);
  /// GNSS rate taken from the stream (the CSV has a position every 10 ms); 0 keeps every record.
  double gnss_rate_hz = 10.0;
};

/// 10 Hz sync folder (drive folder, oxts folder, or a folder with data/ and timestamps.txt).
Dataset read_kitti_oxts(const std::filesystem::path& folder, const KittiOptions& opt);

/// One record of the 100 Hz extract CSV in dkf frames.
struct KittiCsvRecord {
  ImuSample imu;
  NavState reference;  ///< the OXTS solution (also the GNSS input)
  double time_of_day_s = 0.0;
};

class CsvRecordSource;

/// The 100 Hz extract CSV one record at a time, read in chunks (memory does not grow with the
/// file); the header is checked on construction, next() throws InputError at a bad line.
class KittiCsvSource {
 public:
  explicit KittiCsvSource(const std::filesystem::path& file);
  ~KittiCsvSource();
  bool next(KittiCsvRecord& out);
  /// From the next record on, only the time tag t_s is read (out.imu.t_s and out.reference.t_s;
  /// nothing else is parsed or checked): a planning pass.
  void times_only();

 private:
  std::unique_ptr<CsvRecordSource> src_;
  std::array<std::size_t, 17> c_{};
  bool times_only_ = false;
};

/// Which records of the 100 Hz stream are also reference states and GNSS fixes: a record whose time
/// tag is not after the last reference state's stays an IMU record only (the filter's time
/// screening reports and drops it); a fix is taken every 1 / gnss_rate_hz on the records' grid.
class KittiCsvSplit {
 public:
  explicit KittiCsvSplit(double gnss_rate_hz)
      : gnss_dt_s_(gnss_rate_hz > 0.0 ? 1.0 / gnss_rate_hz : 0.0) {}
  struct Parts {
    bool reference = false, gnss = false;
  };
  Parts next(double t_s);

 private:
  double gnss_dt_s_;
  double next_gnss_t_ = -1e300;
  bool have_ref_ = false;
  double last_ref_t_ = 0.0;
};

/// 100 Hz extract CSV, the whole file (a loop over KittiCsvSource). Records with backward or
/// duplicate time tags stay in Dataset::imu (the filter's time screening reports and drops them)
/// and are left out of the reference and the GNSS; the same for the sync folders.
Dataset read_kitti_csv(const std::filesystem::path& file, const KittiOptions& opt);

/// The data set's name (Dataset::name) for the 100 Hz CSV.
std::string kitti_csv_name(const std::filesystem::path& file);
/// The GNSS fix the 100 Hz CSV readers take from a record's OXTS solution.
GnssFix kitti_fix_from_reference(const NavState& ref, const KittiOptions& opt);

/// KITTI attitude and velocity to dkf frames (exposed for tests).
Quaterniond kitti_attitude_to_q_bn(double roll, double pitch, double yaw);
Vector3d kitti_body_to_frd(const Vector3d& v_flu);

/// Parses "YYYY-MM-DD HH:MM:SS.nnnnnnnnn" to seconds since 1970-01-01 (the clock's own time zone).
double parse_kitti_timestamp(std::string_view text, const Location& loc);

}  // namespace dkf::io
