#pragma once
// Fixed-interval Rauch-Tung-Striebel smoothing of a closed-loop error-state filter (Rauch, Tung and
// Striebel 1965; the error-state form as in Groves 2013, section 3.4.2), for training targets that
// use the data after an epoch as well as before it.
//
// Closed-loop bookkeeping. At every update event k the filter has a prior error mean x-_k (zero,
// unless a modelling step injected one), updates to x+_k, and feeds x+_k back, so the INS after
// event k carries the error e+_k = e-_k - x+_k whose filtered mean is zero with covariance P+_k.
// Between events e-_{k+1} = Phi_k e+_k + w_k. The RTS recursion on e+ then reads
//   s_k = C_k (s_{k+1} + x+_{k+1} - x-_{k+1}),   C_k = P+_k Phi_k^T (P-_{k+1})^-1,   s_last = 0,
// with s_k = E[e+_k | all events], and the smoothed error of the INS before the k-th correction is
//   E[e-_k | all] = x+_k + s_k           (the smoothed counterpart of the filter's x+_k),
//   Cov[e-_k | all] = P+_k + C_k (P^s_{k+1} - P-_{k+1}) C_k^T   (the same recursion on e+).
// s_k is a level: the error the filter left in the INS, which persists from event to event. A
// filter that fed back the smoothed estimates would apply at event k only what the smoothed
// trajectory adds to its propagated predecessor,
//   c_k = x+_k + s_k - Phi_k s_{k-1},
// the smoothed counterpart of the correction x+_k as a per-event quantity (summed over the events,
// the c_k give the smoothed trajectory). This is what a modelling step that replaces x+ must learn.
#include <cstddef>
#include <vector>

#include "filter/error_state.hpp"

namespace dkf::filter {

/// One update event of the filter (a GNSS fix, a non-holonomic pseudo-measurement, or a modelling
/// step's injected prior), with what the smoother needs of it.
struct SmootherNode {
  std::size_t record_index = 0;  ///< the runner's epoch counter at the event
  double t_s = 0.0;
  bool gnss = false;  ///< a GNSS position update (the epochs a model is trained on)
  Vec15 dx_prior = Vec15::Zero();
  Vec15 dx_post = Vec15::Zero();  ///< x+ (fed back after the event)
  Mat15 P_prior = Mat15::Zero();
  Mat15 P_post = Mat15::Zero();
  /// Transition of the error state from the previous event's feedback to this event (identity for
  /// the first).
  Mat15 Phi_from_prev = Mat15::Identity();
};

struct SmoothedError {
  Vec15 dx = Vec15::Zero();          ///< E[e-_k | all events in the interval]
  Vec15 sigma = Vec15::Zero();       ///< square root of the diagonal of its covariance
  Vec15 residual = Vec15::Zero();    ///< s_k = E[e+_k | all]: what the filter's correction left
  Vec15 correction = Vec15::Zero();  ///< c_k: the smoothed per-event correction
};

/// Smooths the events [begin, end) of `nodes` as one fixed interval (events outside it are not
/// used: training and validation segments are smoothed apart so that neither sees the other's
/// data). Throws NumericalError if a prior covariance is not positive definite.
std::vector<SmoothedError> smooth_closed_loop(const std::vector<SmootherNode>& nodes,
                                              std::size_t begin, std::size_t end);

}  // namespace dkf::filter
