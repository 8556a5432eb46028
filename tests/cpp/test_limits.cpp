// SPDX-License-Identifier: MIT
// Joint limits: the limited ATRON (+-90 degrees around its initial angle) and the M-TRAN joints.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "ussr/description.h"
#include "ussr/world.h"

using namespace ussr;

namespace {
constexpr double kDeg = M_PI / 180.0;

Model robot(const std::string& modules, const std::string& world = "", const std::string& robot_attrs = "") {
  return parse_description("<ussr><world " + world + "/><robot " + robot_attrs + ">" + modules + "</robot></ussr>");
}

// a root ATRON of this type pinned by its north half, axis along x, carrying a chain of two modules
// that rises at 45 degrees from its south half; at joint angles of +-90 the chain sticks out
// horizontally (about 2 N m of gravity torque on the root joint)
Model lift_rig(const std::string& type, double home_deg = 0) {
  return robot("<module name=\"root\" type=\"" + type + "\" cell=\"0 0 0\" pin=\"north\" joint_deg=\"" +
                   std::to_string(home_deg) + "\"/><module cell=\"1 0 1\"/><module cell=\"2 0 2\"/>",
               "", "offset=\"0 0 1\" rest=\"none\"");
}

// offset of module m's joint angle from its home angle [deg]
double offset_deg(const World& w, int m, double home_deg) {
  return std::remainder(w.joint_angle(m) - home_deg * kDeg, 2 * M_PI) / kDeg;
}

// run for t seconds and return the extreme offsets from home [deg]
std::pair<double, double> run_range(World& w, int m, double t, double home_deg = 0) {
  double lo = 1e9, hi = -1e9;
  for (int i = 0; i < static_cast<int>(t / w.dt()); ++i) {
    w.step();
    double o = offset_deg(w, m, home_deg);
    lo = std::min(lo, o), hi = std::max(hi, o);
  }
  return {lo, hi};
}
}  // namespace

TEST_CASE("a limited ATRON at full torque (3 N m, and 500 N m) stays within +-90 degrees under load") {
  for (const char* type : {"ATRON limited", "ATRON plain limited"}) {
    CAPTURE(type);
    // the solver lets a 500 N m motor lean on a stop a little more than a 3 N m one
    const double bound = std::string(type) == "ATRON limited" ? 90.6 : 91.5;
    World w(lift_rig(type));
    REQUIRE(w.connections().size() == 2);
    // a target beyond the limit is clamped to it
    w.rotate_to(0, 170 * kDeg);
    auto r = run_range(w, 0, 3.0);
    MESSAGE(std::string(type) << ": target 170: offsets in [" << r.first << ", " << r.second << "] deg, final "
                              << offset_deg(w, 0, 0));
    CHECK(r.second <= bound);
    CHECK(offset_deg(w, 0, 0) == doctest::Approx(90).epsilon(0.005));
    CHECK_FALSE(w.is_rotating(0));
    // continuous rotation the other way stops at the other end, and stops counting as rotating
    w.rotate_continuous(0, -1.0);
    r = run_range(w, 0, 10.0);
    MESSAGE(std::string(type) << ": continuous -1: offsets in [" << r.first << ", " << r.second << "] deg, final "
                              << offset_deg(w, 0, 0));
    CHECK(r.first >= -bound);
    CHECK(offset_deg(w, 0, 0) == doctest::Approx(-90).epsilon(0.005));
    CHECK_FALSE(w.is_rotating(0));
    w.rotate_continuous(0, 1.0);
    w.step(2);
    CHECK(w.is_rotating(0));
    r = run_range(w, 0, 10.0);
    MESSAGE(std::string(type) << ": continuous +1: offsets in [" << r.first << ", " << r.second << "] deg");
    CHECK(r.second <= bound);
  }
}

TEST_CASE("the stop of a limited ATRON holds a load its motor cannot (gentle, 1 N m against 2 N m)") {
  for (const char* type : {"ATRON gentle limited", "ATRON gentle"}) {
    World w(lift_rig(type));
    w.rotate_continuous(0, 1.0);
    auto r = run_range(w, 0, 8.0);
    MESSAGE(std::string(type) << ": offsets in [" << r.first << ", " << r.second << "] deg");
    if (std::string(type).find("limited") != std::string::npos) {
      // a load the motor cannot hold leans on the stop (the falling chain meets it at speed: 91.3 degrees
      // at a 10 ms step, 90.7 at 5 ms)
      CHECK(r.second <= 91.5);
      CHECK(r.second >= 89.0);
    } else {
      CHECK(r.second > 120.0);  // unlimited: the chain falls past the horizontal
    }
  }
}

TEST_CASE("a limited ATRON's range follows its initial angle: joint_deg 90 gives [0, 180]") {
  World w(robot("<module type=\"ATRON limited\" cell=\"0 0 0\" joint_deg=\"90\"/>", "gravity=\"0\""));
  CHECK(w.joint_angle(0) == doctest::Approx(M_PI / 2));
  const auto range = w.joint_range(0);
  REQUIRE(range.has_value());
  CHECK(range->first == doctest::Approx(0.0));
  CHECK(range->second == doctest::Approx(M_PI));
  w.rotate_to(0, -45 * kDeg);  // below the range: clamped to 0
  w.step(static_cast<int>(3.0 / w.dt()));
  CHECK(std::abs(w.joint_angle(0)) < 0.5 * kDeg);
  w.rotate_to(0, 200 * kDeg);  // 110 degrees above home: clamped to 180
  w.step(static_cast<int>(4.0 / w.dt()));
  CHECK(std::abs(std::remainder(w.joint_angle(0) - M_PI, 2 * M_PI)) < 0.5 * kDeg);
  // continuous rotation down to 0, through the whole range
  w.rotate_continuous(0, -1.0);
  auto r = run_range(w, 0, 5.0, 90);
  MESSAGE("continuous -1 from 180: offsets in [" << r.first << ", " << r.second << "] deg");
  CHECK(r.first >= -90.1);
  CHECK(std::abs(w.joint_angle(0)) < 0.5 * kDeg);
}

TEST_CASE("joint_range: none for a plain ATRON, +-90 degrees about straight for an M-TRAN joint") {
  World w(
      robot("<module cell=\"0 0 0\"/><module type=\"ATRON limited\" cell=\"2 0 0\" joint_deg=\"-30\"/>"
            "<module type=\"MTRAN\" position=\"0 1 0\" joint_deg=\"20 -10\"/>",
            "gravity=\"0\""));
  CHECK_FALSE(w.joint_range(0).has_value());
  REQUIRE(w.joint_range(1).has_value());
  CHECK(w.joint_range(1)->first == doctest::Approx(-120 * kDeg));
  CHECK(w.joint_range(1)->second == doctest::Approx(60 * kDeg));
  for (int j = 0; j < 2; ++j) {
    REQUIRE(w.joint_range(2, j).has_value());
    CHECK(w.joint_range(2, j)->first == doctest::Approx(-90 * kDeg));
    CHECK(w.joint_range(2, j)->second == doctest::Approx(90 * kDeg));
  }
  CHECK_THROWS(w.joint_range(0, 1));
}
