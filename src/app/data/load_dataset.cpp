#include "app/data/load_dataset.hpp"

#include "io/formats/stream_sources.hpp"
#include "pipeline/prepare/gnss_faults.hpp"
#include "pipeline/prepare/whole_dataset.hpp"

namespace dkf::app {

Dataset load_dataset(const RunConfig& cfg, const io::DataConfig& data) {
  Dataset ds = pipeline::prepare_dataset(io::read_dataset(data), cfg.align);
  if (!cfg.gnss_faults.empty()) {
    ds.gnss = pipeline::inject_gnss_faults(ds.gnss, cfg.gnss_faults);
    ds.notes.push_back(pipeline::describe_gnss_faults(cfg.gnss_faults));
  }
  return ds;
}

Dataset load_dataset(const RunConfig& cfg) {
  return load_dataset(cfg, cfg.data);
}

io::SourceOpener stream_opener(const RunConfig& cfg, const io::DataConfig& data) {
  if (pipeline::needs_whole_dataset(cfg.align)) return {};
  return io::stream_opener(data);
}

io::SourceOpener stream_opener(const RunConfig& cfg) {
  return stream_opener(cfg, cfg.data);
}

}  // namespace dkf::app
