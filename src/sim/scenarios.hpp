#pragma once
// Analytic trajectories with closed-form kinematics, for verifying the mechanization and the
// filters against exact truth (GTSAM-style scenario tests).
#include <cmath>

#include "sim/kinematic_truth.hpp"

namespace dkf::sim {

/// At rest, level, heading yaw_rad.
inline KinematicsFn stationary(double yaw_rad = 0.0) {
  return [yaw_rad](double) {
    Kinematics k;
    k.rpy = Vector3d(0.0, 0.0, yaw_rad);
    return k;
  };
}

/// Constant speed with constant heading (north = 0, east = pi/2), level, at constant height:
/// heading 0 follows a meridian, heading pi/2 a parallel.
inline KinematicsFn constant_velocity(double speed_mps, double heading_rad) {
  return [=](double) {
    Kinematics k;
    k.v_n = Vector3d(speed_mps * std::cos(heading_rad), speed_mps * std::sin(heading_rad), 0.0);
    k.rpy = Vector3d(0.0, 0.0, heading_rad);
    return k;
  };
}

/// Level turn at constant speed and yaw rate (a circle of radius speed / yaw_rate).
inline KinematicsFn constant_turn(double speed_mps, double yaw_rate_radps, double yaw0_rad = 0.0) {
  return [=](double t) {
    Kinematics k;
    const double psi = yaw0_rad + yaw_rate_radps * t;
    k.v_n = Vector3d(speed_mps * std::cos(psi), speed_mps * std::sin(psi), 0.0);
    k.a_n = Vector3d(-speed_mps * yaw_rate_radps * std::sin(psi),
                     speed_mps * yaw_rate_radps * std::cos(psi), 0.0);
    k.rpy = Vector3d(0.0, 0.0, wrap_pi(psi));
    k.rpy_rate = Vector3d(0.0, 0.0, yaw_rate_radps);
    return k;
  };
}

/// Straight climb: horizontal speed along a heading, constant climb rate, pitched along the path.
inline KinematicsFn climb(double horizontal_speed_mps, double climb_rate_mps, double heading_rad) {
  return [=](double) {
    Kinematics k;
    k.v_n = Vector3d(horizontal_speed_mps * std::cos(heading_rad),
                     horizontal_speed_mps * std::sin(heading_rad), -climb_rate_mps);
    k.rpy = Vector3d(0.0, std::atan2(climb_rate_mps, horizontal_speed_mps), heading_rad);
    return k;
  };
}

/// A weaving drive: speed and heading oscillate, so every filter state is excited (sinusoidal
/// acceleration, turns both ways, pitch and roll motion).
inline KinematicsFn weaving(double mean_speed_mps) {
  return [=](double t) {
    Kinematics k;
    const double w1 = 2 * M_PI / 40.0, w2 = 2 * M_PI / 60.0;
    const double speed = mean_speed_mps + 3.0 * std::sin(w1 * t);
    const double dspeed = 3.0 * w1 * std::cos(w1 * t);
    const double psi = 0.6 * std::sin(w2 * t) + 0.002 * t;
    const double dpsi = 0.6 * w2 * std::cos(w2 * t) + 0.002;
    const double vd = 0.3 * std::sin(w1 * t), dvd = 0.3 * w1 * std::cos(w1 * t);
    k.v_n = Vector3d(speed * std::cos(psi), speed * std::sin(psi), vd);
    k.a_n = Vector3d(dspeed * std::cos(psi) - speed * dpsi * std::sin(psi),
                     dspeed * std::sin(psi) + speed * dpsi * std::cos(psi), dvd);
    k.rpy = Vector3d(0.05 * std::sin(w2 * t), 0.03 * std::sin(w1 * t), wrap_pi(psi));
    k.rpy_rate = Vector3d(0.05 * w2 * std::cos(w2 * t), 0.03 * w1 * std::cos(w1 * t), dpsi);
    return k;
  };
}

}  // namespace dkf::sim

// ---- Road-vehicle motion profiles (config/profiles/city.yaml is the same drive as city_drive())
// ----
#include "sim/motion_profile.hpp"

namespace dkf::sim {

/// A city drive of about 10 minutes around Karlsruhe: blocks with 90-degree turns both ways,
/// traffic-light stops, a roundabout, a short hill. Every segment type occurs.
inline MotionProfile city_drive() {
  using T = Segment::Type;
  constexpr double d = M_PI / 180.0;
  MotionProfile p;
  p.name = "city";
  p.start = {49.0069 * d, 8.4037 * d, 115.0, 30.0 * d, 0.0};
  auto acc = [](double v, double T_s) {
    Segment s;
    s.type = T::kAccelerate;
    s.target_speed_mps = v;
    s.duration_s = T_s;
    return s;
  };
  auto cruise = [](double T_s) {
    Segment s;
    s.type = T::kCruise;
    s.duration_s = T_s;
    return s;
  };
  auto turn = [](double deg, double radius) {
    Segment s;
    s.type = T::kTurn;
    s.angle_rad = deg * d;
    s.radius_m = radius;
    s.ramp_s = 3.0;
    return s;
  };
  auto stop = [](double T_s, double dwell) {
    Segment s;
    s.type = T::kStop;
    s.duration_s = T_s;
    s.dwell_s = dwell;
    return s;
  };
  auto climb = [](double h, double T_s) {
    Segment s;
    s.type = T::kClimb;
    s.height_m = h;
    s.duration_s = T_s;
    s.ramp_s = 3.0;
    return s;
  };
  // Speeds of 30-50 km/h on the straights, slowing to 5-7 m/s for the corners (lateral acceleration
  // at most about 3 m/s^2, as in ordinary driving).
  p.segments = {
      stop(1.0, 5.0),  acc(12.0, 8.0), cruise(20.0),    acc(6.0, 4.0),     turn(90, 15),
      acc(13.0, 7.0),  cruise(20.0),   stop(6.0, 15.0), acc(12.0, 8.0),    cruise(15.0),
      acc(6.0, 4.0),   turn(-90, 12),  acc(8.0, 4.0),   cruise(8.0),       acc(5.0, 3.0),
      turn(-90, 10),   acc(14.0, 7.0), cruise(30.0),    climb(6.0, 20.0),  cruise(10.0),
      stop(7.0, 20.0), acc(7.0, 5.0),  turn(90, 20),    cruise(10.0),      turn(270, 18),
      acc(12.0, 5.0),  cruise(25.0),   turn(-45, 60),   climb(-6.0, 25.0), turn(45, 60),
      stop(6.0, 30.0), acc(6.0, 5.0),  turn(-90, 14),   acc(11.0, 5.0),    cruise(20.0),
      acc(6.0, 4.0),   turn(90, 14),   acc(15.0, 8.0),  cruise(40.0),      stop(7.0, 10.0),
      acc(6.0, 5.0),   turn(-90, 15),  acc(12.0, 6.0),  cruise(30.0),      acc(6.0, 4.0),
      turn(-90, 15),   acc(12.0, 6.0), cruise(25.0),    stop(6.0, 20.0),   acc(13.0, 8.0),
      cruise(30.0),    acc(6.0, 4.0),  turn(90, 16),    acc(12.0, 6.0),    cruise(30.0),
      stop(7.0, 20.0)};
  return p;
}

}  // namespace dkf::sim
