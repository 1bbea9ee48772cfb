// Backpropagation through time against central finite differences, in float64.
#include <gtest/gtest.h>

#include <random>
#include <tuple>

#include "learn/sequence_model.hpp"

using namespace dkf::learn;

namespace {

Mat<double> random_matrix(Eigen::Index r, Eigen::Index c, std::mt19937_64& rng, double scale = 1) {
  std::normal_distribution<double> n(0.0, scale);
  Mat<double> m(r, c);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = n(rng);
  return m;
}

using Case = std::tuple<CellType, OutputMode, LossType, bool>;

class GradientTest : public ::testing::TestWithParam<Case> {};

TEST_P(GradientTest, MatchesCentralDifferences) {
  const auto [cell, mode, loss, carried] = GetParam();
  ModelSpec spec;
  spec.cell = cell;
  spec.input_size = 3;
  spec.hidden_sizes = {4, 5};
  spec.output_size = 2;
  spec.loss = loss;
  spec.output_mode = mode;
  SequenceModel<double> model(spec, 7);
  std::mt19937_64 rng(11);
  const int T = 5, B = 3;
  const Mat<double> X = random_matrix(3, T * B, rng);
  const Mat<double> Y = random_matrix(2, mode == OutputMode::Sequence ? T * B : B, rng);
  RecurrentState<double> init;
  for (int h : spec.hidden_sizes) {
    init.h.push_back(random_matrix(h, B, rng, 0.5));
    init.c.push_back(random_matrix(h, B, rng, 0.5));
  }
  const RecurrentState<double>* s0 = carried ? &init : nullptr;

  model.zero_grad();
  model.forward(X, T, B, s0);
  model.backward(Y);
  const Vec<double> analytic = model.gradients();

  const double h = 1e-6;
  Vec<double>& p = model.parameters();
  Vec<double> numeric(p.size());
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    const double keep = p[i];
    p[i] = keep + h;
    model.forward(X, T, B, s0);
    const double up = model.loss(Y);
    p[i] = keep - h;
    model.forward(X, T, B, s0);
    const double down = model.loss(Y);
    p[i] = keep;
    numeric[i] = (up - down) / (2 * h);
  }
  // Threshold from the issue: relative error below 1e-6 for every parameter tensor.
  for (const auto& s : model.parameter_slots()) {
    const auto a = analytic.segment(s.offset, s.size());
    const auto n = numeric.segment(s.offset, s.size());
    const double scale = std::max({a.norm(), n.norm(), 1e-12});
    EXPECT_LT((a - n).norm() / scale, 1e-6) << s.name;
    EXPECT_GT(a.norm(), 0.0) << s.name << " has no gradient at all";
  }
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  const auto [cell, mode, loss, carried] = info.param;
  return std::string(to_string(cell)) + "_" + std::string(to_string(mode)) + "_" +
         std::string(to_string(loss)) + (carried ? "_carried" : "_zero");
}

INSTANTIATE_TEST_SUITE_P(
    AllLayers, GradientTest,
    ::testing::Combine(::testing::Values(CellType::Rnn, CellType::Lstm, CellType::Gru),
                       ::testing::Values(OutputMode::Sequence, OutputMode::LastStep),
                       ::testing::Values(LossType::Mse, LossType::GaussianNll), ::testing::Bool()),
    case_name);

}  // namespace
