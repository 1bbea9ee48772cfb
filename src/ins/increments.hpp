#pragma once
// Turns IMU records into the increments the mechanization integrates, whatever form the data has.
#include <optional>

#include "common/imu_sample.hpp"

namespace dkf::ins {

/// Stateful converter: feed records in time order, get the increment over the interval each one
/// closes. Rate records are integrated with the trapezoidal rule between consecutive samples
/// (second-order accurate for sampled, not averaged, rates such as KITTI's OXTS output); increment
/// records pass through with the interval since the previous record. The first record only starts
/// the clock.
class IncrementBuilder {
 public:
  /// Returns the increment over (t_prev, t], or nothing for the first record after construction or
  /// reset().
  std::optional<ImuIncrement> push(const ImuSample& s);
  /// Forget the previous record (after a data gap the interval across it must not be integrated).
  void reset() { prev_.reset(); }

 private:
  std::optional<ImuSample> prev_;
};

}  // namespace dkf::ins
