#pragma once
// How the filter reads the network's lateral and vertical sigmas: per axis,
//   log sigma_filter = log_scale + exponent * log sigma_network.
// The network learns its sigmas from one record's reference velocity at a time (motion_head.hpp);
// the filter applies them every 0.1 s to errors that are correlated over seconds, so their best
// level and spread for the filter are not the per-record ones. AI-IMU sets that level through the
// filter (Brossard et al. 2020, training on relative displacement); `dkf motion tune` fits these
// four numbers likewise, on the training drives' dead-reckoning error (eval/motion_tuning.hpp).
// exponent 1 and log_scale 0: the network's sigmas as learned; exponent 0: a fixed sigma per axis,
// exp(log_scale), whatever the network says (the fixed constraint tuned the same way).
#include <Eigen/Core>
#include <cmath>

namespace dkf::motion {

struct SigmaCalibration {
  Eigen::Vector2d log_scale = Eigen::Vector2d::Zero();  ///< lateral, vertical; log of m/s
  Eigen::Vector2d exponent = Eigen::Vector2d::Ones();

  Eigen::Vector2d apply(const Eigen::Vector2d& sigma_lat_up_mps) const {
    return Eigen::Vector2d(std::exp(log_scale(0) + exponent(0) * std::log(sigma_lat_up_mps(0))),
                           std::exp(log_scale(1) + exponent(1) * std::log(sigma_lat_up_mps(1))));
  }
  bool identity() const { return log_scale.isZero(0.0) && exponent.isOnes(0.0); }

  /// The ranges a model file may hold (and the tuner searches): beyond them a sigma would leave
  /// any physical range (e^±8 spans 3e-4 to 3e3 around 1 m/s).
  static constexpr double kMaxAbsLogScale = 8.0;
  static constexpr double kMaxExponent = 3.0;
};

}  // namespace dkf::motion
