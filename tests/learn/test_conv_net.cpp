// The 1-D convolutional network: whole-net gradients against central differences (with dilation,
// several batch sizes, with and without dropout), the layout of the batched output, streaming
// push() against the batched forward, the specification's checks.
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.hpp"
#include "learn/conv_net.hpp"
#include "test_helpers.hpp"

using namespace dkf::learn;
using dkf::learn::testing::random_matrix;

namespace {

ConvNetSpec small_spec(double dropout = 0.0) {
  ConvNetSpec s;
  s.input_channels = 3;
  s.layers = {{4, 3, 1}, {5, 3, 2}, {3, 2, 3}};  // RF = 1 + 2 + 4 + 3 = 10
  s.head_size = 2;
  s.dropout = dropout;
  return s;
}

// Loss sum(R .* Y): its gradient w.r.t. the output is R.
double weighted_sum(ConvNet<double>& net, const Mat<double>& X, int W, int B, const Mat<double>& R,
                    bool training, std::uint64_t mask_seed) {
  net.seed_dropout(mask_seed);
  return net.forward(X, W, B, training).cwiseProduct(R).sum();
}

void check_gradients(double dropout, int W, int B) {
  ConvNet<double> net(small_spec(dropout), 7);
  const bool training = dropout > 0;
  const Mat<double> X = random_matrix<double>(3, Eigen::Index(W) * B, 11 + B);
  const int L = net.output_length(W);
  const Mat<double> R = random_matrix<double>(2, Eigen::Index(B) * L, 13 + B);
  net.zero_grad();
  weighted_sum(net, X, W, B, R, training, 99);
  net.backward(R);
  const Vec<double> g = net.gradients();
  Vec<double> fd(g.size());
  const double h = 1e-6;
  for (Eigen::Index i = 0; i < g.size(); ++i) {
    const double p0 = net.parameters()[i];
    net.parameters()[i] = p0 + h;
    const double up = weighted_sum(net, X, W, B, R, training, 99);
    net.parameters()[i] = p0 - h;
    const double down = weighted_sum(net, X, W, B, R, training, 99);
    net.parameters()[i] = p0;
    fd[i] = (up - down) / (2 * h);
  }
  // A ReLU kink inside [p - h, p + h] would spoil one difference; with Gaussian inputs that is a
  // probability of order 1e-6 per unit, so every parameter is compared.
  for (Eigen::Index i = 0; i < g.size(); ++i)
    EXPECT_NEAR(g[i], fd[i], 1e-6 * (1 + std::abs(fd[i]))) << "parameter " << i;
  EXPECT_GT(g.norm(), 0.1);
}

}  // namespace

TEST(ConvNetSpec, ReceptiveFieldAndAiImuSize) {
  ConvNetSpec s;  // AI-IMU: 6 -> 32 (k5) -> 32 (k5, d3) -> 2
  EXPECT_EQ(s.receptive_field(), 1 + 4 + 12);
  ConvNet<float> net(s);
  EXPECT_EQ(net.parameter_count(), (6 * 32 * 5 + 32) + (32 * 32 * 5 + 32) + (2 * 32 + 2));
  const auto& slots = net.parameter_slots();
  ASSERT_EQ(slots.size(), 6u);
  EXPECT_EQ(slots[0].name, "conv.0.weight");
  EXPECT_EQ(slots[0].rows, 32);
  EXPECT_EQ(slots[0].cols, 30);
  EXPECT_EQ(slots[3].name, "conv.1.bias");
  EXPECT_EQ(slots[4].name, "head.weight");
  EXPECT_EQ(slots[5].offset + slots[5].size(), net.parameter_count());
  // Initialised as PyTorch does: within 1/sqrt(fan_in) of zero, and filling that range.
  const auto w1 = net.parameter("conv.1.weight");
  EXPECT_LE(w1.cwiseAbs().maxCoeff(), 1 / std::sqrt(160.f));
  EXPECT_GT(w1.cwiseAbs().maxCoeff(), 0.9f / std::sqrt(160.f));
}

TEST(ConvNetSpec, BadFieldsAreNamed) {
  auto expect_bad = [](ConvNetSpec s, const std::string& field) {
    try {
      s.validate();
      ADD_FAILURE() << "accepted a bad " << field;
    } catch (const dkf::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  ConvNetSpec s;
  s.input_channels = 0;
  expect_bad(s, "input_channels");
  s = {};
  s.layers.clear();
  expect_bad(s, "layers");
  s = {};
  s.layers[1].dilation = 0;
  expect_bad(s, "layers[1].dilation");
  s = {};
  s.layers[0].kernel = -1;
  expect_bad(s, "layers[0].kernel");
  s = {};
  s.layers[1].channels = 0;
  expect_bad(s, "layers[1].channels");
  s = {};
  s.head_size = 0;
  expect_bad(s, "head_size");
  s = {};
  s.dropout = 1.0;
  expect_bad(s, "dropout");
  EXPECT_THROW(ConvNet<float>{s}, dkf::InputError);
}

TEST(ConvNet, GradientsMatchCentralDifferences) {
  for (int B : {1, 2, 5}) check_gradients(0.0, 23, B);
}

TEST(ConvNet, GradientsWithDropoutMatchCentralDifferencesForAFixedMask) {
  for (int B : {1, 3}) check_gradients(0.3, 21, B);
}

TEST(ConvNet, DropoutOnlyInTrainingAndReproducibleBySeed) {
  ConvNet<double> net(small_spec(0.5), 3);
  const int W = 40, B = 2;
  const Mat<double> X = random_matrix<double>(3, W * B, 5);
  const Mat<double> eval1 = net.forward(X, W, B, false);
  net.seed_dropout(4);
  const Mat<double> t1 = net.forward(X, W, B, true);
  const Mat<double> t2 = net.forward(X, W, B, true);
  net.seed_dropout(4);
  const Mat<double> t3 = net.forward(X, W, B, true);
  EXPECT_EQ(eval1, net.forward(X, W, B, false));
  EXPECT_GT((t1 - eval1).norm(), 1e-3);
  EXPECT_GT((t1 - t2).norm(), 1e-3);  // the masks move on from forward to forward
  EXPECT_EQ(t1, t3);
}

TEST(ConvNet, OutputColumnDependsOnItsWindowOnly) {
  ConvNet<double> net(small_spec(), 2);
  const int W = 30, B = 3, RF = net.receptive_field(), L = net.output_length(W);
  Mat<double> X = random_matrix<double>(3, W * B, 8);
  const Mat<double> Y = net.forward(X, W, B);
  ASSERT_EQ(Y.cols(), B * L);
  // Each column equals the forward of its own window alone (W = RF, B = 1).
  for (int b = 0; b < B; ++b)
    for (int j = 0; j < L; ++j) {
      const Mat<double> win = X.block(0, b * W + j, 3, RF);
      const Mat<double> y = net.forward(win, RF, 1);
      ASSERT_EQ(y.cols(), 1);
      EXPECT_LT((y.col(0) - Y.col(b * L + j)).norm(), 1e-12) << "b " << b << " j " << j;
    }
}

TEST(ConvNet, PushEqualsBatchedForwardAtEveryPosition) {
  ConvNet<double> net(small_spec(), 4);
  net.input_normalizer.mean = Vec<double>::LinSpaced(3, -1, 2);
  net.input_normalizer.std = Vec<double>::LinSpaced(3, 0.5, 3);
  const int W = 50, RF = net.receptive_field();
  const Mat<double> raw = random_matrix<double>(3, W, 9, 2.0);
  Mat<double> Xn = raw;
  net.input_normalizer.normalize(Xn);
  const Mat<double> Y = net.forward(Xn, W, 1);
  for (int pass = 0; pass < 2; ++pass) {  // twice: reset_stream() must restart cleanly
    net.reset_stream();
    for (int n = 0; n < W; ++n) {
      const Vec<double>* y = net.push(raw.col(n).data());
      if (n < RF - 1) {
        EXPECT_EQ(y, nullptr) << n;
      } else {
        ASSERT_NE(y, nullptr) << n;
        EXPECT_LT((*y - Y.col(n - RF + 1)).norm(), 1e-12 * (1 + Y.col(n - RF + 1).norm())) << n;
      }
    }
  }
}

TEST(ConvNet, CopyIsAnExactCloneOfTheStream) {
  ConvNet<float> net(ConvNetSpec{}, 5);
  const Mat<float> raw = random_matrix<float>(6, 60, 3);
  for (int n = 0; n < 25; ++n) net.push(raw.col(n).data());
  ConvNet<float> copy = net;
  for (int n = 25; n < 60; ++n) {
    const Vec<float> a = *net.push(raw.col(n).data());
    EXPECT_EQ(a, *copy.push(raw.col(n).data())) << n;
  }
}

TEST(ConvNet, CastKeepsTheFunction) {
  ConvNet<double> net(small_spec(), 6);
  net.metadata["inputs"] = "a,b,c";
  const ConvNet<float> f = net.cast<float>();
  EXPECT_EQ(f.metadata.at("inputs"), "a,b,c");
  ConvNet<float> f2 = f;
  const Mat<double> X = random_matrix<double>(3, 40, 1);
  const Mat<double> y = net.forward(X, 20, 2);
  const Mat<float> yf = f2.forward(X.cast<float>(), 20, 2);
  EXPECT_LT((yf.cast<double>() - y).norm(), 1e-5 * (1 + y.norm()));
}

TEST(ConvNet, BadShapesAreRefused) {
  ConvNet<float> net(small_spec(), 1);
  const Mat<float> X = Mat<float>::Zero(3, 18);
  EXPECT_THROW(net.forward(X, 9, 2), std::invalid_argument);  // W < RF = 10
  EXPECT_THROW(net.forward(Mat<float>::Zero(2, 20), 10, 2), std::invalid_argument);
  EXPECT_THROW(net.backward(Mat<float>::Zero(2, 3)), std::logic_error);
  net.forward(Mat<float>::Zero(3, 20), 10, 2);
  EXPECT_THROW(net.backward(Mat<float>::Zero(2, 3)), std::invalid_argument);
}

TEST(ConvNet, BatchSplitAcrossThreadsGivesTheSameOutputsMasksAndGradients) {
  ConvNet<double> one(small_spec(0.25), 8), two = one;
  const int W = 26, B = 5;
  const Mat<double> X = random_matrix<double>(3, W * B, 12);
  const Mat<double> dY = random_matrix<double>(2, B * one.output_length(W), 13);
  set_num_threads(1);
  one.zero_grad();
  const Mat<double> y1 = one.forward(X, W, B, true);
  one.backward(dY);
  set_num_threads(2);
  two.zero_grad();
  const Mat<double> y2 = two.forward(X, W, B, true);
  two.backward(dY);
  set_num_threads(1);
  // The same dropout masks whatever the split (another mask would differ by O(0.1)); the products
  // may block, and so round, differently on fewer columns.
  EXPECT_LT((y1 - y2).norm(), 1e-12 * y1.norm());
  EXPECT_LT((one.gradients() - two.gradients()).norm(), 1e-12 * one.gradients().norm());
}
