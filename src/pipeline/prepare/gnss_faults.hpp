#pragma once
// Faults injected into GNSS fixes, to test a filter's defences on real data
// (docs/gnss-integrity.md): what a real receiver produces now and then (a multipath jump, a wrong
// fix held for a while, a float solution that wanders off).
//   jump: the first fix at or after start_s is moved by offset (one epoch);
//   step: every fix in [start_s, start_s + duration_s) is moved by offset;
//   ramp: every fix in that window is moved by offset * (t - start_s) / duration_s, a slow drift
//         that ends at the full offset (after the window the fixes are clean again).
// Offsets are north, east, down in metres.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/imu_sample.hpp"
#include "pipeline/prepare/preparation.hpp"

namespace dkf::pipeline {

struct GnssFault {
  enum class Kind { kJump, kStep, kRamp };
  Kind kind = Kind::kJump;
  double start_s = 0.0;
  double duration_s = 0.0;  ///< step and ramp
  Eigen::Vector3d offset_ned_m = Eigen::Vector3d::Zero();
};

const char* fault_kind_name(GnssFault::Kind k);

/// Applies a list of faults to fixes given in time order, one at a time (a plain value: streams).
class GnssFaultInjector {
 public:
  explicit GnssFaultInjector(std::vector<GnssFault> faults);
  /// The fix as the faults leave it; counts the fixes moved.
  GnssFix apply(const GnssFix& fix);
  std::size_t fixes_moved() const { return moved_; }

 private:
  std::vector<GnssFault> faults_;
  std::vector<bool> jump_done_;
  std::size_t moved_ = 0;
};

/// The whole list at once.
std::vector<GnssFix> inject_gnss_faults(const std::vector<GnssFix>& fixes,
                                        const std::vector<GnssFault>& faults);
/// The faults as the preparation stage's per-fix step, for fixes streamed one at a time (the
/// same fixes moved as inject_gnss_faults); empty when there are none.
GnssFixStage gnss_fault_stage(const std::vector<GnssFault>& faults);

/// A fault as text, "kind,start_s,duration_s,north_m,east_m,down_m" (the --gnss-fault option);
/// throws InputError naming `what` and the part that is wrong.
GnssFault parse_gnss_fault(const std::string& text, const std::string& what);

/// One line describing the faults, for the run's data notes (empty when none).
std::string describe_gnss_faults(const std::vector<GnssFault>& faults);

}  // namespace dkf::pipeline
