#pragma once
// The data-set formats that can be read as record streams (io/formats/record_source.hpp), in
// chunks, so that `dkf ekf` holds no whole data set: the KITTI 100 Hz extract CSV (one file whose
// every line is an IMU record, and may be a reference state and a GNSS fix: the three streams are
// split from it with queues that stay a few records long while the job pulls them in time order)
// and the dkf CSV folder (imu.csv, gnss.csv, truth.csv: three files read side by side).
#include <deque>
#include <filesystem>
#include <memory>

#include "io/formats/data_set.hpp"
#include "io/formats/dkf_csv.hpp"
#include "io/formats/kitti.hpp"
#include "io/formats/record_source.hpp"

namespace dkf::io {

class KittiCsvRecordSource final : public RecordSource {
 public:
  KittiCsvRecordSource(const std::filesystem::path& file, const KittiOptions& opt, bool times_only);
  const SourceInfo& info() const override { return info_; }
  bool next_imu(ImuSample& out) override;
  bool next_gnss(GnssFix& out) override;
  bool next_reference(NavState& out) override;

 private:
  bool read_line();
  KittiCsvSource src_;
  KittiOptions opt_;
  KittiCsvSplit split_;
  SourceInfo info_;
  std::deque<ImuSample> imu_;
  std::deque<GnssFix> gnss_;
  std::deque<NavState> ref_;
  bool done_ = false, started_ = false;
};

class DkfCsvRecordSource final : public RecordSource {
 public:
  explicit DkfCsvRecordSource(const std::filesystem::path& dir);
  const SourceInfo& info() const override { return info_; }
  bool next_imu(ImuSample& out) override { return imu_.next(out); }
  bool next_gnss(GnssFix& out) override { return gnss_.next(out); }
  bool next_reference(NavState& out) override { return truth_ && truth_->next(out); }

 private:
  SourceInfo info_;
  ImuCsvSource imu_;
  GnssCsvSource gnss_;
  std::unique_ptr<TruthCsvSource> truth_;
};

/// A streaming opener for the data configuration, or an empty one when the format is read whole
/// (data.format kitti_oxts or files). Whether the run's preparation lets it stream (an align: step
/// that estimates from every record does not) is app::stream_opener's decision.
SourceOpener stream_opener(const DataConfig& cfg);

/// The streaming readers the format registry (io/formats/data_set.hpp) names.
SourceOpener kitti_csv_opener(const DataConfig& cfg);
SourceOpener dkf_csv_opener(const DataConfig& cfg);

}  // namespace dkf::io
