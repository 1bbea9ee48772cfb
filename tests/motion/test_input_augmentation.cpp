// The training inputs' augmentation (motion/motion_training.hpp): the portable normal draws are
// standard and repeat with their seed; a bias is constant within a sequence and has the asked
// sigma across sequences, per sensor; noise is white with the asked sigma; nothing asked, nothing
// changed.
#include <gtest/gtest.h>

#include <cmath>

#include "motion/motion_training.hpp"

using namespace dkf;

namespace {

struct Moments {
  double mean = 0.0, std = 0.0;
};

Moments moments(const Eigen::ArrayXd& v) {
  const double m = v.mean();
  return {m, std::sqrt((v - m).square().mean())};
}

}  // namespace

TEST(InputAugmentation, PortableNormalIsStandardAndRepeatsWithItsSeed) {
  motion::PortableNormal a(7), b(7), c(8);
  Eigen::ArrayXd x(200000);
  bool same = true, other = true;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    x(i) = a();
    same = same && x(i) == b();
    if (i < 10) other = other && x(i) == c();
  }
  EXPECT_TRUE(same);
  EXPECT_FALSE(other);
  const Moments m = moments(x);
  EXPECT_NEAR(m.mean, 0.0, 0.01);
  EXPECT_NEAR(m.std, 1.0, 0.01);
  EXPECT_NEAR((x.abs() > 1.96).cast<double>().mean(), 0.05, 0.003);  // the tails of a normal
}

TEST(InputAugmentation, BiasIsConstantPerSequenceAndNoiseIsWhite) {
  constexpr int B = 2000, W = 40;
  motion::PortableNormal normal(3);
  motion::InputAugmentation a;
  a.gyro_bias_radps = 0.01;
  a.acc_bias_mps2 = 0.2;
  Eigen::MatrixXf X = Eigen::MatrixXf::Zero(motion::kChannels, B * W);
  motion::augment_inputs(X, B, W, a, normal);
  for (int ch = 0; ch < motion::kChannels; ++ch) {
    Eigen::ArrayXd offsets(B);
    for (int b = 0; b < B; ++b) {
      const auto seq = X.row(ch).segment(b * W, W);
      EXPECT_EQ(seq.maxCoeff(), seq.minCoeff()) << "channel " << ch << ", sequence " << b;
      offsets(b) = seq(0);
    }
    const double sigma = ch < 3 ? a.gyro_bias_radps : a.acc_bias_mps2;
    EXPECT_NEAR(moments(offsets).std, sigma, 0.05 * sigma) << "channel " << ch;
  }

  motion::InputAugmentation n;
  n.gyro_noise_radps = 0.002;
  n.acc_noise_mps2 = 0.05;
  Eigen::MatrixXf Y = Eigen::MatrixXf::Zero(motion::kChannels, B * W);
  motion::augment_inputs(Y, B, W, n, normal);
  for (int ch = 0; ch < motion::kChannels; ++ch) {
    const Eigen::ArrayXd v = Y.row(ch).transpose().cast<double>().array();
    const double sigma = ch < 3 ? n.gyro_noise_radps : n.acc_noise_mps2;
    EXPECT_NEAR(moments(v).std, sigma, 0.02 * sigma) << "channel " << ch;
    // White: consecutive records uncorrelated.
    const Eigen::ArrayXd lag = v.head(v.size() - 1) * v.tail(v.size() - 1);
    EXPECT_NEAR(lag.mean() / (sigma * sigma), 0.0, 0.02) << "channel " << ch;
  }

  const motion::InputAugmentation off;
  EXPECT_FALSE(off.active());
  EXPECT_TRUE(a.active());
  Eigen::MatrixXf Z = Eigen::MatrixXf::Constant(motion::kChannels, 3 * W, 1.5f);
  motion::augment_inputs(Z, 3, W, off, normal);
  EXPECT_TRUE((Z.array() == 1.5f).all());
}
