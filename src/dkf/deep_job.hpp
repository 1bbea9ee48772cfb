#pragma once
// The deep Kalman filter's experiments on one data set (the paper's sections 4-5): the EKF runs
// with GNSS throughout; the modelling step is trained on the posteriors of the first part of the
// drive; on the rest it is evaluated (1) as the paper did, one step ahead from posteriors computed
// with GNSS, and (2) in true GNSS outages, where it runs on its own predictions from the outage
// start.
#include <string>
#include <vector>

#include "common/dataset.hpp"
#include "dkf/training.hpp"
#include "eval/outage_study.hpp"
#include "pipeline/options.hpp"

namespace dkf::deep {

struct Variant {
  std::string name;
  FeatureOptions features;
  ModelOptions model;
};

struct SplitOptions {
  double train_fraction = 0.6;        ///< of the drive's duration, from its start
  double validation_fraction = 0.15;  ///< of the training part, at its end (time-separated)
  std::vector<double> outage_lengths_s{10.0, 20.0, 30.0, 60.0};
  int outages_per_length = 10;
  double test_margin_s = 10.0;  ///< no outage starts within this of the split
  /// Expectation-maximisation (section 2.1): after the first training, N times: filter the drive
  /// with the current model as the prior at every GNSS epoch (Eq. 22), retrain on the new
  /// posteriors (Eqs. 24-25).
  int em_iterations = 0;
};

/// Teacher-forced one-step-ahead prediction of the position correction on the test part (experiment
/// 1).
struct OneStepMetrics {
  double rmse_ekf_m =
      0.0;  ///< the EKF's own prediction of the next correction is zero (closed loop)
  double rmse_dkf_m = 0.0;
  std::vector<double> window_start_s, window_rmse_ekf_m, window_rmse_dkf_m;  ///< 20 s windows
};

struct EmIteration {
  int iteration = 0;  ///< 0: trained on the EKF's posteriors
  double best_val_loss = 0.0;
  double one_step_rmse_m = 0.0;
  std::vector<eval::OutageSummary> summary;  ///< the outage study on the test part with this model
};

struct VariantResult {
  Variant variant;
  TrainOutcome training;
  OneStepMetrics one_step;
  std::vector<eval::OutageResult> outages;
  std::vector<eval::OutageSummary> summary;
  double seconds_per_prediction = 0.0;  ///< mean wall time of one modelling-step prediction
  std::vector<EmIteration> em;          ///< empty without EM
};

struct DeepJobResult {
  double t_split_s = 0.0, t_end_s = 0.0;
  std::vector<eval::OutageResult> ekf_outages;
  std::vector<eval::OutageSummary> ekf_summary;
  std::vector<VariantResult> variants;
};

using Progress = std::function<void(const std::string& variant, const learn::EpochReport&)>;

DeepJobResult run_deep_job(const Dataset& ds, const pipeline::Options& ekf,
                           const SplitOptions& split, const std::vector<Variant>& variants,
                           const Progress& progress = {});

/// One-step metrics of a trained model on a series (exposed for tests).
OneStepMetrics one_step_metrics(const learn::SequenceModel<float>& model,
                                const PosteriorSeries& test, const FeatureOptions& f, int T,
                                double window_s = 20.0);

}  // namespace dkf::deep
