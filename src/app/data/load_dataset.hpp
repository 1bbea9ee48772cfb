#pragma once
// The data set a run configuration names, read by the formats' readers (io/formats) and prepared
// by the pipeline's preparation stage (pipeline/prepare): the two meet here, above both, so that
// the readers know nothing of preparation and the configuration reader only parses.
#include "app/config/config.hpp"
#include "common/dataset.hpp"
#include "io/formats/data_set.hpp"
#include "io/formats/record_source.hpp"

namespace dkf::app {

/// Reads data and prepares it whole with cfg's preparation sections: the align: step
/// (pipeline::prepare_dataset), then the gnss_faults: injected (and noted in Dataset::notes).
/// data: cfg.data, or another drive under the same configuration (dkf train's and dkf motion
/// train's drives).
Dataset load_dataset(const RunConfig& cfg, const io::DataConfig& data);
Dataset load_dataset(const RunConfig& cfg);

/// The records streamed from the files where the format allows it (io::stream_opener) and the
/// align: section needs no whole data set (pipeline::needs_whole_dataset); empty otherwise: then
/// load_dataset and io::dataset_opener. The faults are then the preparation stage's per-fix step
/// (pipeline::gnss_fault_stage).
io::SourceOpener stream_opener(const RunConfig& cfg, const io::DataConfig& data);
io::SourceOpener stream_opener(const RunConfig& cfg);

}  // namespace dkf::app
