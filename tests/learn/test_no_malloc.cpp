// "No allocation inside the time loop": this binary compiles the learn layer itself with
// EIGEN_RUNTIME_NO_MALLOC and assertions on, so that any heap allocation by Eigen while allocation
// is forbidden aborts the test. Shapes are small: Eigen's matrix-product packing buffers live on
// the stack up to EIGEN_STACK_ALLOCATION_LIMIT (128 KiB) and on the heap beyond, which is Eigen's
// choice, not ours.
#include <gtest/gtest.h>

#include "learn/conv_net.hpp"
#include "learn/sequence_model.hpp"

using namespace dkf::learn;

class NoMalloc : public ::testing::TestWithParam<CellType> {};

TEST_P(NoMalloc, StepAndTrainingPassAllocateNothingOnceWarm) {
  ModelSpec s;
  s.cell = GetParam();
  s.input_size = 3;
  s.hidden_sizes = {8, 6};
  s.output_size = 2;
  s.loss = LossType::GaussianNll;
  SequenceModel<float> m(s, 1);
  m.input_normalizer.set_identity(3);
  m.output_normalizer.set_identity(2);
  const int T = 5, B = 4;
  const Mat<float> X = Mat<float>::Random(3, T * B), Y = Mat<float>::Random(2, T * B);
  const Vec<float> x = Vec<float>::Random(3);
  // Warm-up: the first call of each shape sizes the workspace.
  m.step(x);
  m.forward(X, T, B);
  m.backward(Y);
  Eigen::internal::set_is_malloc_allowed(false);
  for (int k = 0; k < 10; ++k) m.step(x);
  m.zero_grad();
  m.forward(X, T, B);
  const float L = m.backward(Y);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_TRUE(std::isfinite(L));
}

INSTANTIATE_TEST_SUITE_P(AllLayers, NoMalloc,
                         ::testing::Values(CellType::Rnn, CellType::Lstm, CellType::Gru));

TEST(NoMallocConv, PushAndWarmTrainingPassAllocateNothing) {
  ConvNetSpec s;  // AI-IMU's size, with dropout
  s.dropout = 0.2;
  ConvNet<float> net(s, 1);
  net.input_normalizer.set_identity(6);
  const Mat<float> raw = Mat<float>::Random(6, 40);
  const int W = 20, B = 2;  // small: Eigen's packing buffers stay on the stack
  const Mat<float> X = Mat<float>::Random(6, W * B);
  const Mat<float> dY = Mat<float>::Random(2, B * net.output_length(W));
  net.forward(X, W, B, true);
  net.backward(dY);
  int outputs = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  for (int n = 0; n < 40; ++n) outputs += net.push(raw.col(n).data()) != nullptr;
  net.reset_stream();
  for (int n = 0; n < 40; ++n) outputs += net.push(raw.col(n).data()) != nullptr;
  net.zero_grad();
  net.forward(X, W, B, true);
  net.backward(dY);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(outputs, 2 * (40 - net.receptive_field() + 1));
  EXPECT_TRUE(net.gradients().allFinite());
}
