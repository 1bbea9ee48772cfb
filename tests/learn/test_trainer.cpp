// Optimizers, the training loop and streaming inference.
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "learn/data_parallel.hpp"
#include "learn/trainer.hpp"
#include "test_helpers.hpp"

using namespace dkf::learn;
using dkf::learn::testing::random_matrix;
using dkf::learn::testing::toy_task;

TEST(Optimizer, SgdFollowsTorchDecay) {
  OptimizerOptions o;
  o.learning_rate = 0.05;
  o.lr_decay = 5e-3;
  Optimizer<double> opt(o, 2);
  Vec<double> p = Vec<double>::Zero(2), g(2);
  g << 1.0, -2.0;
  double expect = 0;
  for (int k = 0; k < 50; ++k) {
    expect -= 0.05 / (1.0 + k * 5e-3);
    opt.step(p, g);
  }
  EXPECT_NEAR(p[0], expect, 1e-12);
  EXPECT_NEAR(p[1], -2 * expect, 1e-12);
}

TEST(Optimizer, SgdMomentumAsTorch) {
  OptimizerOptions o;
  o.learning_rate = 0.1;
  o.lr_decay = 0;
  o.momentum = 0.9;
  Optimizer<double> opt(o, 1);
  Vec<double> p = Vec<double>::Zero(1), g = Vec<double>::Ones(1);
  double v = 0, x = 0;
  for (int k = 0; k < 10; ++k) {
    v = 0.9 * v + 1.0;
    x -= 0.1 * v;
    opt.step(p, g);
  }
  EXPECT_NEAR(p[0], x, 1e-12);
}

TEST(Optimizer, AdamFirstStepIsLearningRateTimesSign) {
  OptimizerOptions o;
  o.type = OptimizerType::Adam;
  o.learning_rate = 1e-2;
  o.lr_decay = 0;
  Optimizer<double> opt(o, 2);
  Vec<double> p = Vec<double>::Zero(2), g(2);
  g << 3.0, -0.5;
  opt.step(p, g);
  EXPECT_NEAR(p[0], -1e-2, 1e-9);
  EXPECT_NEAR(p[1], 1e-2, 1e-9);
}

TEST(Optimizer, ClipScalesToMaxNorm) {
  Vec<double> g(2);
  g << 3.0, 4.0;
  EXPECT_DOUBLE_EQ(clip_grad_norm(g, 1.0), 5.0);
  EXPECT_NEAR(g.norm(), 1.0, 1e-6);
  Vec<double> h(2);
  h << 0.3, 0.4;
  clip_grad_norm(h, 1.0);
  EXPECT_DOUBLE_EQ(h[1], 0.4);
}

namespace {
ModelSpec small_spec(CellType c) {
  ModelSpec s;
  s.cell = c;
  s.input_size = 2;
  s.hidden_sizes = {8};
  s.output_size = 1;
  return s;
}
TrainerOptions small_options() {
  TrainerOptions o;
  o.optimizer.type = OptimizerType::Adam;
  o.optimizer.learning_rate = 1e-2;
  o.optimizer.lr_decay = 0;
  o.batch_size = 16;
  o.epochs = 4;
  o.seed = 42;
  o.validation_fraction = 0.25;
  return o;
}
}  // namespace

TEST(Trainer, SameSeedSameResultBitForBit) {
  SequenceSet<float> in, out;
  toy_task(80, 12, 3, in, out);
  SequenceModel<float> a(small_spec(CellType::Lstm), 5), b(small_spec(CellType::Lstm), 5),
      c(small_spec(CellType::Lstm), 5);
  Trainer<float>(a, small_options()).fit(in, out);
  Trainer<float>(b, small_options()).fit(in, out);
  auto other = small_options();
  other.seed = 43;
  Trainer<float>(c, other).fit(in, out);
  EXPECT_TRUE((a.parameters().array() == b.parameters().array()).all());
  EXPECT_FALSE((a.parameters().array() == c.parameters().array()).all());
}

TEST(Trainer, LearnsAndReducesTheLoss) {
  SequenceSet<float> in, out;
  toy_task(200, 12, 3, in, out);
  for (CellType cell : {CellType::Rnn, CellType::Lstm, CellType::Gru}) {
    SequenceModel<float> m(small_spec(cell), 5);
    auto o = small_options();
    o.epochs = 15;
    const auto r = Trainer<float>(m, o).fit(in, out);
    // The target variance is 1 in normalized units; a model that learned the filter does far
    // better.
    EXPECT_LT(r.best_val_loss, 0.1) << to_string(cell);
    EXPECT_LT(r.history.back().train_loss, r.history.front().train_loss) << to_string(cell);
  }
}

TEST(Trainer, ResumedRunEqualsUninterrupted) {
  SequenceSet<float> in, out;
  toy_task(64, 10, 4, in, out);
  auto o = small_options();
  o.epochs = 4;
  SequenceModel<float> straight(small_spec(CellType::Gru), 9);
  Trainer<float>(straight, o).fit(in, out);

  SequenceModel<float> part(small_spec(CellType::Gru), 9);
  Vec<float> ckpt_params;
  TrainerState<float> ckpt;
  {
    Trainer<float> t(part, o);
    t.on_epoch_end = [&](const EpochReport& r, const SequenceModel<float>& m,
                         const TrainerState<float>& s) {
      if (r.epoch == 1) ckpt_params = m.parameters(), ckpt = s;
    };
    t.fit(in, out);
  }
  SequenceModel<float> resumed(small_spec(CellType::Gru), 1234);
  resumed.parameters() = ckpt_params;
  Trainer<float> t(resumed, o);
  t.resume(ckpt);
  const auto r = t.fit(in, out);
  EXPECT_EQ(r.history.front().epoch, 2);
  EXPECT_TRUE((resumed.parameters().array() == straight.parameters().array()).all());
}

TEST(Trainer, EarlyStoppingKeepsTheBestEpoch) {
  SequenceSet<float> in, out;
  toy_task(64, 10, 4, in, out);
  auto o = small_options();
  o.optimizer.learning_rate = 0.3;  // large enough to overshoot, so the validation loss rises
  o.epochs = 30;
  o.patience = 2;
  SequenceModel<float> m(small_spec(CellType::Lstm), 9);
  Vec<float> best;
  Trainer<float> t(m, o);
  t.on_epoch_end = [&](const EpochReport& r, const SequenceModel<float>& mm,
                       const TrainerState<float>&) {
    if (r.best) best = mm.parameters();
  };
  const auto r = t.fit(in, out);
  ASSERT_TRUE(r.stopped_early);
  EXPECT_EQ(int(r.history.size()), r.best_epoch + 1 + o.patience);
  EXPECT_TRUE((m.parameters().array() == best.array()).all());
}

TEST(Trainer, NormalizerSeesOnlyTrainingData) {
  SequenceSet<float> in, out, vin, vout;
  toy_task(40, 8, 4, in, out);
  toy_task(20, 8, 5, vin, vout);
  vin.data.array() += 100.0f;  // a validation set far away must not move the statistics
  SequenceModel<float> m(small_spec(CellType::Rnn), 1);
  auto o = small_options();
  o.epochs = 1;
  Trainer<float>(m, o).fit(in, out, &vin, &vout);
  const Vec<float> mean = in.data.rowwise().mean();
  EXPECT_NEAR(m.input_normalizer.mean[0], mean[0], 1e-5);
  EXPECT_NEAR(m.input_normalizer.mean[1], mean[1], 1e-5);
}

TEST(Trainer, TruncatedBpttTrains) {
  SequenceSet<float> in, out;
  toy_task(120, 40, 6, in, out);
  SequenceModel<float> m(small_spec(CellType::Lstm), 2);
  auto o = small_options();
  o.epochs = 8;
  o.tbptt_length = 10;
  o.clip_norm = 1.0;
  const auto r = Trainer<float>(m, o).fit(in, out);
  EXPECT_LT(r.best_val_loss, 0.2);
}

TEST(Trainer, RejectsMismatchedData) {
  SequenceSet<float> in, out;
  toy_task(10, 5, 1, in, out);
  SequenceModel<float> m(small_spec(CellType::Lstm), 2);
  out.data.conservativeResize(1, out.data.cols() - 5);
  EXPECT_THROW(Trainer<float>(m, small_options()).fit(in, out), dkf::InputError);
}

class Streaming : public ::testing::TestWithParam<CellType> {};

TEST_P(Streaming, StepByStepEqualsTheBatch) {
  ModelSpec s;
  s.cell = GetParam();
  s.input_size = 3;
  s.hidden_sizes = {6, 5};
  s.output_size = 2;
  s.loss = LossType::GaussianNll;
  SequenceModel<double> m(s, 3);
  m.input_normalizer.mean = Vec<double>::Constant(3, 0.5);
  m.input_normalizer.std = Vec<double>::Constant(3, 2.0);
  m.output_normalizer.mean = Vec<double>::Constant(2, -1.0);
  m.output_normalizer.std = Vec<double>::Constant(2, 3.0);
  const int T = 7;
  const Mat<double> X = random_matrix<double>(3, T, 8);
  const Mat<double> batch = m.predict(X, T, 1);
  for (int round = 0; round < 2; ++round) {
    m.reset_state();
    for (int t = 0; t < T; ++t) {
      const Vec<double> y = m.step(X.col(t));
      EXPECT_LT((y - batch.col(t)).norm(), 1e-12 * (1 + y.norm())) << "step " << t;
      EXPECT_GT(y[3], 0.0);  // a standard deviation
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllLayers, Streaming,
                         ::testing::Values(CellType::Rnn, CellType::Lstm, CellType::Gru));

TEST(DataParallel, SplitBatchGivesTheSameGradient) {
  ModelSpec s = small_spec(CellType::Lstm);
  SequenceModel<double> whole(s, 3), split(s, 3);
  const int T = 6, B = 7;
  const Mat<double> X = random_matrix<double>(2, T * B, 1);
  const Mat<double> Y = random_matrix<double>(1, T * B, 2);
  whole.zero_grad();
  whole.forward(X, T, B);
  const double L = whole.backward(Y);
  // Second chunk from the carried state, as truncated BPTT does.
  const RecurrentState<double> carry = whole.final_state();
  whole.forward(X, T, B, &carry);
  const double L2 = whole.backward(Y);
  DataParallel<double> dp(split, 3);
  split.zero_grad();
  dp.forward(X, T, B);
  const double Ls = dp.backward(Y);
  dp.forward(X, T, B, true);
  const double Ls2 = dp.backward(Y);
  EXPECT_NEAR(L, Ls, 1e-12);
  EXPECT_NEAR(L2, Ls2, 1e-12);
  EXPECT_LT((whole.gradients() - split.gradients()).norm(), 1e-12 * whole.gradients().norm());
}

TEST(Trainer, TwoThreadsAreReproducibleAndLearn) {
  SequenceSet<float> in, out;
  toy_task(120, 12, 3, in, out);
  auto o = small_options();
  o.threads = 2;
  o.epochs = 10;
  SequenceModel<float> a(small_spec(CellType::Gru), 5), b(small_spec(CellType::Gru), 5);
  const auto r = Trainer<float>(a, o).fit(in, out);
  Trainer<float>(b, o).fit(in, out);
  EXPECT_TRUE((a.parameters().array() == b.parameters().array()).all());
  EXPECT_LT(r.best_val_loss, 0.15);
}

TEST(Trainer, ProgressLineShowsEpochLossesAndTimeLeft) {
  EpochReport r;
  r.epoch = 2;
  r.epochs = 50;
  r.train_loss = 0.0123;
  r.val_loss = 0.015;
  r.best = true;
  r.learning_rate = 0.0499;
  r.elapsed_s = 12.3;
  r.remaining_s = 185;
  const std::string s = progress_line(r);
  EXPECT_NE(s.find("epoch 3/50"), std::string::npos) << s;
  EXPECT_NE(s.find("loss 0.0123"), std::string::npos) << s;
  EXPECT_NE(s.find("val 0.015"), std::string::npos) << s;
  EXPECT_NE(s.find(" *"), std::string::npos) << s;
  EXPECT_NE(s.find("3:05 left"), std::string::npos) << s;
}

TEST(Trainer, RestoresTheCallersThreadCount) {
  SequenceSet<float> in, out;
  toy_task(20, 5, 1, in, out);
  SequenceModel<float> m(small_spec(CellType::Rnn), 2);
  auto o = small_options();
  o.epochs = 1;
  o.threads = 2;
  set_num_threads(1);
  Trainer<float>(m, o).fit(in, out);
  EXPECT_EQ(num_threads(), 1);
}
