#pragma once
// The states a Schmidt "consider" update leaves uncorrected (S. F. Schmidt, Application of
// state-space methods to navigation problems, Advances in Control Systems 3, 1966): their rows of
// the gain are zero, so the measurement does not move them, and the Joseph form keeps P exact for
// that gain. The vehicle-motion pseudo-measurements use it (Ekf::update_vehicle_velocity): their
// errors are correlated over seconds, and what they correct through the covariance can accumulate
// them (docs/motion.md).
#include <Eigen/Core>

#include "filter/error_state.hpp"

namespace dkf::filter {

struct ConsiderStates {
  bool position = false;  ///< the three position errors
  /// The heading: the down component of the attitude error (dtheta_d) and the z gyro bias, which a
  /// road vehicle's heading drifts with.
  bool heading = false;

  bool any() const { return position || heading; }

  /// Zeroes K's rows of the states left out; rows beyond the 15 (an augmented block) are kept.
  template <class Derived>
  void apply(Eigen::MatrixBase<Derived>& K) const {
    if (position) K.template middleRows<3>(kPos).setZero();
    if (heading) {
      K.row(kAtt + 2).setZero();
      K.row(kBg + 2).setZero();
    }
  }
};

}  // namespace dkf::filter
