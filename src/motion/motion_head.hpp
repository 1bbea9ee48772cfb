#pragma once
// The motion network's head: five raw outputs z turned into pseudo-measurements with bounded
// standard deviations, and the training loss on them.
//   z0, z1: log sigma of the zero lateral / vertical vehicle velocity, mapped into
//           [log sigma_min, log sigma_max] by a sigmoid (bounded as AI-IMU bounds its learned
//           covariances, 10^(+-3) around a base value; Brossard et al. 2020, section IV);
//   z2:     forward speed, standardised by the training data's mean and spread;
//   z3:     log sigma of the forward speed, bounded likewise;
//   z4:     logit of the probability that the vehicle stands still.
// Loss per epoch: Gaussian negative log-likelihood of the reference lateral and vertical velocity
// under N(0, sigma^2) and of the forward speed under N(mu, sigma^2), plus the binary cross-entropy
// of the stationarity (constants dropped).
#include <array>

namespace dkf::motion {

inline constexpr int kHeadSize = 5;
using Head = std::array<double, kHeadSize>;

struct HeadSpec {
  double sigma_lat_min_mps = 0.005, sigma_lat_max_mps = 2.0;  ///< lateral and vertical
  double sigma_fwd_min_mps = 0.02, sigma_fwd_max_mps = 10.0;
  double speed_mean_mps = 0.0, speed_std_mps = 1.0;  ///< from the training data
};

struct HeadOutput {
  double sigma_lat_mps, sigma_up_mps;
  double forward_speed_mps, sigma_forward_mps;
  double p_stationary;
};

/// Reference values at one epoch, in the vehicle frame; stationary is 0 or 1.
struct HeadTarget {
  double v_fwd_mps = 0.0, v_lat_mps = 0.0, v_up_mps = 0.0;
  double stationary = 0.0;
};

HeadOutput decode(const HeadSpec& spec, const Head& z);

/// The loss's parts: lateral, vertical, forward-speed NLL and the stop cross-entropy.
using LossParts = std::array<double, 4>;

/// The loss at one epoch and its gradient with respect to z (written into dz); parts, when given,
/// receives the four terms (their sum is the loss).
double head_loss(const HeadSpec& spec, const Head& z, const HeadTarget& t, Head& dz,
                 LossParts* parts = nullptr);

}  // namespace dkf::motion
