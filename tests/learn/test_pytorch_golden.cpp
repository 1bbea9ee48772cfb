// Against PyTorch: outputs, loss and every gradient from fixtures written by
// tools/learn/make_golden_fixtures.py (torch 1.13, float32). Threshold: relative 1e-5 per tensor.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "learn/sequence_model.hpp"

using namespace dkf::learn;

namespace {

struct Fixture {
  ModelSpec spec;
  int T = 0, B = 0;
  std::map<std::string, std::vector<float>> tensors;
};

Fixture load(const std::filesystem::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error("cannot open " + p.string());
  Fixture f;
  f.spec.hidden_sizes.clear();
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    std::string key;
    is >> key;
    if (key == "cell") {
      std::string v;
      is >> v;
      f.spec.cell = parse_cell(v, p.string());
    } else if (key == "input_size") {
      is >> f.spec.input_size;
    } else if (key == "hidden_sizes") {
      int h;
      while (is >> h) f.spec.hidden_sizes.push_back(h);
    } else if (key == "output_size") {
      is >> f.spec.output_size;
    } else if (key == "loss") {
      std::string v;
      is >> v;
      f.spec.loss = parse_loss(v, p.string());
    } else if (key == "output_mode") {
      std::string v;
      is >> v;
      f.spec.output_mode = parse_output_mode(v, p.string());
    } else if (key == "T") {
      is >> f.T;
    } else if (key == "B") {
      is >> f.B;
    } else if (key == "tensor") {
      std::string name;
      std::size_t n;
      is >> name >> n;
      std::vector<float> v(n);
      for (auto& x : v) in >> x;
      f.tensors[name] = std::move(v);
    }
  }
  return f;
}

double rel_err(const float* a, const std::vector<float>& b) {
  double d = 0, n = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    d += (double(a[i]) - b[i]) * (double(a[i]) - b[i]);
    n += double(b[i]) * b[i];
  }
  return std::sqrt(d) / std::max(std::sqrt(n), 1e-30);
}

class PyTorchGolden : public ::testing::TestWithParam<std::string> {};

TEST_P(PyTorchGolden, OutputsLossAndGradientsAgree) {
  const auto path =
      std::filesystem::path(DKF_SOURCE_DIR) / "tests/learn/fixtures" / (GetParam() + ".txt");
  const Fixture f = load(path);
  SequenceModel<float> m(f.spec, 1);
  for (const auto& s : m.parameter_slots()) {
    const auto it = f.tensors.find(s.name);
    ASSERT_NE(it, f.tensors.end()) << s.name << " missing from " << path;
    ASSERT_EQ(Eigen::Index(it->second.size()), s.size()) << s.name;
    // Same flat layout as torch's contiguous tensors: copy without reshuffling.
    std::copy(it->second.begin(), it->second.end(), m.parameters().data() + s.offset);
  }
  const auto& x = f.tensors.at("input");
  const auto& y = f.tensors.at("target");
  const Eigen::Map<const Mat<float>> X(x.data(), f.spec.input_size, Eigen::Index(f.T) * f.B);
  const Eigen::Map<const Mat<float>> Y(y.data(), f.spec.output_size,
                                       Eigen::Index(y.size()) / f.spec.output_size);
  m.zero_grad();
  const Mat<float>& out = m.forward(X, f.T, f.B);
  const float L = m.backward(Y);
  EXPECT_LT(rel_err(out.data(), f.tensors.at("output")), 1e-5);
  EXPECT_LT(rel_err(&L, f.tensors.at("loss")), 1e-5);
  for (const auto& s : m.parameter_slots())
    EXPECT_LT(rel_err(m.gradients().data() + s.offset, f.tensors.at("grad." + s.name)), 1e-5)
        << s.name;
}

INSTANTIATE_TEST_SUITE_P(Fixtures, PyTorchGolden,
                         ::testing::Values("rnn_sequence_mse", "rnn_last_step_mse",
                                           "rnn_sequence_gaussian_nll",
                                           "rnn_last_step_gaussian_nll", "lstm_sequence_mse",
                                           "lstm_last_step_mse", "lstm_sequence_gaussian_nll",
                                           "lstm_last_step_gaussian_nll", "gru_sequence_mse",
                                           "gru_last_step_mse", "gru_sequence_gaussian_nll",
                                           "gru_last_step_gaussian_nll"),
                         [](const auto& info) { return info.param; });

}  // namespace
