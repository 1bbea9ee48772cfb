#pragma once
// Multi-threaded training by splitting the batch: each thread runs the whole time loop on its share
// of the sequences with a replica of the model, and the gradients are summed in a fixed order.
// Splitting the batch, rather than each matrix product, synchronises once per batch instead of
// several times per time step, which is what makes threads pay at these sizes. The result depends
// on the number of shards but not on thread timing: it is reproducible bit for bit.
#include <vector>

#include "learn/sequence_model.hpp"

namespace dkf::learn {

template <class S>
class DataParallel {
 public:
  DataParallel(SequenceModel<S>& model, int shards);
  int shards() const { return int(replicas_.size()); }

  /// As SequenceModel::forward on the whole batch, from zeros, or (carry_state) from the state
  /// each shard reached at the end of the previous forward (truncated BPTT).
  void forward(const Eigen::Ref<const Mat<S>>& X, int T, int B, bool carry_state = false);
  /// Mean loss over the batch; adds the batch gradient into the model's gradients().
  S backward(const Eigen::Ref<const Mat<S>>& targets);

 private:
  SequenceModel<S>& model_;
  std::vector<SequenceModel<S>> replicas_;
  std::vector<Mat<S>> xs_, ys_;
  std::vector<RecurrentState<S>> carry_;
  std::vector<S> losses_;
  std::vector<int> first_, count_;
  int T_ = 0, B_ = 0;
};

}  // namespace dkf::learn
