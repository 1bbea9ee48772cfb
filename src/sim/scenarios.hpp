#pragma once
// Analytic trajectories with closed-form kinematics, for verifying the mechanization and the filters
// against exact truth (GTSAM-style scenario tests).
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
    k.a_n = Vector3d(-speed_mps * yaw_rate_radps * std::sin(psi), speed_mps * yaw_rate_radps * std::cos(psi), 0.0);
    k.rpy = Vector3d(0.0, 0.0, wrap_pi(psi));
    k.rpy_rate = Vector3d(0.0, 0.0, yaw_rate_radps);
    return k;
  };
}

/// Straight climb: horizontal speed along a heading, constant climb rate, pitched along the path.
inline KinematicsFn climb(double horizontal_speed_mps, double climb_rate_mps, double heading_rad) {
  return [=](double) {
    Kinematics k;
    k.v_n = Vector3d(horizontal_speed_mps * std::cos(heading_rad), horizontal_speed_mps * std::sin(heading_rad),
                     -climb_rate_mps);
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
