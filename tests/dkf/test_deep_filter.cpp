// The deep Kalman filter's modelling step: windows, training on a learnable correction series,
// streaming prediction, the model file round trip, and the deep: configuration section.
#include <gtest/gtest.h>

#include "../io/test_util.hpp"
#include "app/config/config.hpp"
#include "app/config/deep_config.hpp"
#include "dkf/learned_step.hpp"
#include "dkf/training.hpp"
#include "dkf/training_data.hpp"
#include "io/model/model_file.hpp"
#include "sim/scenarios.hpp"
#include "sim/simulate.hpp"

using namespace dkf;
using namespace dkf::deep;

namespace {

/// A series of GNSS epochs whose position corrections follow a deterministic non-linear recurrence
/// that a one-step model can learn (and a zero prediction cannot).
std::vector<filter::EpochRecord> series(int n, double dt = 0.1) {
  std::vector<filter::EpochRecord> r;
  double a = 0.01, b = -0.004;
  for (int i = 0; i < n; ++i) {
    filter::EpochRecord e;
    e.index = static_cast<std::size_t>(i);
    e.t_s = i * dt;
    e.gnss_due = e.gnss_used = true;
    const double na = 0.9 * a - 0.5 * b + 0.002 * std::sin(0.3 * i);
    const double nb = 0.8 * b + 0.3 * std::tanh(30.0 * a) * 0.01;
    a = na;
    b = nb;
    e.dx_posterior(0) = a;
    e.dx_posterior(1) = b;
    e.dx_posterior(2) = 0.5 * a * b * 100.0;
    r.push_back(e);
  }
  return r;
}

ModelOptions small_model() {
  ModelOptions m = app::preset_variant("fast").model;
  m.hidden_sizes = {16};
  m.trainer.epochs = 30;
  return m;
}

}  // namespace

TEST(DeepWindows, SlidingWindowsAreOneStepAheadAndSkipBreaks) {
  auto recs = series(50);
  // A hole: drop epochs 20..24 (as an outage or a data gap would).
  recs.erase(recs.begin() + 20, recs.begin() + 25);
  const PosteriorSeries s = posterior_series(recs, 0.0, 100.0);
  ASSERT_EQ(s.breaks.size(), 1u);
  FeatureOptions f;
  f.outputs = Outputs::kPos3;
  const int T = 5;
  const WindowSet w = make_windows(s, f, T);
  // Windows may not span the break at series index 20: starts 0..14 and 20..39.
  EXPECT_EQ(w.inputs.count(), 15 + 20);
  // Target at step t of window 0 is the input of step t + 1.
  EXPECT_FLOAT_EQ(w.targets.data(0, 0), w.inputs.data(0, 1));
  EXPECT_FLOAT_EQ(w.targets.data(2, 3), w.inputs.data(2, 4));
}

TEST(DeepTraining, LearnsALearnableCorrectionSeriesAndBeatsTheZeroPrediction) {
  const auto recs = series(3000);
  const auto train = posterior_series(recs, 0.0, 200.0);
  const auto val = posterior_series(recs, 200.0, 250.0);
  const auto test = posterior_series(recs, 250.0, 300.0);
  FeatureOptions f;
  f.outputs = Outputs::kPos3;
  const ModelOptions m = small_model();
  const TrainOutcome out = train_model(train, val, f, m);
  const OneStepMetrics met = one_step_metrics(*out.model, test, f, m.sequence_length);
  std::printf("one-step RMSE: zero prediction %.5f m, learned %.5f m\n", met.rmse_ekf_m,
              met.rmse_dkf_m);
  EXPECT_LT(met.rmse_dkf_m, 0.3 * met.rmse_ekf_m);
}

TEST(DeepTraining, SameSeedSameModel) {
  const auto recs = series(800);
  const auto train = posterior_series(recs, 0.0, 60.0);
  const auto val = posterior_series(recs, 60.0, 80.0);
  FeatureOptions f;
  f.outputs = Outputs::kPos3;
  ModelOptions m = small_model();
  m.trainer.epochs = 5;
  const auto a = train_model(train, val, f, m), b = train_model(train, val, f, m);
  EXPECT_EQ(a.model->parameters(), b.model->parameters());
}

TEST(LearnedStep, StreamingPredictionEqualsTheBatchPredictionAndClosesTheLoop) {
  const auto recs = series(1200);
  const auto train = posterior_series(recs, 0.0, 80.0);
  const auto val = posterior_series(recs, 80.0, 100.0);
  FeatureOptions f;
  f.outputs = Outputs::kPos3;
  ModelOptions m = small_model();
  m.trainer.epochs = 5;
  const auto out = train_model(train, val, f, m);
  LearnedStep step(out.model, f, m.sequence_length);
  // Not enough history yet: the EKF's prior stays.
  EXPECT_FALSE(step.predict(recs[0]).has_value());
  for (int i = 0; i < 20; ++i) step.observe(recs[static_cast<std::size_t>(i)]);
  const auto p = step.predict(recs[20]);
  ASSERT_TRUE(p.has_value());
  // The same prediction from the batch path: the window of the last T observed epochs.
  learn::Mat<float> X(f.input_size(), m.sequence_length);
  for (int t = 0; t < m.sequence_length; ++t)
    X.col(t) =
        input_vector(f, recs[static_cast<std::size_t>(20 - m.sequence_length + t)].dx_posterior,
                     recs[static_cast<std::size_t>(20 - m.sequence_length + t)]);
  learn::SequenceModel<float> copy = *out.model;
  const learn::Mat<float> Y = copy.predict(X, m.sequence_length, 1);
  EXPECT_NEAR(p->dx(0), Y(0, m.sequence_length - 1), 1e-7);
  EXPECT_EQ(p->dx(3), 0.0);  // unmodelled states stay zero
  // A clone continues identically.
  auto c = step.clone();
  const auto p1 = step.predict(recs[21]);
  const auto p2 = c->predict(recs[21]);
  EXPECT_EQ(p1->dx, p2->dx);
}

TEST(DeepModelFile, MetadataRoundTripRestoresTheFeatures) {
  const auto recs = series(600);
  FeatureOptions f;
  f.outputs = Outputs::kPosVel6;
  f.inputs = Inputs::kErrorsImuNav;
  f.target = Target::kIncrement;
  ModelOptions m = small_model();
  m.trainer.epochs = 2;
  m.sequence_length = 7;
  const auto out =
      train_model(posterior_series(recs, 0.0, 40.0), posterior_series(recs, 40.0, 60.0), f, m);
  dkf::test::TempDir d;
  io::write_model_file(d.path() / "m.dkfm", *out.model);
  const auto back = io::read_model_file(d.path() / "m.dkfm");
  int T = 0;
  const FeatureOptions g = features_from_metadata(back, T);
  EXPECT_EQ(T, 7);
  EXPECT_EQ(g.outputs, Outputs::kPosVel6);
  EXPECT_EQ(g.inputs, Inputs::kErrorsImuNav);
  EXPECT_EQ(g.target, Target::kIncrement);
  EXPECT_EQ(g.targets_from, TargetSource::kFilter);
}

// Smoothed targets: the series carries the smoother's estimates (not the filter's x+), the windows'
// targets use them and the inputs stay the filter's, each interval is smoothed on its own, and
// the model's metadata says where its targets came from.
TEST(DeepTraining, SmoothedTargetsReplaceOnlyTheTargets) {
  auto recs = series(120);
  std::vector<filter::SmootherNode> nodes;
  for (const auto& r : recs) {
    filter::SmootherNode n;
    n.record_index = r.index;
    n.t_s = r.t_s;
    n.gnss = true;
    n.dx_post = r.dx_posterior;
    n.P_prior = 2.0 * filter::Mat15::Identity();
    n.P_post = filter::Mat15::Identity();
    n.Phi_from_prev = filter::Mat15::Identity();
    nodes.push_back(n);
  }
  const PosteriorSeries f = posterior_series(recs, 0.0, 8.0);
  const PosteriorSeries s = smoothed_series(recs, nodes, 0.0, 8.0);
  ASSERT_EQ(s.epochs.size(), f.epochs.size());
  ASSERT_EQ(s.target_state.size(), s.epochs.size());
  // P+ = I, P- = 2I, Phi = I: C = I/2, so s_k = (s_{k+1} + x+_{k+1}) / 2 backwards from s_last = 0,
  // and the target is the per-event correction c_k = x+_k + s_k - s_{k-1} (c_0 = x+_0 + s_0).
  const std::size_t n = s.epochs.size();
  std::vector<double> sk(n, 0.0);
  for (std::size_t k = n - 1; k-- > 0;) sk[k] = 0.5 * (sk[k + 1] + recs[k + 1].dx_posterior(0));
  for (std::size_t k = 0; k < n; ++k)
    EXPECT_NEAR(s.target(k)(0), recs[k].dx_posterior(0) + sk[k] - (k > 0 ? sk[k - 1] : 0.0), 1e-15)
        << k;
  FeatureOptions fo;
  fo.outputs = Outputs::kPos3;
  fo.targets_from = TargetSource::kSmoother;
  const WindowSet w = make_windows(s, fo, 5);
  EXPECT_FLOAT_EQ(w.inputs.data(0, 0), static_cast<float>(recs[0].dx_posterior(0)));
  EXPECT_FLOAT_EQ(w.targets.data(0, 0), static_cast<float>(s.target(1)(0)));
  EXPECT_NE(w.targets.data(0, 0), w.inputs.data(0, 1));
  // The validation interval is smoothed apart: its first epoch has no smoothed predecessor.
  const PosteriorSeries v = training_series(recs, nodes, fo, 8.0, 12.0);
  const PosteriorSeries v_alone = smoothed_series(
      std::vector<filter::EpochRecord>(recs.begin() + 80, recs.begin() + 120),
      std::vector<filter::SmootherNode>(nodes.begin() + 80, nodes.begin() + 120), 0.0, 100.0);
  ASSERT_EQ(v.epochs.size(), v_alone.epochs.size());
  EXPECT_DOUBLE_EQ(v.target(0)(0), v_alone.target(0)(0));
  // Joining a filtered and a smoothed series keeps one target per epoch.
  PosteriorSeries j = f;
  append_series(j, v);
  ASSERT_EQ(j.target_state.size(), j.epochs.size());
  EXPECT_DOUBLE_EQ(j.target(0)(0), f.epochs[0].dx_posterior(0));

  ModelOptions m = small_model();
  m.trainer.epochs = 1;
  m.sequence_length = 5;
  const auto out = train_model(s, v, fo, m);
  int T = 0;
  EXPECT_EQ(features_from_metadata(*out.model, T).targets_from, TargetSource::kSmoother);
  // Without the smoother's events the epochs cannot be smoothed: a clear error, not zeros.
  EXPECT_THROW(smoothed_series(recs, {}, 0.0, 8.0), NumericalError);
}

TEST(DeepConfig, ParsesVariantsAndRejectsBadKeys) {
  const auto c = app::parse_deep_config(R"(
deep:
  preset: fast
  split: {train_fraction: 0.7, outage_lengths_s: [10, 30]}
  variants:
    - {name: a, cell: gru, sequence_length: 20, outputs: nav9, inputs: errors+imu, loss: gaussian_nll}
    - {name: p, preset: paper}
)",
                                        "d.yaml");
  ASSERT_EQ(c.variants.size(), 2u);
  EXPECT_EQ(c.variants[0].model.cell, learn::CellType::Gru);
  EXPECT_EQ(c.variants[0].model.sequence_length, 20);
  EXPECT_EQ(c.variants[0].features.outputs, Outputs::kNav9);
  EXPECT_EQ(c.variants[0].model.loss, learn::LossType::GaussianNll);
  EXPECT_EQ(c.variants[1].model.hidden_sizes, std::vector<int>{3000});
  EXPECT_EQ(c.variants[1].model.trainer.batch_size, 800);
  EXPECT_DOUBLE_EQ(c.variants[1].model.trainer.optimizer.learning_rate, 0.05);
  EXPECT_DOUBLE_EQ(c.split.train_fraction, 0.7);
  dkf::test::expect_input_error(
      [] { app::parse_deep_config("deep: {variants: [{name: x, cel: rnn}]}\n", "d.yaml"); },
      {"d.yaml:1", "deep.variants[0].cel", "unknown key"});
  dkf::test::expect_input_error(
      [] { app::parse_deep_config("deep: {variants: [{outputs: pos4}]}\n", "d.yaml"); },
      {"deep.variants[0].outputs", "pos4"});
  dkf::test::expect_input_error(
      [] { app::parse_deep_config("deep: {split: {train_fraction: 1.5}}\n", "d.yaml"); },
      {"deep.split.train_fraction"});
  dkf::test::expect_input_error(
      [] { app::parse_deep_config("deep: {variants: [{targets_from: rts}]}\n", "d.yaml"); },
      {"deep.variants[0].targets_from", "'rts' is not filter or smoother"});
  EXPECT_EQ(app::parse_deep_config("deep: {variants: [{targets_from: smoother}]}\n", "d.yaml")
                .variants[0]
                .features.targets_from,
            TargetSource::kSmoother);
  dkf::test::expect_input_error([] { app::parse_deep_config("deep: {preset: huge}\n", "d.yaml"); },
                                {"huge"});
}

// The E step over several data sets: each is split in time on its own, windows never span two
// sets, and the description names each set's interval and where the targets came from.
TEST(DeepTrainingData, SplitsEachSetInTimeAndBreaksBetweenSets) {
  sim::SimConfig cfg;
  cfg.profile = sim::city_drive();
  cfg.duration_s = 60.0;
  cfg.imu_rate_hz = 20.0;
  cfg.gnss.rate_hz = 5.0;
  Dataset a = sim::simulate(cfg).data, b = a;
  a.name = "first";
  b.name = "second";
  pipeline::Options run = app::default_run_config().run;
  FeatureOptions f;
  f.outputs = Outputs::kPos3;
  f.targets_from = TargetSource::kSmoother;
  const TrainingData d = collect_training_data({&a, &b}, run, f, 0.25, 50.0);
  ASSERT_EQ(d.parts.size(), 2u);
  EXPECT_DOUBLE_EQ(d.parts[0].t_end_s, 50.0);
  EXPECT_NEAR(d.parts[0].t_split_s, 50.0 - 0.25 * 50.0, 0.1);
  for (const auto& e : d.train.epochs) EXPECT_LT(e.t_s, d.parts[0].t_split_s);
  for (const auto& e : d.val.epochs) EXPECT_GE(e.t_s, d.parts[0].t_split_s);
  // One break where the second set starts, in each series; the targets are the smoother's.
  EXPECT_EQ(d.train.breaks.size(), 1u);
  EXPECT_EQ(d.val.breaks.size(), 1u);
  EXPECT_EQ(d.train.target_state.size(), d.train.epochs.size());
  const std::string s = d.description();
  EXPECT_NE(s.find("first t in [0.0, 50.0) s; second"), std::string::npos) << s;
  EXPECT_NE(s.find("targets from the RTS smoother"), std::string::npos) << s;
}
