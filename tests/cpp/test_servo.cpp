// SPDX-License-Identifier: MIT
// The joint motor as a pure function (servo.h): no ODE, no world.
#include <doctest/doctest.h>

#include <cmath>

#include "servo.h"

using namespace ussr;

namespace {

JointSpec atron_like() {
  JointSpec js;
  js.servo.max_speed = 2 * M_PI / 6, js.servo.max_torque = 3, js.servo.brake_tolerance = 0.05;
  js.servo.kp = 150, js.servo.hold_threshold = 0.001, js.servo.hold_gain = 0;
  js.brake_torque = 15;
  return js;
}

JointRt move_to(double target, Direction dir = Direction::shortest) {
  JointRt jr;
  jr.mode = JointMode::position, jr.target = target, jr.dir = dir, jr.active = true;
  return jr;
}

}  // namespace

TEST_CASE("a position move runs at full speed far from the target and slows down near it") {
  JointSpec js = atron_like();
  JointRt jr = move_to(M_PI / 2);
  ServoCommand far = servo_command(js, jr, 0.0, 0.0);
  CHECK(far.speed == doctest::Approx(js.servo.max_speed));
  CHECK(far.torque == 3);
  CHECK_FALSE(far.brake);
  // 0.002 turn to go: kp * 0.002 = 0.3 of full speed
  ServoCommand near = servo_command(js, jr, M_PI / 2 - 2 * M_PI * 0.002, js.servo.max_speed * 0.3);
  CHECK(near.speed == doctest::Approx(0.3 * js.servo.max_speed));
  CHECK(jr.active);
}

TEST_CASE("a move that arrives holds with a zero-speed motor at full torque") {
  JointSpec js = atron_like();
  JointRt jr = move_to(1.0);
  ServoCommand c = servo_command(js, jr, 1.0 + 2 * M_PI * 0.0005, 0.2);
  CHECK_FALSE(jr.active);
  CHECK(c.speed == 0);
  CHECK(c.torque == 3);
  // a holding servo gain pushes back to the held angle, capped at the top speed
  js.servo.hold_gain = 20;
  c = servo_command(js, jr, 1.0 + 0.01, 0.0);
  CHECK(c.speed == doctest::Approx(-0.2));
  c = servo_command(js, jr, 1.0 - 0.5, 0.0);
  CHECK(c.speed == doctest::Approx(js.servo.max_speed));
}

TEST_CASE("the braking rule: overspeed beyond the tolerance, or the wrong way, brakes to zero") {
  JointSpec js = atron_like();
  JointRt jr = move_to(M_PI);
  const double cap = js.servo.max_speed, tol = 0.05 * cap;
  CHECK_FALSE(servo_command(js, jr, 0.0, cap + 0.5 * tol).brake);  // within the tolerance: drives on
  ServoCommand b = servo_command(js, jr, 0.0, cap + 1.5 * tol);    // gravity drives it faster
  CHECK(b.brake);
  CHECK(b.speed == 0);
  CHECK(b.torque == 15);
  CHECK(servo_command(js, jr, 0.0, -0.5 * cap).brake);  // the wrong way
}

TEST_CASE("a forced direction goes the long way round until 36 degrees from the target") {
  JointSpec js = atron_like();
  JointRt jr = move_to(-M_PI / 2, Direction::positive);
  CHECK(servo_command(js, jr, 0.0, 0.0).speed > 0);  // 270 degrees the positive way
  jr = move_to(-0.1, Direction::positive);
  CHECK(servo_command(js, jr, 0.0, 0.0).speed < 0);  // within 36 degrees: the shortest way
}

TEST_CASE("velocity mode on a limited joint slows down towards the end of its range and rests there") {
  JointSpec js = atron_like();
  js.limited = true, js.lo = -M_PI / 2, js.hi = M_PI / 2;
  JointRt jr;
  jr.mode = JointMode::velocity, jr.speed = 1.0, jr.active = true;
  CHECK(servo_command(js, jr, 0.0, 0.0).speed == doctest::Approx(js.servo.max_speed));
  CHECK(jr.active);
  const double slow = servo_command(js, jr, M_PI / 2 - 0.01, 0.0).speed;
  CHECK(slow > 0);
  CHECK(slow < js.servo.max_speed);
  servo_command(js, jr, M_PI / 2 - 1e-4, 0.0);
  CHECK_FALSE(jr.active);  // resting at the end
  // a limited position move goes the way that avoids the stops: from 80 to -80 degrees through 0
  JointRt to = move_to(-80 * M_PI / 180);
  CHECK(servo_command(js, to, 80 * M_PI / 180, 0.0).speed < 0);
}

TEST_CASE("a powered-off joint gets no torque") {
  JointSpec js = atron_like();
  JointRt jr;
  jr.mode = JointMode::off;
  ServoCommand c = servo_command(js, jr, 0.3, 1.0);
  CHECK(c.torque == 0);
  CHECK_FALSE(c.brake);
}
