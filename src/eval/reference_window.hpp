#pragma once
// eval::ReferenceTrack::at on a reference read as it is needed: queries in nondecreasing time pull
// states from a stream and drop the ones no later query can use, so memory is the few states around
// the current time. Each state pulled is also handed to an observer (the odometry metric).
#include <deque>
#include <functional>
#include <optional>

#include "common/nav_state.hpp"

namespace dkf::eval {

class ReferenceWindow {
 public:
  using Pull = std::function<bool(NavState&)>;
  /// hole_s: the longest interval interpolated across (ReferenceTrack's default: 0.25 s or 1.5
  /// times the reference's median interval, which the planning pass measures).
  ReferenceWindow(Pull pull, double hole_s) : pull_(std::move(pull)), hole_s_(hole_s) {}
  void set_observer(std::function<void(const NavState&)> f) { observer_ = std::move(f); }
  /// The reference at t (as ReferenceTrack::at); t must not decrease from call to call.
  std::optional<NavState> at(double t_s);
  /// Reads the rest of the stream (for the observer).
  void drain();

 private:
  bool pull_one();
  Pull pull_;
  double hole_s_;
  std::function<void(const NavState&)> observer_;
  std::deque<NavState> win_;
  std::optional<double> first_t_;
  bool done_ = false;
};

}  // namespace dkf::eval
