#pragma once
// An in-memory Dataset as a RecordSource (pipeline/record_source.hpp): for data sets that are
// prepared as a whole before the run (an estimated mounting, clock offset or alignment needs every
// record) and for the library's callers that hold one.
#include "common/dataset.hpp"
#include "pipeline/record_source.hpp"

namespace dkf::pipeline {

class DatasetSource final : public RecordSource {
 public:
  /// ds must outlive the source. gnss: false feeds none (dead reckoning).
  explicit DatasetSource(const Dataset& ds, bool gnss = true);
  const SourceInfo& info() const override { return info_; }
  bool next_imu(ImuSample& out) override;
  bool next_gnss(GnssFix& out) override;
  bool next_reference(NavState& out) override;

 private:
  const Dataset& ds_;
  SourceInfo info_;
  bool gnss_;
  std::size_t i_ = 0, j_ = 0, k_ = 0;
};

SourceInfo info_of(const Dataset& ds);

/// An opener for ds (the same records in both passes).
SourceOpener dataset_opener(const Dataset& ds, bool gnss = true);

}  // namespace dkf::pipeline
