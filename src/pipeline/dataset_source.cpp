#include "pipeline/dataset_source.hpp"

namespace dkf::pipeline {

SourceInfo info_of(const Dataset& ds) {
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

DatasetSource::DatasetSource(const Dataset& ds, bool gnss)
    : ds_(ds), info_(info_of(ds)), gnss_(gnss) {}

bool DatasetSource::next_imu(ImuSample& out) {
  if (i_ >= ds_.imu.size()) return false;
  out = ds_.imu[i_++];
  return true;
}

bool DatasetSource::next_gnss(GnssFix& out) {
  if (!gnss_ || j_ >= ds_.gnss.size()) return false;
  out = ds_.gnss[j_++];
  return true;
}

bool DatasetSource::next_reference(NavState& out) {
  if (k_ >= ds_.reference.size()) return false;
  out = ds_.reference[k_++];
  return true;
}

SourceOpener dataset_opener(const Dataset& ds, bool gnss) {
  return [&ds, gnss](bool) { return std::make_unique<DatasetSource>(ds, gnss); };
}

}  // namespace dkf::pipeline
