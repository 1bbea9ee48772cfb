#include "learn/optimizer.hpp"

#include <cmath>

namespace dkf::learn {

template <class S>
Optimizer<S>::Optimizer(const OptimizerOptions& o, Eigen::Index n) : opt_(o) {
  if (o.type == OptimizerType::Adam || o.momentum != 0.0) m.setZero(n);
  if (o.type == OptimizerType::Adam) v.setZero(n);
}

template <class S>
double Optimizer<S>::current_learning_rate() const {
  return opt_.learning_rate / (1.0 + double(steps) * opt_.lr_decay);
}

template <class S>
void Optimizer<S>::step(Vec<S>& p, const Vec<S>& g) {
  const S lr = S(current_learning_rate());
  ++steps;
  if (opt_.type == OptimizerType::Sgd) {
    if (opt_.momentum == 0.0) {
      p.noalias() -= lr * g;  // Eqs. 31-32
    } else {
      m = S(opt_.momentum) * m + g;
      p.noalias() -= lr * m;
    }
    return;
  }
  const S b1 = S(opt_.beta1), b2 = S(opt_.beta2);
  m = b1 * m + (S(1) - b1) * g;
  v = b2 * v + (S(1) - b2) * g.cwiseAbs2();
  const S c1 = S(1) - S(std::pow(opt_.beta1, double(steps)));
  const S c2 = S(1) - S(std::pow(opt_.beta2, double(steps)));
  p.array() -= (lr / c1) * m.array() / ((v.array() / c2).sqrt() + S(opt_.epsilon));
}

template <class S>
double clip_grad_norm(Vec<S>& g, double max_norm) {
  const double n = double(g.norm());
  if (max_norm > 0 && n > max_norm) g *= S(max_norm / (n + 1e-6));
  return n;
}

template class Optimizer<float>;
template class Optimizer<double>;
template double clip_grad_norm<float>(Vec<float>&, double);
template double clip_grad_norm<double>(Vec<double>&, double);

}  // namespace dkf::learn
