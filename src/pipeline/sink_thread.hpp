#pragma once
// An epoch sink run on a thread of its own: formatting the results' rows and writing them costs as
// much as the filter itself (a third of a whole dkf ekf run on KITTI 0034 at 100 Hz), so the run
// hands each closed epoch over and goes on. The sink sees the epochs in order, as if called
// directly.
#include <functional>
#include <utility>

#include "filter/epoch_record.hpp"
#include "pipeline/batch_thread.hpp"
#include "pipeline/job.hpp"

namespace dkf::pipeline {

class SinkThread {
 public:
  using Sink = std::function<void(const filter::EpochRecord&, const EpochError&)>;
  explicit SinkThread(Sink sink)
      : thread_([s = std::move(sink)](Item& i) { s(i.rec, i.err); }, kBatch, kMaxBatches) {}
  void push(const filter::EpochRecord& rec, const EpochError& err) { thread_.push({rec, err}); }
  /// Waits until the sink has seen every epoch; rethrows what it threw (a full disk, say).
  void finish() { thread_.finish(); }

 private:
  struct Item {
    filter::EpochRecord rec;
    EpochError err;
  };
  // About 700 bytes an epoch: at most (2 + 2) x 32 epochs, 90 kB, are in flight. The writer is
  // the lightest of the run's threads and rarely behind; 4 x 64 cost 0.44 MB of peak RSS.
  static constexpr std::size_t kBatch = 32, kMaxBatches = 2;
  BatchThread<Item> thread_;
};

}  // namespace dkf::pipeline
