// The 1-D conv net (AI-IMU's size: 6 -> 32 -> 32 channels, kernel 5, head 2): one training step
// (forward, then backward of a given output gradient) at B windows of W samples, and streaming
// push() per sample. Names: BM_ConvTrainStep/B<batch>_W<window>_d<dilation of layer 2>_threads<n>
// (layer 1 has dilation 1: d3 is AI-IMU's network, d1 the undilated one) and BM_ConvPush/d<...>.
// tools/learn/compare_conv_speed.py parses these names and times PyTorch on each.
#include <benchmark/benchmark.h>

#include <random>
#include <string>

#include "learn/conv_net.hpp"

using namespace dkf::learn;

namespace {

Mat<float> noise(Eigen::Index r, Eigen::Index c, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> n(0.f, 1.f);
  Mat<float> m(r, c);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = n(rng);
  return m;
}

ConvNetSpec aiimu(int dilation) {
  ConvNetSpec s;  // defaults: 6 -> 32 (k5) -> 32 (k5) -> 2
  s.layers[1].dilation = dilation;
  return s;
}

void train_step(benchmark::State& state, int B, int W, int dilation, int threads) {
  set_num_threads(threads);
  ConvNet<float> net(aiimu(dilation), 1);
  const Mat<float> X = noise(6, Eigen::Index(W) * B, 2);
  const Mat<float> dY = noise(2, Eigen::Index(net.output_length(W)) * B, 3);
  const auto step = [&] {
    net.zero_grad();
    benchmark::DoNotOptimize(net.forward(X, W, B, true).data());
    net.backward(dY);
    benchmark::ClobberMemory();
  };
  // One untimed step first, as tools/learn/compare_conv_speed.py gives PyTorch: the first one sizes
  // the buffers and touches their pages for the first time.
  step();
  for (auto _ : state) step();
  set_num_threads(1);
  state.counters["windows_per_s"] =
      benchmark::Counter(double(B) * double(state.iterations()), benchmark::Counter::kIsRate);
}

void push(benchmark::State& state, int dilation) {
  set_num_threads(1);
  ConvNet<float> net(aiimu(dilation), 1);
  net.input_normalizer.set_identity(6);
  const Mat<float> X = noise(6, 64, 4);
  Eigen::Index k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(net.push(X.col(k).data()));
    k = (k + 1) & 63;
  }
}

const bool registered = [] {
  for (int d : {1, 3}) {
    for (int threads : {1, 2}) {
      const std::string name =
          "BM_ConvTrainStep/B16_W1000_d" + std::to_string(d) + "_threads" + std::to_string(threads);
      benchmark::RegisterBenchmark(name.c_str(), train_step, 16, 1000, d, threads)
          ->UseRealTime()
          ->Unit(benchmark::kMillisecond);
    }
    const std::string name = "BM_ConvPush/d" + std::to_string(d);
    benchmark::RegisterBenchmark(name.c_str(), push, d)
        ->UseRealTime()
        ->Unit(benchmark::kMicrosecond);
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
