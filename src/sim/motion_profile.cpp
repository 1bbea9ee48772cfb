#include "sim/motion_profile.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/error.hpp"

namespace dkf::sim {

namespace {

/// Plateau of height 1 entered and left through cycloidal ramps of length tr, total length T. On
/// the way up P(x) = x - sin(2 pi x) / (2 pi), x = t / tr: its first and second derivatives are
/// zero at both ends of each ramp, so the rate it shapes is C2 and the acceleration and the
/// Euler-angle accelerations derived from it are continuous. (A raised-cosine ramp is only C1: its
/// jumps in the second derivative cost the increments' Gauss-Legendre quadrature about 3e-6 m/s per
/// boundary, visible after a few climbs.)
struct Plateau {
  double T = 0.0, tr = 0.0;

  double up(double t) const {
    const double x = t / tr;
    return x - std::sin(2.0 * M_PI * x) / (2.0 * M_PI);
  }
  double up_dot(double t) const { return (1.0 - std::cos(2.0 * M_PI * t / tr)) / tr; }
  double up_int(double t) const {
    const double x = t / tr;
    return tr * (0.5 * x * x + (std::cos(2.0 * M_PI * x) - 1.0) / (4.0 * M_PI * M_PI));
  }
  double total() const { return T - tr; }  ///< integral over [0, T]

  double value(double t) const {
    if (tr <= 0.0) return 1.0;
    if (t < tr) return up(t);
    if (t > T - tr) return up(T - t);
    return 1.0;
  }
  double rate(double t) const {
    if (tr <= 0.0) return 0.0;
    if (t < tr) return up_dot(t);
    if (t > T - tr) return -up_dot(T - t);
    return 0.0;
  }
  double integral(double t) const {
    if (tr <= 0.0) return t;
    if (t < tr) return up_int(t);
    if (t > T - tr) return total() - up_int(T - t);
    return 0.5 * tr + (t - tr);
  }
};

std::string where(std::size_t i, Segment::Type t) {
  return "segment " + std::to_string(i + 1) + " (" + segment_type_name(t) + ")";
}

}  // namespace

/// One closed-form stretch: speed blends v0 -> v0 + dv over T (cycloidal), yaw rate r_peak * P(t),
/// climb rate c_peak * Q(t).
struct Trajectory::Piece {
  double t0 = 0.0, T = 0.0;
  double v0 = 0.0, dv = 0.0;
  double psi0 = 0.0, r_peak = 0.0;
  double c_peak = 0.0;
  Plateau yaw_shape, climb_shape;
};

const char* segment_type_name(Segment::Type t) {
  switch (t) {
    case Segment::Type::kAccelerate:
      return "accelerate";
    case Segment::Type::kCruise:
      return "cruise";
    case Segment::Type::kTurn:
      return "turn";
    case Segment::Type::kStop:
      return "stop";
    case Segment::Type::kClimb:
      return "climb";
  }
  return "?";
}

Trajectory::Trajectory(const MotionProfile& profile) : start_(profile.start) {
  auto pieces = std::make_shared<std::vector<Piece>>();
  double t = 0.0, v = start_.speed_mps, psi = start_.yaw_rad;
  if (!(v >= 0.0)) throw InputError("start: speed must be >= 0");
  auto add = [&](Piece p) {
    p.t0 = t;
    p.v0 = v;
    p.psi0 = psi;
    t += p.T;
    v += p.dv;
    psi += p.r_peak * p.yaw_shape.total();
    pieces->push_back(p);
  };
  for (std::size_t i = 0; i < profile.segments.size(); ++i) {
    const Segment& s = profile.segments[i];
    const std::string w = where(i, s.type);
    auto need_positive = [&](double x, const char* what) {
      if (!(x > 0.0) || !std::isfinite(x))
        throw SegmentError(i, w + ": " + what + " must be positive");
    };
    segment_start_s_.push_back(t);
    Piece p;
    p.yaw_shape = {1.0, 0.0};
    p.climb_shape = {1.0, 0.0};
    switch (s.type) {
      case Segment::Type::kAccelerate: {
        if (!(s.target_speed_mps >= 0.0)) throw SegmentError(i, w + ": target speed must be >= 0");
        p.dv = s.target_speed_mps - v;
        p.T = s.duration_s;
        if (p.T <= 0.0) {
          need_positive(s.accel_mps2, "duration_s or accel_mps2");
          p.T = std::abs(p.dv) / s.accel_mps2;
        }
        need_positive(p.T, "duration (speed change / acceleration)");
        break;
      }
      case Segment::Type::kCruise: {
        p.T = s.duration_s;
        if (p.T <= 0.0) {
          need_positive(s.distance_m, "duration_s or distance_m");
          if (v <= 0.0) throw SegmentError(i, w + ": a cruise by distance needs a speed above 0");
          p.T = s.distance_m / v;
        }
        need_positive(p.T, "duration_s");
        break;
      }
      case Segment::Type::kTurn: {
        if (v <= 0.0) throw SegmentError(i, w + ": cannot turn at standstill (speed is 0)");
        if (s.angle_rad == 0.0 || !std::isfinite(s.angle_rad))
          throw SegmentError(i, w + ": angle must be non-zero");
        double rate = s.yaw_rate_radps;
        if (rate <= 0.0) {
          need_positive(s.radius_m, "yaw rate or radius");
          rate = v / s.radius_m;
        }
        need_positive(rate, "yaw rate");
        if (!(s.ramp_s >= 0.0)) throw SegmentError(i, w + ": ramp_s must be >= 0");
        // A turn too short to reach the plateau becomes two ramps meeting at the peak rate.
        const double plateau_s = std::abs(s.angle_rad) / rate;
        const double tr = std::min(s.ramp_s, plateau_s);
        p.T = plateau_s + tr;
        p.yaw_shape = {p.T, tr};
        p.r_peak = std::copysign(rate, s.angle_rad);
        break;
      }
      case Segment::Type::kStop: {
        if (v > 0.0) {
          need_positive(s.duration_s, "duration_s (deceleration time)");
          Piece decel;
          decel.yaw_shape = decel.climb_shape = {1.0, 0.0};
          decel.T = s.duration_s;
          decel.dv = -v;
          add(decel);
        }
        if (s.dwell_s < 0.0) throw SegmentError(i, w + ": dwell_s must be >= 0");
        if (s.dwell_s == 0.0) continue;
        p.T = s.dwell_s;
        break;
      }
      case Segment::Type::kClimb: {
        if (v <= 0.0) throw SegmentError(i, w + ": cannot climb at standstill (speed is 0)");
        need_positive(s.duration_s, "duration_s");
        if (s.height_m == 0.0 || !std::isfinite(s.height_m))
          throw SegmentError(i, w + ": height_m must be non-zero");
        if (!(s.ramp_s >= 0.0) || 2.0 * s.ramp_s > s.duration_s)
          throw SegmentError(i, w + ": ramp_s must be between 0 and half of duration_s");
        p.T = s.duration_s;
        p.climb_shape = {p.T, s.ramp_s};
        p.c_peak = s.height_m / p.climb_shape.total();
        break;
      }
    }
    add(p);
  }
  if (pieces->empty()) {
    // An empty profile is a standstill (or a straight line at the start speed) of no length.
    Piece p;
    p.yaw_shape = p.climb_shape = {1.0, 0.0};
    p.v0 = v;
    p.psi0 = psi;
    pieces->push_back(p);
  }
  pieces_ = std::move(pieces);
}

double Trajectory::duration_s() const {
  return pieces_->back().t0 + pieces_->back().T;
}

double Trajectory::segment_start_s(std::size_t i) const {
  return segment_start_s_.at(i);
}

Kinematics Trajectory::operator()(double t_s) const {
  const std::vector<Piece>& ps = *pieces_;
  // Last piece starting at or before t (beyond the end the last piece's end state continues
  // unchanged).
  auto it = std::upper_bound(ps.begin(), ps.end(), t_s,
                             [](double t, const Piece& p) { return t < p.t0; });
  const Piece& p = it == ps.begin() ? ps.front() : *(it - 1);
  const double u = std::clamp(t_s - p.t0, 0.0, p.T);
  const bool past_end = t_s - p.t0 > p.T;

  // Speed: cycloidal blend S(x) = x - sin(2 pi x) / (2 pi); acceleration and jerk are zero at both
  // ends.
  const double x = p.T > 0.0 ? u / p.T : 1.0;
  const double v = p.v0 + p.dv * (x - std::sin(2.0 * M_PI * x) / (2.0 * M_PI));
  const double dv = (past_end || p.T <= 0.0) ? 0.0 : p.dv * (1.0 - std::cos(2.0 * M_PI * x)) / p.T;
  const double psi = p.psi0 + p.r_peak * p.yaw_shape.integral(u);
  const double r = past_end ? 0.0 : p.r_peak * p.yaw_shape.value(u);
  const double c = past_end ? 0.0 : p.c_peak * p.climb_shape.value(u);
  const double dc = past_end ? 0.0 : p.c_peak * p.climb_shape.rate(u);

  Kinematics k;
  const double cp = std::cos(psi), sp = std::sin(psi);
  k.v_n = Vector3d(v * cp, v * sp, c == 0.0 ? 0.0 : -c);  // no -0 in the files
  k.a_n = Vector3d(dv * cp - v * r * sp, dv * sp + v * r * cp, -dc);
  // The body follows the path: pitch is the flight-path angle (zero whenever c is, so also at
  // rest).
  const double pitch = (c == 0.0) ? 0.0 : std::atan2(c, v);
  const double pitch_rate = (c == 0.0 && dc == 0.0) ? 0.0 : (dc * v - c * dv) / (v * v + c * c);
  k.rpy = Vector3d(0.0, pitch, wrap_pi(psi));
  k.rpy_rate = Vector3d(0.0, pitch_rate, r);
  return k;
}

TruthRun generate_profile_truth(const MotionProfile& profile, double rate_hz, double duration_s) {
  const Trajectory traj(profile);
  const double T = duration_s > 0.0 ? duration_s : traj.duration_s();
  return generate_truth(traj.kinematics(), profile.start.lat_rad, profile.start.lon_rad,
                        profile.start.h_m, T, rate_hz);
}

}  // namespace dkf::sim
