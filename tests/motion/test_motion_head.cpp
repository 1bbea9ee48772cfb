// The motion head: its loss gradient against central differences, its bounds, and what the
// Gaussian negative log-likelihood prefers (a sigma that matches the residual).
#include <gtest/gtest.h>

#include <cmath>

#include "motion/motion_head.hpp"

using namespace dkf::motion;

TEST(MotionHead, LossGradientMatchesCentralDifferences) {
  HeadSpec spec;
  spec.speed_mean_mps = 8.0;
  spec.speed_std_mps = 4.0;
  const HeadTarget t{11.0, 0.07, -0.02, 1.0};
  for (const Head z0 : {Head{0.3, -1.2, 0.5, 0.1, -0.7}, Head{-2.0, 2.5, -1.0, 3.0, 4.0}}) {
    Head dz{};
    head_loss(spec, z0, t, dz);
    for (int k = 0; k < kHeadSize; ++k) {
      Head zp = z0, zm = z0, tmp{};
      const double h = 1e-6;
      zp[k] += h;
      zm[k] -= h;
      const double num = (head_loss(spec, zp, t, tmp) - head_loss(spec, zm, t, tmp)) / (2 * h);
      EXPECT_NEAR(dz[k], num, 1e-6 * (1.0 + std::abs(num))) << "output " << k;
    }
  }
}

TEST(MotionHead, SigmasStayWithinTheirBounds) {
  const HeadSpec spec;
  for (double z : {-1e3, -5.0, 0.0, 5.0, 1e3}) {
    const HeadOutput o = decode(spec, Head{z, z, z, z, z});
    EXPECT_GE(o.sigma_lat_mps, spec.sigma_lat_min_mps * (1 - 1e-12));
    EXPECT_LE(o.sigma_lat_mps, spec.sigma_lat_max_mps * (1 + 1e-12));
    EXPECT_GE(o.sigma_forward_mps, spec.sigma_fwd_min_mps * (1 - 1e-12));
    EXPECT_LE(o.sigma_forward_mps, spec.sigma_fwd_max_mps * (1 + 1e-12));
    EXPECT_TRUE(std::isfinite(o.p_stationary));
  }
}

TEST(MotionHead, TheLikelihoodIsBestWhereSigmaMatchesTheResidual) {
  // Scan the lateral sigma output: the loss is smallest where sigma = |v_lat| (d/dsigma of
  // log sigma + r^2 / 2 sigma^2 vanishes at sigma = |r|).
  const HeadSpec spec;
  const HeadTarget t{0.0, 0.2, 0.0, 0.0};
  double best = 1e300, best_sigma = 0.0;
  for (double z = -8.0; z <= 8.0; z += 0.01) {
    Head dz{};
    const double l = head_loss(spec, Head{z, 0, 0, 0, 0}, t, dz);
    if (l < best) {
      best = l;
      best_sigma = decode(spec, Head{z, 0, 0, 0, 0}).sigma_lat_mps;
    }
  }
  EXPECT_NEAR(best_sigma, 0.2, 0.01);
}
