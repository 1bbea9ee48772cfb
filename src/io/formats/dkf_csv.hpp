#pragma once
// dkf's own data-set format: three CSV files in one folder, each with a header row naming column
// and unit.
//   imu.csv   t_s,wx_radps,wy_radps,wz_radps,ax_mps2,ay_mps2,az_mps2          (rates), or
//             t_s,dthx_rad,dthy_rad,dthz_rad,dvx_mps,dvy_mps,dvz_mps          (increments over the
//             interval ending at t_s); body frame front-right-down
//   gnss.csv
//   t_s,lat_deg,lon_deg,h_m,sigma_n_m,sigma_e_m,sigma_d_m[,vn_mps,ve_mps,vd_mps,sigma_vn_mps,sigma_ve_mps,sigma_vd_mps]
//   truth.csv t_s,lat_deg,lon_deg,h_m,vn_mps,ve_mps,vd_mps,roll_deg,pitch_deg,yaw_deg   (optional)
// Lines starting with '#' are comments. See docs/formats.md.
#include <array>
#include <filesystem>
#include <memory>
#include <optional>

#include "common/dataset.hpp"

namespace dkf::io {

/// Writes imu.csv, gnss.csv and (when the data set has one) truth.csv into dir, each atomically.
void write_dataset_csv(const Dataset& ds, const std::filesystem::path& dir);

/// Reads a folder written by write_dataset_csv (truth.csv optional).
Dataset read_dataset_csv(const std::filesystem::path& dir);

class CsvRecordSource;

/// imu.csv one record at a time, read in chunks (memory does not grow with the file). The header
/// is checked on construction; next() throws InputError at a bad line (file:line).
class ImuCsvSource {
 public:
  explicit ImuCsvSource(const std::filesystem::path& file);
  ~ImuCsvSource();
  /// The next record; false after the last.
  bool next(ImuSample& out);

 private:
  std::unique_ptr<CsvRecordSource> src_;
  ImuSample::Kind kind_ = ImuSample::Kind::kRate;
  std::array<std::size_t, 6> c_{};
  std::size_t ct_ = 0;
};

/// gnss.csv one fix at a time (as ImuCsvSource); a fix not after the previous one is an error.
class GnssCsvSource {
 public:
  explicit GnssCsvSource(const std::filesystem::path& file);
  ~GnssCsvSource();
  bool next(GnssFix& out);

 private:
  std::unique_ptr<CsvRecordSource> src_;
  std::array<std::size_t, 7> c_{};
  std::array<std::size_t, 6> cv_{};
  bool with_velocity_ = false;
  std::optional<double> last_t_;
};

/// truth.csv one state at a time (as ImuCsvSource); a state not after the previous one is an error.
class TruthCsvSource {
 public:
  explicit TruthCsvSource(const std::filesystem::path& file);
  ~TruthCsvSource();
  bool next(NavState& out);

 private:
  std::unique_ptr<CsvRecordSource> src_;
  std::array<std::size_t, 10> c_{};
  std::optional<double> last_t_;
};

/// The whole files: loops over the sources.
std::vector<ImuSample> read_imu_csv(const std::filesystem::path& file);
std::vector<GnssFix> read_gnss_csv(const std::filesystem::path& file);
std::vector<NavState> read_truth_csv(const std::filesystem::path& file);

}  // namespace dkf::io
