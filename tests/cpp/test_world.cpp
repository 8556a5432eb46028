// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "ussr/description.h"
#include "ussr/diagnostics.h"
#include "ussr/error.h"
#include "ussr/world.h"

using namespace ussr;

namespace {
Model robot(const std::string& modules, const std::string& world = "", const std::string& robot_attrs = "") {
  return parse_description("<ussr><world " + world + "/><robot " + robot_attrs + ">" + modules + "</robot></ussr>");
}
// step until the joint stops or a time limit passes; returns the time taken
double settle(World& w, int m, double limit) {
  double t0 = w.time();
  while (w.is_rotating(m) && w.time() - t0 < limit) w.step(1);
  return w.time() - t0;
}
}  // namespace

TEST_CASE("a free module turns 360 degrees in four 90 degree steps in 6.0 +- 0.5 s") {
  World w(robot("<module cell=\"0 0 0\"/>", "gravity=\"0\""));
  double total = 0;
  for (int k = 1; k <= 4; ++k) {
    w.rotate_to(0, k * M_PI / 2);
    total += settle(w, 0, 5.0);
    CHECK(std::abs(std::remainder(w.joint_angle(0) - k * M_PI / 2, 2 * M_PI)) < 0.01);
  }
  CHECK(total == doctest::Approx(6.0).epsilon(0.5 / 6.0));
}

TEST_CASE("continuous rotation runs at the speed cap and positive speed increases the angle") {
  World w(robot("<module cell=\"0 0 0\"/>", "gravity=\"0\""));
  w.rotate_continuous(0, 0.5);
  w.step(100);
  double a0 = w.joint_angle(0);
  w.step(10);
  CHECK(w.joint_angle(0) > a0);
  CHECK(w.joint_speed(0) == doctest::Approx(0.5 * 2 * M_PI / 6).epsilon(0.01));
  CHECK_THROWS_AS(w.rotate_continuous(0, 1.5), std::invalid_argument);
  CHECK_THROWS_AS(w.joint_angle(1), std::out_of_range);
}

TEST_CASE("ODE errors become PhysicsError, never exit()") { CHECK_THROWS_AS(ode_error_self_test(), PhysicsError); }

TEST_CASE("two worlds built one after the other step to bit-identical states") {
  const std::string mods =
      "<module cell=\"0 0 0\" behaviour=\"spin 1\"/><module cell=\"1 1 0\" behaviour=\"spin -1\"/>";
  World a(robot(mods), 7);
  a.step(500);
  std::uint64_t ha = a.state_hash();
  World b(robot(mods), 7);
  b.step(500);
  CHECK(b.state_hash() == ha);
  a.reset(7);
  a.step(500);
  CHECK(a.state_hash() == ha);
}

TEST_CASE("connect: only male initiates, takes 3 s, merges bodies; disconnect takes 2 s") {
  World w(robot("<module name=\"a\" cell=\"0 0 0\"/><module name=\"b\" cell=\"1 1 0\"/>", "",
                "infer_connections=\"false\""));
  CHECK(w.connections().empty());
  CHECK(w.stats().bodies == 4);
  CHECK_FALSE(w.connect(0, 7));  // female
  CHECK_FALSE(w.connect(1, 0));  // male, but nobody in reach
  REQUIRE(w.connect(1, 4));
  w.step(static_cast<int>(2.9 / w.dt()));
  CHECK(w.connector_state(1, 4) == ConnectorState::connecting);
  w.step(static_cast<int>(0.2 / w.dt()));
  CHECK(w.is_connected(1, 4));
  CHECK(w.is_connected(0, 7));
  CHECK(w.stats().bodies == 3);
  CHECK_FALSE(w.disconnect(0, 7));  // female cannot release
  REQUIRE(w.disconnect(1, 4));
  w.step(static_cast<int>(1.9 / w.dt()));
  CHECK(w.is_connected(1, 4));
  w.step(static_cast<int>(0.2 / w.dt()));
  CHECK_FALSE(w.is_connected(1, 4));
  CHECK(w.stats().bodies == 4);
}

TEST_CASE("fixed-joint and merged rigid connections both hold a chain together") {
  const std::string mods = "<module cell=\"0 0 0\"/><module cell=\"1 1 0\"/><module cell=\"2 2 0\"/>";
  for (const char* mode : {"merge", "fixed_joint"}) {
    World w(robot(mods, std::string("rigid=\"") + mode + "\""));
    CHECK(w.connections().size() == 2);
    w.step(400);
    double d = (w.module_pose(0).pos - w.module_pose(2).pos).norm();
    CHECK(d == doctest::Approx(2 * 0.08 * std::sqrt(2.0)).epsilon(0.01));
  }
}

TEST_CASE("push: a force on a module for a duration gives it F t / m of momentum, then stops") {
  World w(robot("<module cell=\"0 0 0\"/>", "gravity=\"0\""));
  const double mass = w.total_mass(), force = 2.0, duration = 0.2;
  w.push(0, Eigen::Vector3d(force, 0, 0), duration);
  CHECK(w.pushes_pending() == 20);  // 0.2 s of 10 ms steps
  w.step(20);
  CHECK(w.pushes_pending() == 0);
  const Eigen::Vector3d v = w.module_velocity(0);
  CHECK(v.x() == doctest::Approx(force * duration / mass).epsilon(0.05));
  CHECK(std::abs(v.y()) < 1e-3 * v.x());
  CHECK(std::abs(v.z()) < 1e-3 * v.x());
  w.step(20);  // no force any more: the speed stays (up to damping)
  CHECK(w.module_velocity(0).x() == doctest::Approx(v.x()).epsilon(0.05));
  CHECK_THROWS_AS(w.push(1, Eigen::Vector3d(1, 0, 0), 0.1), std::out_of_range);
  CHECK_THROWS_AS(w.push(0, Eigen::Vector3d(1, 0, 0), 0), std::invalid_argument);
  CHECK_THROWS_AS(w.push(0, Eigen::Vector3d(NAN, 0, 0), 0.1), std::invalid_argument);
  w.push(0, Eigen::Vector3d(1, 0, 0), 0.001);  // shorter than a step: one step
  CHECK(w.pushes_pending() == 1);
  w.reset(0);
  CHECK(w.pushes_pending() == 0);
}
