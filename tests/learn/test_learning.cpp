// Learning a non-linear dynamical system with a hidden variable, and the simple RNN's trouble with
// long sequences (vanishing gradients) that made the paper move to the LSTM (Section 3, Fig. 6-7).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "learn/trainer.hpp"

using namespace dkf::learn;

namespace {

constexpr double kOmega = 2 * std::numbers::pi / 12.0;  // a period of 12 steps

/// A Duffing oscillator x'' = -w^2 x - 0.5 x^3 - 2 zeta w x' + kicks, integrated with 10
/// sub-steps per sample. `zeta(t)` is the hidden damping; only the noisy position is observed.
template <class Zeta>
std::vector<double> oscillate(int T, double x0, double v0, Zeta zeta, double kick_sd,
                              double noise_sd, std::mt19937_64& rng) {
  std::normal_distribution<double> n01(0, 1);
  std::vector<double> obs(T + 1);
  double x = x0, v = v0;
  const double h = 0.1;
  for (int t = 0; t <= T; ++t) {
    obs[t] = x + noise_sd * n01(rng);
    const double z = zeta(t);
    for (int k = 0; k < 10; ++k) {
      v += h * (-kOmega * kOmega * x - 0.5 * x * x * x - 2 * z * kOmega * v);
      x += h * v;
    }
    v += kick_sd * n01(rng);
  }
  return obs;
}

/// Next-step prediction (the paper's Figure 4): input the observed position, target the next one,
/// while the damping drifts slowly and unobserved.
void drift_task(int n, int T, std::uint64_t seed, SequenceSet<float>& in, SequenceSet<float>& out) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  in.length = out.length = T;
  in.data.resize(1, Eigen::Index(n) * T);
  out.data.resize(1, Eigen::Index(n) * T);
  for (int s = 0; s < n; ++s) {
    const double z0 = 0.05 + 0.15 * u(rng), phase = 2 * std::numbers::pi * u(rng);
    auto zeta = [&](int t) {
      return z0 * (1 + 0.8 * std::sin(2 * std::numbers::pi * t / 150.0 + phase));
    };
    const auto obs = oscillate(T, 2 * u(rng) - 1, 0.3 * (2 * u(rng) - 1), zeta, 0.05, 0.01, rng);
    for (int t = 0; t < T; ++t) {
      in.data(0, Eigen::Index(s) * T + t) = float(obs[t]);
      out.data(0, Eigen::Index(s) * T + t) = float(obs[t + 1]);
    }
  }
}

/// Identify the hidden damping: a kicked oscillator that rings down within the first ~15 steps,
/// then only sensor noise; the target, the damping, is asked for at the last step.
void memory_task(int n, int T, std::uint64_t seed, SequenceSet<float>& in,
                 SequenceSet<float>& out) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  in.length = T;
  out.length = 1;
  in.data.resize(1, Eigen::Index(n) * T);
  out.data.resize(1, n);
  for (int s = 0; s < n; ++s) {
    const double z = 0.1 + 0.4 * u(rng);
    const auto obs = oscillate(
        T, 1.0, 0.0, [&](int) { return z; }, 0.0, 0.05, rng);
    for (int t = 0; t < T; ++t) in.data(0, Eigen::Index(s) * T + t) = float(obs[t]);
    out.data(0, s) = float(z);
  }
}

TrainerOptions adam(int epochs) {
  TrainerOptions o;
  o.optimizer.type = OptimizerType::Adam;
  o.optimizer.learning_rate = 1e-2;
  o.optimizer.lr_decay = 0;
  o.batch_size = 32;
  o.epochs = epochs;
  o.seed = 7;
  o.validation_fraction = 0.2;
  o.clip_norm = 1.0;
  return o;
}

double train(CellType cell, OutputMode mode, const SequenceSet<float>& in,
             const SequenceSet<float>& out, int epochs, int hidden) {
  ModelSpec s;
  s.cell = cell;
  s.input_size = 1;
  s.hidden_sizes = {hidden};
  s.output_size = 1;
  s.output_mode = mode;
  SequenceModel<float> m(s, 3);
  const auto r = Trainer<float>(m, adam(epochs)).fit(in, out);
  return r.best_val_loss;
}

}  // namespace

TEST(Learning, LstmLearnsTheDriftingOscillator) {
  SequenceSet<float> in, out;
  drift_task(400, 40, 1, in, out);
  const double var = (out.data.array() - out.data.mean()).square().mean();
  const double persistence = (out.data - in.data).squaredNorm() / double(out.data.size()) / var;
  const double lstm = train(CellType::Lstm, OutputMode::Sequence, in, out, 30, 16);
  std::printf("next-step validation MSE (normalized units): lstm %.4f, repeating the last %.4f\n",
              lstm, persistence);
  // Normalized units: predicting the mean scores 1; the random kicks leave a floor near 0.035.
  EXPECT_LT(lstm, 0.05);
  EXPECT_LT(lstm, 0.15 * persistence);
}

TEST(Learning, SimpleRnnFallsBehindTheLstmOnLongSequences) {
  // Short sequences: the information is a few steps back and the simple RNN learns it.
  {
    SequenceSet<float> in, out;
    memory_task(600, 15, 2, in, out);
    const double rnn = train(CellType::Rnn, OutputMode::LastStep, in, out, 25, 16);
    std::printf("T=15 damping validation MSE (normalized): rnn %.4f\n", rnn);
    EXPECT_LT(rnn, 0.05);
  }
  // Long sequences: ~35 steps of noise separate the ring-down from the answer. Averaged over
  // three data sets so that one unlucky start decides nothing.
  double rnn_sum = 0, lstm_sum = 0;
  for (int seed : {2, 3, 4}) {
    SequenceSet<float> in, out;
    memory_task(600, 50, seed, in, out);
    const double rnn = train(CellType::Rnn, OutputMode::LastStep, in, out, 50, 16);
    const double lstm = train(CellType::Lstm, OutputMode::LastStep, in, out, 50, 16);
    std::printf("T=50 seed %d damping validation MSE (normalized): rnn %.4f lstm %.4f\n", seed, rnn,
                lstm);
    EXPECT_LT(lstm, 0.04) << "seed " << seed;
    rnn_sum += rnn, lstm_sum += lstm;
  }
  EXPECT_GT(rnn_sum, 1.5 * lstm_sum);
}
