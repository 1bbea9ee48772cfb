#pragma once
// Oracle motion measurements for the evaluation (issue 25: how far could any motion measurement
// bring a GNSS outage?): pseudo-measurements taken from the reference instead of from a model.
// Never a product feature: the reference is what a user does not have. Each oracle bounds what a
// learned source of its kind could give:
//   lateral           the reference's lateral and vertical body velocity (what the non-holonomic
//                     constraint asserts to be zero) as a vehicle-velocity measurement;
//   velocity          the whole body velocity, the forward speed too;
//   velocity_heading  velocity, and the reference's heading once at the start of each outage;
//   ned_velocity      the NED velocity as a velocity-only update: the outage then integrates the
//                     true velocity, whatever the attitude (the floor of every motion aid).
// The body-frame oracles take the body axes from the reference's attitude, so they need one, and
// they carry its timing: KITTI's OXTS attitude lags its motion by about 0.1 s (docs/motion.md),
// 0.3 m/s of false lateral velocity at 10 m/s in a 0.3 rad/s turn. The velocity comes from central
// differences of the reference's positions by default (the outage error is scored against them).
#include <memory>
#include <string>
#include <vector>

#include "common/nav_state.hpp"
#include "eval/reference_track.hpp"
#include "filter/motion_source.hpp"

namespace dkf::eval {

enum class Oracle { kLateral, kVelocity, kVelocityHeading, kNedVelocity };

/// "lateral", "velocity", "velocity_heading", "ned_velocity"; InputError naming `what` otherwise.
Oracle parse_oracle(const std::string& name, const std::string& what);
const char* oracle_name(Oracle o);

struct OracleOptions {
  Oracle kind = Oracle::kVelocity;
  double sigma_mps = 0.05;      ///< of each velocity component
  double sigma_yaw_rad = 1e-3;  ///< of the heading at the outage start
  /// The velocity from the reference's positions (central differences over +-half_span_s), not
  /// from its velocity record: the outage error is scored against those positions, and a
  /// reference's velocity need not agree with them (KITTI's OXTS: 0.5 m in 10 s, and its velocity
  /// lags its attitude by about 0.1 s).
  bool velocity_from_positions = true;
  double half_span_s = 0.25;
  /// Only while the filter's outage schedule hides GNSS: with GNSS the run is the EKF's own, so
  /// the oracle changes nothing but the outage (applied throughout, it also pulls against GNSS).
  bool only_in_outages = true;
  /// Outside outages (only_in_outages), the configuration's own fixed constraint with this sigma
  /// (0: none), so that the oracle run equals the configuration's run until an outage begins.
  double nhc_sigma_mps = 0.0;
};

class ReferenceMotionSource final : public filter::MotionSource {
 public:
  /// reference: the data set's reference on the run's time axis (shared by every copy).
  ReferenceMotionSource(std::shared_ptr<const ReferenceTrack> reference,
                        bool reference_has_attitude, const OracleOptions& opt);
  void observe(const ImuSample&) override {}
  std::optional<filter::MotionMeasurement> measure(const filter::MotionContext& ctx) override;
  const filter::VehicleFrame& vehicle_frame() const override { return vf_; }
  std::unique_ptr<filter::MotionSource> clone() const override {
    return std::make_unique<ReferenceMotionSource>(*this);
  }

 private:
  std::shared_ptr<const ReferenceTrack> ref_;
  bool ref_attitude_;
  OracleOptions opt_;
  filter::VehicleFrame vf_;  // the IMU's own point and axes: the reference is at the IMU
  bool was_hidden_ = false;
  std::optional<Eigen::Vector3d> velocity_n(double t_s, const NavState& at_t) const;
};

}  // namespace dkf::eval
