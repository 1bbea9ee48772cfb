#pragma once
// The part of a motion network that `dkf motion tune` (experimental.tune_mode network) trains
// through the filter: the head's two rows that give the lateral and vertical log sigmas (z0, z1 of
// motion_head.hpp), their weights over the last convolution's features and their biases. AI-IMU
// trains its whole network through its filter by back-propagation (Brossard et al. 2020); dkf's
// filter is not differentiable, so a derivative-free search trains these rows only: 2 (channels +
// 1) numbers, which set how the sigmas vary with the features, not only their level and spread (the
// calibration's four numbers, sigma_calibration.hpp).
#include <Eigen/Core>
#include <vector>

#include "learn/conv_net.hpp"

namespace dkf::motion {

/// Flat indices into net.parameters(): head.weight row 0, row 1, then head.bias 0, 1.
inline std::vector<Eigen::Index> sigma_row_parameters(const learn::ConvNet<float>& net) {
  const learn::ParamSlot& w = net.slot("head.weight");
  const learn::ParamSlot& b = net.slot("head.bias");
  std::vector<Eigen::Index> idx;
  for (Eigen::Index r = 0; r < 2; ++r)
    for (Eigen::Index c = 0; c < w.cols; ++c) idx.push_back(w.offset + r * w.cols + c);
  idx.push_back(b.offset);
  idx.push_back(b.offset + 1);
  return idx;
}

/// The network with delta added to the parameters at idx (sizes equal).
inline learn::ConvNet<float> with_deltas(learn::ConvNet<float> net,
                                         const std::vector<Eigen::Index>& idx,
                                         const std::vector<double>& delta) {
  for (std::size_t i = 0; i < idx.size(); ++i)
    net.parameters()(idx[i]) += static_cast<float>(delta[i]);
  return net;
}

}  // namespace dkf::motion
