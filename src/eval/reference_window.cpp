#include "eval/reference_window.hpp"

#include <algorithm>
#include <cmath>

#include "eval/reference_track.hpp"

namespace dkf::eval {

bool ReferenceWindow::pull_one() {
  if (done_) return false;
  NavState s;
  if (!pull_(s)) {
    done_ = true;
    return false;
  }
  if (!first_t_) first_t_ = s.t_s;
  if (observer_) observer_(s);
  win_.push_back(s);
  return true;
}

void ReferenceWindow::drain() {
  while (pull_one()) {
    if (win_.size() > 2) win_.pop_front();
  }
}

std::optional<NavState> ReferenceWindow::at(double t) {
  // States up to the first at or after t (the one after t + 1e-9 decides "outside the span").
  while ((win_.empty() || win_.back().t_s < t + 1e-9) && pull_one()) {
  }
  if (win_.empty() || t < *first_t_ - 1e-9 || t > win_.back().t_s + 1e-9) return std::nullopt;
  // Keep the last state before t: later queries are not earlier.
  while (win_.size() >= 2 && win_[1].t_s < t) win_.pop_front();
  auto it = std::lower_bound(win_.begin(), win_.end(), t,
                             [](const NavState& a, double v) { return a.t_s < v; });
  if (it == win_.end()) return win_.back();
  if (std::abs(it->t_s - t) < 1e-9 || it == win_.begin()) return *it;
  const NavState& b = *it;
  const NavState& a = *(it - 1);
  if (b.t_s - a.t_s > hole_s_) return std::nullopt;
  return interpolate_reference(a, b, t);
}

}  // namespace dkf::eval
