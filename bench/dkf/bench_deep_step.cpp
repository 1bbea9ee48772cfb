// Cost of the deep EKF's modelling step on top of the EKF: one prediction (a window of T inputs
// through the network) and one observation, for the fast preset (LSTM 32, T = 10, position
// corrections) and a larger model. The step runs once per GNSS epoch (10 Hz on KITTI), so per 100
// Hz IMU epoch it costs a tenth. Target (issue 4): under 20 us per epoch.
#include <benchmark/benchmark.h>

#include "app/config/deep_config.hpp"
#include "dkf/learned_step.hpp"

using namespace dkf;

static void BM_DeepStep(benchmark::State& state) {
  deep::Variant v = app::preset_variant("fast");
  v.model.hidden_sizes = {static_cast<int>(state.range(0))};
  v.model.sequence_length = static_cast<int>(state.range(1));
  learn::ModelSpec spec;
  spec.cell = learn::CellType::Lstm;
  spec.input_size = v.features.input_size();
  spec.hidden_sizes = v.model.hidden_sizes;
  spec.output_size = v.features.output_size();
  auto model = std::make_shared<learn::SequenceModel<float>>(spec, 1);
  deep::LearnedStep step(model, v.features, v.model.sequence_length);
  filter::EpochRecord rec;
  rec.dx_posterior(0) = 0.01;
  for (int i = 0; i < v.model.sequence_length; ++i) step.observe(rec);
  for (auto _ : state) {
    benchmark::DoNotOptimize(step.predict(rec));
    ++rec.index;
    step.observe(rec);
  }
}
BENCHMARK(BM_DeepStep)->Name("BM_DeepStep/LSTM_H32_T10")->Args({32, 10});
BENCHMARK(BM_DeepStep)->Name("BM_DeepStep/LSTM_H128_T10")->Args({128, 10});
BENCHMARK(BM_DeepStep)->Name("BM_DeepStep/LSTM_H32_T50")->Args({32, 50});
