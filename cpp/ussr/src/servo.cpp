// SPDX-License-Identifier: MIT
// A module joint's motor: USSR's speed-capped, torque-limited velocity motor with its braking rule
// (docs/decisions.md, "ATRON" and "M-TRAN III").
#include "servo.h"

#include <algorithm>
#include <cmath>

namespace ussr {

double wrap_pi(double a) {
  a = std::fmod(a, 2 * M_PI);
  if (a <= -M_PI) a += 2 * M_PI;
  if (a > M_PI) a -= 2 * M_PI;
  return a;
}

double range_centre(const JointSpec& js) { return 0.5 * (js.lo + js.hi); }
double range_half(const JointSpec& js) { return 0.5 * (js.hi - js.lo); }
double range_offset(const JointSpec& js, double a) { return wrap_pi(a - range_centre(js)); }

namespace {

// the speed of a position move with `err` [rad] to go: full speed, proportional near the target
double approach(const JointServoParams& s, double err) {
  return std::clamp(s.kp * err / (2 * M_PI), -1.0, 1.0) * s.max_speed;
}

}  // namespace

ServoCommand servo_command(const JointSpec& js, JointRt& jr, double angle, double speed) {
  const JointServoParams& s = js.servo;
  if (jr.mode == JointMode::off) return ServoCommand{0, 0, false};
  const double reached = 2 * M_PI * s.hold_threshold;  // [rad]
  double desired = 0;
  bool hold = true;
  if (jr.mode == JointMode::velocity) {
    desired = jr.speed * s.max_speed, hold = false;
    if (js.limited) {
      // towards an end of the range it slows down like a position move to that end, and rests there
      const double room = (desired > 0 ? range_half(js) : -range_half(js)) - range_offset(js, angle);
      const double a = approach(s, room);
      desired = desired > 0 ? std::min(desired, a) : std::max(desired, a);
      jr.active = std::abs(room) >= reached && desired != 0;
    }
  } else if (jr.mode == JointMode::position && jr.active) {
    double err = wrap_pi(jr.target - angle);
    if (js.limited) {
      err = range_offset(js, jr.target) - range_offset(js, angle);  // the only way that avoids the stops
    } else {
      // a forced direction applies until the joint is within 36 degrees of the target
      if (jr.dir == Direction::positive && err < -0.2 * M_PI) err += 2 * M_PI;
      if (jr.dir == Direction::negative && err > 0.2 * M_PI) err -= 2 * M_PI;
    }
    if (std::abs(err) < reached)
      jr.active = false;  // arrived: held from now on
    else
      desired = approach(s, err), hold = false;
  }
  if (hold) {
    // holding: a velocity motor at zero speed (USSR), plus an optional servo back to the held angle
    const double err = js.limited ? range_offset(js, jr.target) - range_offset(js, angle) : wrap_pi(jr.target - angle);
    return ServoCommand{std::clamp(s.hold_gain * err, -s.max_speed, s.max_speed), s.max_torque, false};
  }
  // braking rule (USSR): running faster than wanted, or the wrong way, brakes to zero speed
  const double tol = s.brake_tolerance * s.max_speed;
  if (std::abs(speed) > std::abs(desired) + tol || speed * desired < -tol * tol)
    return ServoCommand{0, js.brake_torque, true};
  return ServoCommand{desired, s.max_torque, false};
}

}  // namespace ussr
