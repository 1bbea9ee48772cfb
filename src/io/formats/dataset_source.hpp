#pragma once
// An in-memory Dataset as a RecordSource (io/formats/record_source.hpp): for data sets that are
// prepared as a whole before the run (an estimated mounting, clock offset or alignment needs every
// record) and for the library's callers that hold one. Header-only: the engine (pipeline/job.cpp,
// studies/) feeds its in-memory data sets through it, and the engine's library does not link the
// readers' (dkf_io links dkf_core, not the other way).
#include <memory>

#include "common/dataset.hpp"
#include "io/formats/record_source.hpp"

namespace dkf::io {

inline SourceInfo info_of(const Dataset& ds) {
  SourceInfo i;
  i.name = ds.name;
  i.reference_has_velocity = ds.reference_has_velocity;
  i.reference_has_attitude = ds.reference_has_attitude;
  i.initial = ds.initial;
  i.initial_bias = ds.initial_bias;
  i.notes = ds.notes;
  i.t0_source_s = ds.t0_source_s;
  return i;
}

class DatasetSource final : public RecordSource {
 public:
  /// ds must outlive the source. gnss: false feeds none (dead reckoning).
  explicit DatasetSource(const Dataset& ds, bool gnss = true)
      : ds_(ds), info_(info_of(ds)), gnss_(gnss) {}
  const SourceInfo& info() const override { return info_; }
  bool next_imu(ImuSample& out) override {
    if (i_ >= ds_.imu.size()) return false;
    out = ds_.imu[i_++];
    return true;
  }
  bool next_gnss(GnssFix& out) override {
    if (!gnss_ || j_ >= ds_.gnss.size()) return false;
    out = ds_.gnss[j_++];
    return true;
  }
  bool next_reference(NavState& out) override {
    if (k_ >= ds_.reference.size()) return false;
    out = ds_.reference[k_++];
    return true;
  }

 private:
  const Dataset& ds_;
  SourceInfo info_;
  bool gnss_;
  std::size_t i_ = 0, j_ = 0, k_ = 0;
};

/// An opener for ds (the same records in both passes).
inline SourceOpener dataset_opener(const Dataset& ds, bool gnss = true) {
  return [&ds, gnss](bool) { return std::make_unique<DatasetSource>(ds, gnss); };
}

}  // namespace dkf::io
