#pragma once
// Strapdown INS mechanization in the local-level NED frame on the WGS-84 ellipsoid.
//
// The algorithm is the two-sample (previous + current increment) scheme of Savage, "Strapdown
// Inertial Navigation Integration Algorithm Design", J. Guidance Control Dyn. 21(1-2), 1998, in the
// n-frame form of Shin, "Accuracy Improvement of Low Cost INS/GPS for Land Applications", MSc
// thesis, U. Calgary, 2001, section 2.4: velocity first (with the sculling and rotation
// compensation and the Coriolis/gravity term at the extrapolated mid-epoch), then position
// (trapezoidal), then attitude (coning-compensated body rotation vector and the n-frame rotation
// over the interval, at the interpolated mid-epoch).
#include "common/imu_sample.hpp"
#include "common/nav_state.hpp"

namespace dkf::ins {

class Strapdown {
 public:
  explicit Strapdown(const NavState& initial) : cur_(initial), prev_(initial) {}

  /// Integrates one bias-corrected increment. dt must be positive (the caller screens the data).
  void propagate(const ImuIncrement& inc);

  /// Replaces the state (closed-loop feedback, re-initialisation). Keeps the extrapolation history
  /// consistent by shifting the previous state by the same correction.
  void set_state(const NavState& s);
  /// Forgets the previous increment and state history (after a data gap).
  void reset_history();

  const NavState& state() const { return cur_; }

 private:
  NavState cur_;
  NavState prev_;
  ImuIncrement prev_inc_;
  bool have_prev_inc_ = false;
  double prev_dt_s_ = 0.0;
};

}  // namespace dkf::ins
