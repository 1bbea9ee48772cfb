#pragma once
// Road-vehicle trajectories from a list of manoeuvres (a motion profile), turned into the
// KinematicsFn that generate_truth integrates.
//
// The vehicle state is its horizontal speed v along the heading psi and its climb rate c (up
// positive):
//   v_n = (v cos psi, v sin psi, -c),   a_n = dv_n/dt,   rpy = (0, atan2(c, v), psi).
// Each segment changes one of v, psi (through the yaw rate r = dpsi/dt) or c with a cycloidal blend
// (x - sin(2 pi x) / (2 pi)), so the longitudinal acceleration, the yaw rate and the climb rate,
// and their derivatives, start and end every segment at zero: velocity and attitude are C2, the IMU
// output C1, and the increments stay integrable to the precision generate_truth's quadrature gives.
// Heading 0 is north and a positive turn is to the right (clockwise seen from above: NED yaw).
#include <memory>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "sim/kinematic_truth.hpp"

namespace dkf::sim {

struct MotionStart {
  double lat_rad = 0.0;
  double lon_rad = 0.0;
  double h_m = 0.0;
  double yaw_rad = 0.0;
  double speed_mps = 0.0;
};

struct Segment {
  enum class Type {
    kAccelerate,  ///< speed -> target_speed_mps over duration_s (or at mean accel_mps2)
    kCruise,      ///< constant speed for duration_s (or distance_m); at speed 0 a standstill
    kTurn,        ///< heading change angle_rad at yaw_rate_radps (or on radius_m), ramps of ramp_s
    kStop,        ///< decelerate to 0 over duration_s, then stand for dwell_s
    kClimb,       ///< height change height_m over duration_s at constant speed, ramps of ramp_s
  };
  Type type = Type::kCruise;
  double duration_s = 0.0;
  double target_speed_mps = 0.0;
  double accel_mps2 = 0.0;      ///< accelerate: mean |acceleration|, used when duration_s is 0
  double distance_m = 0.0;      ///< cruise: used when duration_s is 0
  double angle_rad = 0.0;       ///< turn: positive right
  double yaw_rate_radps = 0.0;  ///< turn: peak |yaw rate|
  double radius_m = 0.0;        ///< turn: used when yaw_rate_radps is 0
  double ramp_s = 2.0;          ///< turn, climb: cycloidal ramp in and out of the plateau
  double dwell_s = 0.0;         ///< stop
  double height_m = 0.0;        ///< climb: positive up
};

struct MotionProfile {
  std::string name;
  MotionStart start;
  std::vector<Segment> segments;
};

const char* segment_type_name(Segment::Type t);

/// A segment that cannot be driven; index is 0-based, so a reader can point at the segment's line.
class SegmentError : public InputError {
 public:
  SegmentError(std::size_t index, const std::string& message)
      : InputError(message), index_(index) {}
  std::size_t index() const { return index_; }

 private:
  std::size_t index_;
};

/// A compiled profile: piecewise closed-form kinematics. Cheap to copy (shares the compiled
/// pieces).
class Trajectory {
 public:
  /// Throws SegmentError "segment <i> (<type>): <what>" (i from 1) for a segment that cannot be
  /// driven: a turn or climb at standstill, a non-positive duration, a ramp longer than half its
  /// segment, ...
  explicit Trajectory(const MotionProfile& profile);

  Kinematics operator()(double t_s) const;
  double duration_s() const;
  const MotionStart& start() const { return start_; }
  /// Start time of segment i (0-based), s.
  double segment_start_s(std::size_t i) const;

  KinematicsFn kinematics() const {
    return [self = *this](double t) { return self(t); };
  }

  struct Piece;

 private:
  MotionStart start_;
  std::shared_ptr<const std::vector<Piece>> pieces_;
  std::vector<double> segment_start_s_;
};

/// Truth and exact IMU output of a profile at rate_hz for its whole duration (or duration_s if >
/// 0).
TruthRun generate_profile_truth(const MotionProfile& profile, double rate_hz,
                                double duration_s = 0.0);

}  // namespace dkf::sim
