// The conv net against PyTorch: outputs and every gradient of sum(output * dY) from fixtures
// written by tools/learn/make_golden_fixtures.py (torch.nn.Conv1d + ReLU, torch.nn.Linear,
// float32). The weights are read from the .dkf file that tools/learn/torch_to_dkf.py wrote from the
// PyTorch module, so this also checks the converter and the C++ reader; they must equal the text
// fixture's tensors exactly. Threshold: relative 1e-5 per tensor.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "learn/serialize.hpp"

using namespace dkf::learn;

namespace {

struct ConvFixture {
  ConvNetSpec spec;
  int W = 0, B = 0, L = 0;
  std::map<std::string, std::vector<float>> tensors;
};

ConvFixture load(const std::filesystem::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error("cannot open " + p.string());
  ConvFixture f;
  f.spec.layers.clear();
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    std::string key;
    is >> key;
    if (key == "input_channels") {
      is >> f.spec.input_channels;
    } else if (key == "layers") {
      std::string tok;
      while (is >> tok) {
        ConvLayerSpec l;
        char c1, c2;
        std::istringstream ts(tok);
        ts >> l.channels >> c1 >> l.kernel >> c2 >> l.dilation;
        f.spec.layers.push_back(l);
      }
    } else if (key == "head_size") {
      is >> f.spec.head_size;
    } else if (key == "W") {
      is >> f.W;
    } else if (key == "B") {
      is >> f.B;
    } else if (key == "L") {
      is >> f.L;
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

std::string read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + p.string());
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

double rel_err(const float* a, const std::vector<float>& b) {
  double d = 0, n = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    d += (double(a[i]) - b[i]) * (double(a[i]) - b[i]);
    n += double(b[i]) * b[i];
  }
  return std::sqrt(d) / std::max(std::sqrt(n), 1e-30);
}

class ConvGolden : public ::testing::TestWithParam<std::string> {};

TEST_P(ConvGolden, OutputsAndGradientsAgreeWithPyTorch) {
  const auto dir = std::filesystem::path(DKF_SOURCE_DIR) / "tests/learn/fixtures";
  const ConvFixture f = load(dir / (GetParam() + ".txt"));
  const auto dkf_path = dir / (GetParam() + ".dkf");
  ConvNet<float> net = deserialize_conv_net<float>(read_bytes(dkf_path), dkf_path.string());
  ASSERT_EQ(net.spec().layers.size(), f.spec.layers.size());
  for (std::size_t l = 0; l < f.spec.layers.size(); ++l) {
    EXPECT_EQ(net.spec().layers[l].channels, f.spec.layers[l].channels);
    EXPECT_EQ(net.spec().layers[l].kernel, f.spec.layers[l].kernel);
    EXPECT_EQ(net.spec().layers[l].dilation, f.spec.layers[l].dilation);
  }
  for (const auto& s : net.parameter_slots()) {
    const auto it = f.tensors.find(s.name);
    ASSERT_NE(it, f.tensors.end()) << s.name << " missing from the fixture";
    ASSERT_EQ(Eigen::Index(it->second.size()), s.size()) << s.name;
    // The converted file holds PyTorch's tensors unchanged, in PyTorch's layout.
    for (Eigen::Index i = 0; i < s.size(); ++i)
      ASSERT_EQ(net.parameters()[s.offset + i], it->second[std::size_t(i)]) << s.name << " " << i;
  }
  const auto& x = f.tensors.at("input");
  const Eigen::Map<const Mat<float>> X(x.data(), f.spec.input_channels, Eigen::Index(f.W) * f.B);
  const auto& dy = f.tensors.at("dY");
  const Eigen::Map<const Mat<float>> dY(dy.data(), f.spec.head_size, Eigen::Index(f.L) * f.B);
  ASSERT_EQ(net.output_length(f.W), f.L);
  net.zero_grad();
  const Mat<float>& out = net.forward(X, f.W, f.B);
  ASSERT_EQ(out.size(), Eigen::Index(f.tensors.at("output").size()));
  EXPECT_LT(rel_err(out.data(), f.tensors.at("output")), 1e-5);
  net.backward(dY);
  for (const auto& s : net.parameter_slots())
    EXPECT_LT(rel_err(net.gradients().data() + s.offset, f.tensors.at("grad." + s.name)), 1e-5)
        << s.name;
  // Streaming gives the same outputs as PyTorch's batched pass, sequence by sequence.
  const auto& ref = f.tensors.at("output");
  const int RF = net.receptive_field();
  for (int b = 0; b < f.B; ++b) {
    net.reset_stream();
    for (int t = 0; t < f.W; ++t) {
      const Vec<float>* y = net.push(X.col(Eigen::Index(b) * f.W + t).data());
      if (t < RF - 1) continue;
      ASSERT_NE(y, nullptr);
      const std::size_t col = std::size_t(b) * f.L + std::size_t(t - RF + 1);
      const std::vector<float> r(ref.begin() + std::ptrdiff_t(col * f.spec.head_size),
                                 ref.begin() + std::ptrdiff_t((col + 1) * f.spec.head_size));
      EXPECT_LT(rel_err(y->data(), r), 1e-5) << "b " << b << " t " << t;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Fixtures, ConvGolden, ::testing::Values("conv_aiimu", "conv_three_layers"),
                         [](const auto& info) { return info.param; });

}  // namespace
