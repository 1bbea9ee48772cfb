#include "eval/reference_motion.hpp"

#include <fmt/format.h>

#include <cmath>

#include "common/error.hpp"

namespace dkf::eval {

Oracle parse_oracle(const std::string& name, const std::string& what) {
  if (name == "lateral") return Oracle::kLateral;
  if (name == "velocity") return Oracle::kVelocity;
  if (name == "velocity_heading") return Oracle::kVelocityHeading;
  if (name == "ned_velocity") return Oracle::kNedVelocity;
  throw InputError(fmt::format(
      "{}: '{}' is not an oracle (lateral, velocity, velocity_heading, ned_velocity)", what, name));
}

const char* oracle_name(Oracle o) {
  switch (o) {
    case Oracle::kLateral:
      return "lateral";
    case Oracle::kVelocity:
      return "velocity";
    case Oracle::kVelocityHeading:
      return "velocity_heading";
    case Oracle::kNedVelocity:
      return "ned_velocity";
  }
  return "?";
}

ReferenceMotionSource::ReferenceMotionSource(std::shared_ptr<const ReferenceTrack> reference,
                                             bool reference_has_attitude, const OracleOptions& opt)
    : ref_(std::move(reference)), ref_attitude_(reference_has_attitude), opt_(opt) {}

std::optional<Eigen::Vector3d> ReferenceMotionSource::velocity_n(double t_s,
                                                                 const NavState& at_t) const {
  if (!opt_.velocity_from_positions) return at_t.v_n;
  const std::optional<NavState> a = ref_->at(t_s - opt_.half_span_s);
  const std::optional<NavState> b = ref_->at(t_s + opt_.half_span_s);
  if (!a || !b) return std::nullopt;
  return position_error_ned(*b, *a) / (2.0 * opt_.half_span_s);
}

std::optional<filter::MotionMeasurement> ReferenceMotionSource::measure(
    const filter::MotionContext& ctx) {
  const bool entering = ctx.gnss_hidden && !was_hidden_;
  was_hidden_ = ctx.gnss_hidden;
  if (opt_.only_in_outages && !ctx.gnss_hidden) {
    if (!(opt_.nhc_sigma_mps > 0.0)) return std::nullopt;
    filter::MotionMeasurement nhc;
    nhc.sigma_lat_up_mps = Eigen::Vector2d::Constant(opt_.nhc_sigma_mps);
    return nhc;
  }
  const std::optional<NavState> r = ref_->at(ctx.t_s);
  if (!r || !ctx.nav) return std::nullopt;
  const std::optional<Eigen::Vector3d> v_n = velocity_n(ctx.t_s, *r);
  if (!v_n) return std::nullopt;
  filter::MotionMeasurement m;
  if (opt_.kind == Oracle::kNedVelocity) {
    m.v_n_mps = *v_n;
    m.sigma_v_n_mps = opt_.sigma_mps;
    return m;
  }
  if (!ref_attitude_) return std::nullopt;  // refused before the run (needs body axes)
  const Eigen::Vector3d v_b = r->C_bn().transpose() * *v_n;
  m.sigma_lat_up_mps = Eigen::Vector2d::Constant(opt_.sigma_mps);
  m.lat_up_mps = v_b.tail<2>();
  if (opt_.kind != Oracle::kLateral) {
    m.forward_speed_mps = v_b.x();
    m.sigma_forward_mps = opt_.sigma_mps;
  }
  // The heading once, where the outage begins: what the outage starts from, not a heading aid
  // throughout (a source that knew the heading all along would be a compass, not a motion model).
  if (opt_.kind == Oracle::kVelocityHeading && entering) {
    m.yaw_rad = r->rpy().z();
    m.sigma_yaw_rad = opt_.sigma_yaw_rad;
  }
  return m;
}

}  // namespace dkf::eval
