// Training steps (forward, backward through time, SGD update) and streaming inference steps, named
// after their configuration: BM_<Cell>TrainStep/B<batch>_T<length>_H<hidden>_threads<n> and
// BM_<Cell>Step/H<hidden>; BM_GemmCeiling/M<m>_K<k>_N<n> is Eigen's float matrix product alone at
// the shape of one step's recurrent product (W_hh h), the ceiling the training step can reach on
// this machine under its present load (counter GFLOP_per_s, from CPU time), and BM_FastGemm/... the
// same product through the layer's own float kernel (learn/gemm.hpp). Inputs and outputs have
// 15 features, the size of a 15-state INS error vector. tools/learn/compare_pytorch_speed.py parses
// these names and times PyTorch on each.
#include <benchmark/benchmark.h>

#include <optional>
#include <random>
#include <string>

#include "learn/data_parallel.hpp"
#include "learn/gemm.hpp"
#include "learn/optimizer.hpp"
#include "learn/sequence_model.hpp"

using namespace dkf::learn;

namespace {

constexpr int kFeatures = 15;

Mat<float> noise(Eigen::Index r, Eigen::Index c, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> n(0.f, 1.f);
  Mat<float> m(r, c);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = n(rng);
  return m;
}

ModelSpec spec(CellType cell, int H) {
  ModelSpec s;
  s.cell = cell;
  s.input_size = kFeatures;
  s.hidden_sizes = {H};
  s.output_size = kFeatures;
  return s;
}

// With several threads the batch is split across them (DataParallel), as the Trainer does.
void train_step(benchmark::State& state, CellType cell, int B, int T, int H, int threads) {
  set_num_threads(1);
  SequenceModel<float> m(spec(cell, H), 1);
  std::optional<DataParallel<float>> parallel;
  if (threads > 1) parallel.emplace(m, threads);
  const Mat<float> X = noise(kFeatures, Eigen::Index(T) * B, 2);
  const Mat<float> Y = noise(kFeatures, Eigen::Index(T) * B, 3);
  OptimizerOptions o;  // the paper's SGD: lr 0.05, decay 5e-3
  Optimizer<float> opt(o, m.parameter_count());
  // One untimed step first, as tools/learn/compare_pytorch_speed.py gives PyTorch: the first one
  // sizes the workspaces and touches their pages for the first time (about 3x a warm step's time at
  // B=256 H=128), which a training run pays once, not per step.
  const auto step = [&] {
    m.zero_grad();
    if (parallel) {
      parallel->forward(X, T, B);
      benchmark::DoNotOptimize(parallel->backward(Y));
    } else {
      m.forward(X, T, B);
      benchmark::DoNotOptimize(m.backward(Y));
    }
    opt.step(m.parameters(), m.gradients());
    benchmark::ClobberMemory();
  };
  step();
  for (auto _ : state) step();
  state.counters["sequences_per_s"] =
      benchmark::Counter(double(B) * double(state.iterations()), benchmark::Counter::kIsRate);
}

void stream_step(benchmark::State& state, CellType cell, int H) {
  set_num_threads(1);
  SequenceModel<float> m(spec(cell, H), 1);
  const Mat<float> X = noise(kFeatures, 64, 4);
  m.reset_state();
  Eigen::Index k = 0;
  for (auto _ : state) {
    const Vec<float>& y = m.step(X.col(k));
    benchmark::DoNotOptimize(y.data());
    k = (k + 1) & 63;
  }
}

// C += A B with A row-major, as W_hh is stored.
void gemm_ceiling(benchmark::State& state, Eigen::Index m, Eigen::Index k, Eigen::Index n) {
  set_num_threads(1);
  const RowMat<float> A = noise(m, k, 5);
  const Mat<float> Bm = noise(k, n, 6);
  Mat<float> C = Mat<float>::Zero(m, n);
  for (auto _ : state) {
    C.noalias() += A * Bm;
    benchmark::DoNotOptimize(C.data());
    benchmark::ClobberMemory();
  }
  state.counters["GFLOP_per_s"] =
      benchmark::Counter(2e-9 * double(m) * double(k) * double(n) * double(state.iterations()),
                         benchmark::Counter::kIsRate);
}

// The same product through the layer's own float kernel (learn/gemm.hpp), where it runs.
void fast_gemm_bench(benchmark::State& state, Eigen::Index m, Eigen::Index k, Eigen::Index n) {
  set_num_threads(1);
  const RowMat<float> A = noise(m, k, 5);
  const Mat<float> Bm = noise(k, n, 6);
  Mat<float> C = Mat<float>::Zero(m, n);
  if (!fast_gemm(m, n, k, A.data(), k, 1, Bm.data(), 1, k, C.data(), 1, m, true)) {
    state.SkipWithError("fast_gemm declines here (no AVX-512)");
    return;
  }
  for (auto _ : state) {
    add_product<float>(C, A, Bm);
    benchmark::DoNotOptimize(C.data());
    benchmark::ClobberMemory();
  }
  state.counters["GFLOP_per_s"] =
      benchmark::Counter(2e-9 * double(m) * double(k) * double(n) * double(state.iterations()),
                         benchmark::Counter::kIsRate);
}

struct TrainConfig {
  int B, T, H;
};

const bool registered = [] {
  const TrainConfig configs[] = {{256, 20, 128}, {800, 10, 3000}, {64, 50, 64}};
  for (CellType cell : {CellType::Rnn, CellType::Lstm}) {
    const std::string c = cell == CellType::Rnn ? "Rnn" : "Lstm";
    for (const auto& k : configs)
      for (int threads : {1, 2}) {
        const std::string name = "BM_" + c + "TrainStep/B" + std::to_string(k.B) + "_T" +
                                 std::to_string(k.T) + "_H" + std::to_string(k.H) + "_threads" +
                                 std::to_string(threads);
        auto* b =
            benchmark::RegisterBenchmark(name.c_str(), train_step, cell, k.B, k.T, k.H, threads);
        b->UseRealTime()->Unit(benchmark::kMillisecond);
        if (k.H >= 1000) b->Iterations(1);  // seconds per step: one is plenty per repetition
      }
    for (int H : {128, 3000}) {
      const std::string name = "BM_" + c + "Step/H" + std::to_string(H);
      benchmark::RegisterBenchmark(name.c_str(), stream_step, cell, H)
          ->UseRealTime()
          ->Unit(benchmark::kMicrosecond);
    }
  }
  for (const auto& k : configs) {
    const int G = 4 * k.H;  // the LSTM's
    const std::string name = "BM_GemmCeiling/M" + std::to_string(G) + "_K" + std::to_string(k.H) +
                             "_N" + std::to_string(k.B);
    benchmark::RegisterBenchmark(name.c_str(), gemm_ceiling, G, k.H, k.B)
        ->Unit(benchmark::kMillisecond);
    const std::string fast = "BM_FastGemm/M" + std::to_string(G) + "_K" + std::to_string(k.H) +
                             "_N" + std::to_string(k.B);
    benchmark::RegisterBenchmark(fast.c_str(), fast_gemm_bench, G, k.H, k.B)
        ->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
