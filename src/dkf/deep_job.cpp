#include "dkf/deep_job.hpp"

#include <algorithm>
#include <chrono>

#include "dkf/learned_step.hpp"
#include "eval/statistics.hpp"
#include "pipeline/job.hpp"

namespace dkf::deep {

OneStepMetrics one_step_metrics(const learn::SequenceModel<float>& model_in,
                                const PosteriorSeries& test, const FeatureOptions& f, int T,
                                double window_s) {
  learn::SequenceModel<float> model = model_in;
  const WindowSet w = make_windows(test, f, T);
  OneStepMetrics m;
  const Eigen::Index N = w.inputs.count();
  if (N == 0) return m;
  // The last step of each window predicts the epoch after it; the windows start at consecutive
  // epochs, so together they predict every test epoch once (after the first T).
  std::vector<double> t, e_ekf, e_dkf;
  const Eigen::Index chunk = 512;
  for (Eigen::Index n0 = 0; n0 < N; n0 += chunk) {
    const Eigen::Index B = std::min(chunk, N - n0);
    // learn's batched layout is time-major (column t * B + b); the set is sequence-major.
    learn::Mat<float> X(f.input_size(), B * T);
    for (Eigen::Index b = 0; b < B; ++b)
      for (int k = 0; k < T; ++k) X.col(k * B + b) = w.inputs.data.col((n0 + b) * T + k);
    const learn::Mat<float> Y = model.predict(X, T, static_cast<int>(B));
    for (Eigen::Index b = 0; b < B; ++b) {
      const Eigen::VectorXf y = Y.col((T - 1) * B + b).head(f.output_size());
      const Eigen::VectorXf target = w.targets.data.col((n0 + b) * T + T - 1);
      // Position components of x+ (the corrections): the error of predicting them.
      Eigen::Vector3f truth_pos = target.head<3>(), pred_pos = y.head<3>();
      if (f.target == Target::kIncrement) {
        const Eigen::VectorXf u = w.inputs.data.col((n0 + b) * T + T - 1);
        truth_pos += u.head<3>();
        pred_pos += u.head<3>();
      }
      t.push_back(0.0);
      e_ekf.push_back(truth_pos.norm());
      e_dkf.push_back((truth_pos - pred_pos).norm());
    }
  }
  // Times of the predicted epochs, in window order (the same order make_windows used).
  {
    std::size_t k = 0, next_break = 0;
    for (std::size_t i = 0; i + static_cast<std::size_t>(T) < test.epochs.size() && k < t.size();
         ++i) {
      while (next_break < test.breaks.size() && test.breaks[next_break] <= i) ++next_break;
      if (next_break < test.breaks.size() &&
          test.breaks[next_break] <= i + static_cast<std::size_t>(T))
        continue;
      t[k++] = test.epochs[i + static_cast<std::size_t>(T)].t_s;
    }
  }
  m.rmse_ekf_m = eval::rms(e_ekf);
  m.rmse_dkf_m = eval::rms(e_dkf);
  double w0 = t.front();
  std::vector<double> a, b;
  for (std::size_t i = 0; i <= t.size(); ++i) {
    if (i == t.size() || t[i] >= w0 + window_s) {
      if (!a.empty()) {
        m.window_start_s.push_back(w0);
        m.window_rmse_ekf_m.push_back(eval::rms(a));
        m.window_rmse_dkf_m.push_back(eval::rms(b));
      }
      if (i == t.size()) break;
      w0 += window_s * std::floor((t[i] - w0) / window_s);
      a.clear();
      b.clear();
    }
    a.push_back(e_ekf[i]);
    b.push_back(e_dkf[i]);
  }
  return m;
}

namespace {

/// The drive filtered with GNSS throughout, every epoch kept (and the smoother's update events when
/// asked), with the modelling step make_step attached if any.
pipeline::JobResult filter_with_gnss(const Dataset& ds, const pipeline::Options& opt,
                                     const pipeline::StepFactory& make_step = {}) {
  eval::StudyPlan no_study;
  no_study.enabled = false;
  return pipeline::run_in_memory(ds, opt, no_study, make_step);
}

}  // namespace

DeepJobResult run_deep_job(const Dataset& ds, const pipeline::Options& ekf_opt,
                           const SplitOptions& split, const std::vector<Variant>& variants,
                           const Progress& progress) {
  DeepJobResult res;
  pipeline::Options opt = ekf_opt;
  opt.filter.outages = filter::OutageSchedule{};

  // E step: the EKF with GNSS throughout gives the posteriors (and, for smoothed targets, the
  // update events the RTS smoother runs back over).
  pipeline::Options o = opt;
  o.filter.record_smoother_nodes = std::any_of(
      variants.begin(), variants.end(),
      [](const Variant& v) { return v.features.targets_from == TargetSource::kSmoother; });
  const pipeline::JobResult e0 = filter_with_gnss(ds, o);
  const std::vector<filter::EpochRecord>& records = e0.records;
  const std::vector<filter::SmootherNode>& nodes = e0.smoother_nodes;
  const double t0 = records.front().t_s, t1 = records.back().t_s;
  res.t_split_s = t0 + split.train_fraction * (t1 - t0);
  res.t_end_s = t1;
  const double t_val = res.t_split_s - split.validation_fraction * (res.t_split_s - t0);
  const PosteriorSeries test = posterior_series(records, res.t_split_s, t1 + 1.0);

  // The outage study on the test part: the same windows for the EKF and every model.
  eval::StudyPlan plan;
  plan.windows = eval::plan_outages(split.outage_lengths_s, split.outages_per_length,
                                    res.t_split_s + split.test_margin_s, t1 - 1.0, e0.time_report);
  const auto study = [&](const pipeline::StepFactory& make_step) {
    if (plan.windows.empty()) return std::vector<eval::OutageResult>{};
    return pipeline::run_in_memory(ds, opt, plan, make_step).study;
  };
  res.ekf_outages = study({});
  res.ekf_summary = eval::summarize_outages(res.ekf_outages);

  for (const Variant& v : variants) {
    VariantResult vr;
    vr.variant = v;
    vr.training = train_model(training_series(records, nodes, v.features, t0, t_val),
                              training_series(records, nodes, v.features, t_val, res.t_split_s),
                              v.features, v.model, [&](const learn::EpochReport& e) {
                                if (progress) progress(v.name, e);
                              });
    vr.one_step = one_step_metrics(*vr.training.model, test, v.features, v.model.sequence_length);
    const auto step_of = [&](const std::shared_ptr<learn::SequenceModel<float>>& model) {
      return [&v, model]() -> std::unique_ptr<filter::ModellingStep> {
        return std::make_unique<LearnedStep>(model, v.features, v.model.sequence_length);
      };
    };
    vr.outages = study(step_of(vr.training.model));
    vr.summary = eval::summarize_outages(vr.outages);
    if (split.em_iterations > 0) {
      vr.em.push_back({0, vr.training.history.best_val_loss, vr.one_step.rmse_dkf_m, vr.summary});
      std::shared_ptr<learn::SequenceModel<float>> model = vr.training.model;
      for (int k = 1; k <= split.em_iterations; ++k) {
        // E step: the posteriors of the drive filtered with the current model as the prior (GNSS
        // throughout).
        pipeline::Options oe = opt;
        oe.filter.record_smoother_nodes = v.features.targets_from == TargetSource::kSmoother;
        oe.filter.model_prior_with_gnss = true;
        const pipeline::JobResult ek = filter_with_gnss(ds, oe, step_of(model));
        const std::vector<filter::EpochRecord>& rec_k = ek.records;
        // M step: retrain on them (the injected priors are known inputs to the smoother).
        const TrainOutcome t =
            train_model(training_series(rec_k, ek.smoother_nodes, v.features, t0, t_val),
                        training_series(rec_k, ek.smoother_nodes, v.features, t_val, res.t_split_s),
                        v.features, v.model, [&](const learn::EpochReport& ep) {
                          if (progress) progress(v.name + " EM" + std::to_string(k), ep);
                        });
        model = t.model;
        EmIteration it;
        it.iteration = k;
        it.best_val_loss = t.history.best_val_loss;
        it.one_step_rmse_m =
            one_step_metrics(*model, posterior_series(rec_k, res.t_split_s, t1 + 1.0), v.features,
                             v.model.sequence_length)
                .rmse_dkf_m;
        it.summary = eval::summarize_outages(study(step_of(model)));
        vr.em.push_back(it);
      }
    }
    // Cost of one prediction, measured over a few hundred calls.
    {
      LearnedStep s(vr.training.model, v.features, v.model.sequence_length);
      for (std::size_t i = 0;
           i < static_cast<std::size_t>(v.model.sequence_length) && i < test.epochs.size(); ++i)
        s.observe(test.epochs[i]);
      const int n = 300;
      const auto a = std::chrono::steady_clock::now();
      for (int i = 0; i < n; ++i) (void)s.predict(test.epochs.back());
      vr.seconds_per_prediction =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count() /
          static_cast<double>(n);
    }
    res.variants.push_back(std::move(vr));
  }
  return res;
}

}  // namespace dkf::deep
