#include "filter/rts_smoother.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>

#include "common/error.hpp"

namespace dkf::filter {

std::vector<SmoothedError> smooth_closed_loop(const std::vector<SmootherNode>& nodes,
                                              std::size_t begin, std::size_t end) {
  end = std::min(end, nodes.size());
  std::vector<SmoothedError> out(end > begin ? end - begin : 0);
  if (out.empty()) return out;
  Vec15 s = Vec15::Zero();           // E[e+_k | all]
  Mat15 Ps = nodes[end - 1].P_post;  // Cov[e+_k | all]
  out.back().dx = nodes[end - 1].dx_post;
  out.back().sigma = Ps.diagonal().cwiseMax(0.0).cwiseSqrt();
  for (std::size_t k = end - 1; k-- > begin;) {
    const SmootherNode& a = nodes[k];
    const SmootherNode& b = nodes[k + 1];
    const Eigen::LDLT<Mat15> ldlt(b.P_prior);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0.0))
      throw NumericalError(fmt::format(
          "RTS smoother: the prior covariance at t = {:.3f} s is not positive definite", b.t_s));
    // C = P+_k Phi^T (P-_{k+1})^-1, computed as (P-^-1 Phi P+)^T since both covariances are
    // symmetric.
    const Mat15 C = ldlt.solve(b.Phi_from_prev * a.P_post).transpose();
    s = C * (s + b.dx_post - b.dx_prior);
    Ps = a.P_post + C * (Ps - b.P_prior) * C.transpose();
    Ps = 0.5 * (Ps + Ps.transpose());
    out[k - begin].dx = a.dx_post + s;
    out[k - begin].residual = s;
    out[k - begin].sigma = Ps.diagonal().cwiseMax(0.0).cwiseSqrt();
  }
  // The first event of the interval has no smoothed predecessor inside it.
  out.front().correction = out.front().dx;
  for (std::size_t k = begin + 1; k < end; ++k)
    out[k - begin].correction =
        out[k - begin].dx - nodes[k].Phi_from_prev * out[k - begin - 1].residual;
  return out;
}

}  // namespace dkf::filter
