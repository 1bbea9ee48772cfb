#pragma once
// Mini-batch training of a SequenceModel: seeded shuffling, per-feature normalization fitted on the
// training split only, truncated BPTT, gradient clipping, validation with early stopping, and a
// per-epoch callback for progress and checkpoints. Single-threaded runs are reproducible bit for
// bit.
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "learn/optimizer.hpp"
#include "learn/sequence_model.hpp"

namespace dkf::learn {

/// N sequences of one length: data is features x (N * length), sequence-major (column
/// n * length + t is step t of sequence n). Targets for OutputMode::LastStep have length 1.
template <class S>
struct SequenceSet {
  Mat<S> data;
  int length = 1;
  Eigen::Index count() const { return length > 0 ? data.cols() / length : 0; }
  Eigen::Index features() const { return data.rows(); }
};

struct TrainerOptions {
  OptimizerOptions optimizer;
  int batch_size = 800;  ///< the paper's mini-batch
  int epochs = 100;
  std::uint64_t seed = 1;  ///< shuffling and the validation split
  double clip_norm = 0.0;  ///< 0: no clipping
  int tbptt_length = 0;    ///< 0: full BPTT; else chunks of this many steps, state carried over
  /// Fraction of the training sequences held out for validation when no explicit validation set
  /// is given. 0: no validation (and no early stopping).
  double validation_fraction = 0.1;
  int patience = 0;       ///< epochs without a better validation loss before stopping; 0: never
  bool normalize = true;  ///< fit the model's normalizers on the training split
  /// Threads. Above 1 the batch is split across threads (DataParallel); every thread count is
  /// reproducible bit for bit, but different counts round differently.
  int threads = 1;
};

struct EpochReport {
  int epoch = 0;  ///< 0-based
  int epochs = 0;
  double train_loss = 0;
  double val_loss = std::numeric_limits<double>::quiet_NaN();  ///< NaN without validation
  double learning_rate = 0;                                    ///< at the end of the epoch
  double elapsed_s = 0, remaining_s = 0;
  bool best = false;  ///< the best validation loss so far (always true without validation)
};

/// Everything needed, with the model's parameters, to resume an interrupted run exactly.
template <class S>
struct TrainerState {
  int next_epoch = 0;
  std::int64_t optimizer_steps = 0;
  Vec<S> optimizer_m, optimizer_v;
  Vec<S> best_parameters;
  double best_val_loss = std::numeric_limits<double>::infinity();
  int best_epoch = -1;
  int epochs_since_best = 0;
};

struct TrainResult {
  std::vector<EpochReport> history;
  int best_epoch = -1;
  double best_val_loss = std::numeric_limits<double>::quiet_NaN();
  bool stopped_early = false;
};

/// One line for a terminal: "epoch 3/50  loss 0.0123  val 0.0150 *  lr 0.0499  12.3 s, 3:05 left"
/// (the star marks the best validation loss so far).
std::string progress_line(const EpochReport& r);

template <class S>
class Trainer {
 public:
  Trainer(SequenceModel<S>& model, const TrainerOptions& options);

  /// Called after every epoch (progress printing, time left).
  std::function<void(const EpochReport&)> on_progress;
  /// Called after every epoch with the model and the resumable state (checkpoints).
  std::function<void(const EpochReport&, const SequenceModel<S>&, const TrainerState<S>&)>
      on_epoch_end;

  /// Continue from a checkpoint: the model must hold the checkpoint's parameters.
  void resume(const TrainerState<S>& state) { state_ = state, resumed_ = true; }
  const TrainerState<S>& state() const { return state_; }

  /// Trains on inputs/targets (targets of length T, or 1 for OutputMode::LastStep). Without an
  /// explicit validation set, options.validation_fraction of the sequences are held out. With
  /// validation, the model ends with the parameters of the best validation epoch.
  /// Throws dkf::InputError when the sets do not fit the model or each other.
  TrainResult fit(const SequenceSet<S>& inputs, const SequenceSet<S>& targets,
                  const SequenceSet<S>* val_inputs = nullptr,
                  const SequenceSet<S>* val_targets = nullptr);

  /// Mean loss over a set (normalized units), in batches, without gradients.
  double evaluate(const SequenceSet<S>& inputs, const SequenceSet<S>& targets);

 private:
  void gather(const SequenceSet<S>& set, const std::vector<Eigen::Index>& idx, std::size_t first,
              int B, int t0, int len, Mat<S>& out) const;

  SequenceModel<S>& model_;
  TrainerOptions opt_;
  TrainerState<S> state_;
  bool resumed_ = false;
};

}  // namespace dkf::learn
