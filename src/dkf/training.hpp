#pragma once
// The M step (Eqs. 27-32): training the modelling step on the EKF's posterior error states, section
// 3's predictive network: inputs x+_{t-T..t-1} (with the chosen extra inputs), targets
// x+_{t-T+1..t}.
#include <functional>
#include <memory>
#include <vector>

#include "dkf/features.hpp"
#include "filter/epoch_record.hpp"
#include "filter/rts_smoother.hpp"
#include "learn/sequence_model.hpp"
#include "learn/trainer.hpp"

namespace dkf::deep {

/// The series of GNSS epochs a model learns from: consecutive epochs with a used fix, in time
/// order.
struct PosteriorSeries {
  std::vector<filter::EpochRecord> epochs;
  /// Indices where the series breaks (a data gap or an outage lies before epochs[i]): no window
  /// spans one.
  std::vector<std::size_t> breaks;
  /// The training target's error state per epoch when it is not the filter's x+ (the RTS
  /// smoother's); empty: epochs[i].dx_posterior.
  std::vector<filter::Vec15> target_state;
  const filter::Vec15& target(std::size_t i) const {
    return target_state.empty() ? epochs[i].dx_posterior : target_state[i];
  }
};

/// Picks the used-GNSS epochs of records with t in [t_begin, t_end); a step longer than max_step_s
/// (0: 1.5 times the median GNSS interval) breaks the series.
PosteriorSeries posterior_series(const std::vector<filter::EpochRecord>& records, double t_begin,
                                 double t_end, double max_step_s = 0.0);

/// posterior_series with the targets replaced by the RTS smoother's per-event corrections c_k
/// (filter/rts_smoother.hpp: the smoothed counterpart of x+ as a correction), the events of
/// [t_begin, t_end) smoothed as one interval of their own (nothing after t_end is used, so a
/// training segment never sees its validation or test data). `nodes` from a run with
/// pipeline::Options::record_smoother_nodes over the same records.
PosteriorSeries smoothed_series(const std::vector<filter::EpochRecord>& records,
                                const std::vector<filter::SmootherNode>& nodes, double t_begin,
                                double t_end, double max_step_s = 0.0);

/// The series a variant trains on: filtered or smoothed targets as its features ask.
PosteriorSeries training_series(const std::vector<filter::EpochRecord>& records,
                                const std::vector<filter::SmootherNode>& nodes,
                                const FeatureOptions& f, double t_begin, double t_end);

/// Appends b to a with a break between them (windows never span two drives).
void append_series(PosteriorSeries& a, const PosteriorSeries& b);

/// Sliding windows of length T (stride 1) over a series: inputs (input_size x N*T) and
/// one-step-ahead targets (output_size x N*T), sequence-major as learn::SequenceSet wants them.
struct WindowSet {
  learn::SequenceSet<float> inputs, targets;
};
WindowSet make_windows(const PosteriorSeries& s, const FeatureOptions& f, int T);

struct ModelOptions {
  learn::CellType cell = learn::CellType::Lstm;
  std::vector<int> hidden_sizes{32};
  learn::LossType loss = learn::LossType::Mse;
  int sequence_length = 10;
  learn::TrainerOptions trainer;
};

struct TrainOutcome {
  std::shared_ptr<learn::SequenceModel<float>> model;
  learn::TrainResult history;
  double seconds = 0.0;
  std::size_t train_windows = 0, val_windows = 0;
};

/// Trains on `train` and validates on `val` (time-separated, so overlapping windows do not leak).
/// on_progress (may be empty) gets every epoch's report.
struct TrainHooks {
  std::function<void(const learn::EpochReport&)> on_progress;
  /// Checkpoints: called after every epoch with the model and the trainer's resumable state.
  std::function<void(const learn::EpochReport&, const learn::SequenceModel<float>&,
                     const learn::TrainerState<float>&)>
      on_epoch_end;
  /// Resume an interrupted training: the checkpointed model (same variant) and trainer state.
  const learn::SequenceModel<float>* resume_model = nullptr;
  const learn::TrainerState<float>* resume_state = nullptr;
};

TrainOutcome train_model(const PosteriorSeries& train, const PosteriorSeries& val,
                         const FeatureOptions& f, const ModelOptions& m,
                         const std::function<void(const learn::EpochReport&)>& on_progress = {});
TrainOutcome train_model(const PosteriorSeries& train, const PosteriorSeries& val,
                         const FeatureOptions& f, const ModelOptions& m, const TrainHooks& hooks);

/// Reads the feature options and the sequence length back from a trained model's metadata.
FeatureOptions features_from_metadata(const learn::SequenceModel<float>& model,
                                      int& sequence_length);

}  // namespace dkf::deep
