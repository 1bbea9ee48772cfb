#pragma once
// Gradient descent on the flat parameter buffer: SGD as the paper trained (Eqs. 31-32, with Torch's
// learning-rate decay), optionally with momentum, and Adam.
#include <cstdint>

#include "learn/types.hpp"

namespace dkf::learn {

enum class OptimizerType { Sgd, Adam };

struct OptimizerOptions {
  OptimizerType type = OptimizerType::Sgd;
  /// The paper: 0.05 with a decay of 5e-3, applied as Torch's optim.sgd does:
  /// lr_k = lr / (1 + k * lr_decay) at update k (0-based).
  double learning_rate = 0.05;
  double lr_decay = 5e-3;
  /// SGD momentum as torch.optim.SGD: v = momentum * v + g; p -= lr_k * v. 0 turns it off.
  double momentum = 0.0;
  /// Adam as torch.optim.Adam (bias-corrected moments).
  double beta1 = 0.9, beta2 = 0.999, epsilon = 1e-8;
};

template <class S>
class Optimizer {
 public:
  Optimizer(const OptimizerOptions& o, Eigen::Index parameter_count);
  void step(Vec<S>& params, const Vec<S>& grads);
  /// The learning rate the next step will use.
  double current_learning_rate() const;
  const OptimizerOptions& options() const { return opt_; }

  // State, exposed so that a checkpoint can resume training bit for bit.
  std::int64_t steps = 0;
  Vec<S> m;  ///< momentum buffer (SGD) or first moment (Adam)
  Vec<S> v;  ///< second moment (Adam)

 private:
  OptimizerOptions opt_;
};

/// Scales g so that its Euclidean norm is at most max_norm (torch.nn.utils.clip_grad_norm_).
/// Returns the norm before clipping. max_norm <= 0 leaves g alone.
template <class S>
double clip_grad_norm(Vec<S>& g, double max_norm);

}  // namespace dkf::learn
