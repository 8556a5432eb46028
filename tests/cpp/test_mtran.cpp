// SPDX-License-Identifier: MIT
// The M-TRAN III model: mass and size, joint limits under load, the cubic lattice, connection
// inference, legacy import.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>

#include "module_spec.h"
#include "ussr/error.h"
#include "ussr/description.h"
#include "ussr/lattice.h"
#include "ussr/world.h"

using namespace ussr;

namespace {
constexpr double kDeg = M_PI / 180.0;

Model robot(const std::string& modules, const std::string& world = "", const std::string& robot_attrs = "") {
  return parse_description("<ussr><world " + world + "/><robot " + robot_attrs + ">" + modules + "</robot></ussr>");
}

std::string mtran(const std::string& cell, const std::string& orientation, const std::string& extra = "") {
  return "<module type=\"MTRAN\" cell=\"" + cell + "\" orientation=\"" + orientation + "\" " + extra + "/>";
}

// run for t seconds and return the extreme angles of joint j of module m [deg]
std::pair<double, double> run_range(World& w, int m, int j, double t) {
  double lo = 1e9, hi = -1e9;
  for (int i = 0; i < static_cast<int>(t / w.dt()); ++i) {
    w.step();
    double a = w.joint_angle(m, j) / kDeg;
    lo = std::min(lo, a), hi = std::max(hi, a);
  }
  return {lo, hi};
}
}  // namespace

TEST_CASE("an M-TRAN module weighs 0.42 kg and fills 65 x 65 x 130 mm") {
  ModuleSpec s = build_module_spec(parse_module_type("MTRAN"));
  REQUIRE(s.parts.size() == 3);
  REQUIRE(s.joints.size() == 2);
  REQUIRE(s.connectors.size() == 6);
  double mass = 0;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const auto& p : s.parts) {
    mass += p.mass;
    for (const auto& v : p.shape.points) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    // inertia about the centre of mass is symmetric positive definite
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(p.inertia);
    CHECK(eig.eigenvalues().minCoeff() > 0);
  }
  CHECK(mass == doctest::Approx(0.42));
  Eigen::Vector3d size = hi - lo;
  CHECK(size.x() == doctest::Approx(0.130));
  CHECK(size.y() == doctest::Approx(0.065));
  CHECK(size.z() == doctest::Approx(0.065));
  // a block's centre of mass sits on the half-cube side of its axis
  CHECK(s.parts[1].com.x() < -0.0325);
  CHECK(s.parts[2].com.x() > 0.0325);
  // connectors 0-2 male on the north block, 3-5 female on the south block, on the faces
  for (int c = 0; c < 6; ++c) {
    CHECK(s.connectors[c].male == (c < 3));
    CHECK(s.connectors[c].part == (c < 3 ? 1 : 2));
  }
  CHECK(s.connectors[0].pos.x() == doctest::Approx(-0.065));
  CHECK(s.connectors[3].pos.x() == doctest::Approx(0.065));
  CHECK(s.connectors[2].pos.y() == doctest::Approx(0.0325));
  CHECK_THROWS_AS(parse_module_type("MTRAN fast"), std::invalid_argument);

  World w(robot(mtran("0 0 0", "+x+y")));
  CHECK(w.total_mass() == doctest::Approx(0.42));
  CHECK(w.module_kind(0) == ModuleKind::mtran);
  CHECK(w.num_parts(0) == 3);
  CHECK(w.num_joints(0) == 2);
  CHECK(w.num_connectors(0) == 6);
  // lying flat on the ground: the link centre half a block (plus 1 mm) up, and it stays there
  CHECK(w.module_pose(0).pos.z() == doctest::Approx(0.0335));
  w.step(400);
  CHECK(w.module_pose(0).pos.z() == doctest::Approx(0.0325).epsilon(0.03));
  CHECK(std::abs(w.joint_angle(0, 0)) < 0.2 * kDeg);
  CHECK(std::abs(w.joint_angle(0, 1)) < 0.2 * kDeg);
}

TEST_CASE("M-TRAN joints: a positive angle lifts the block's end face, and the range is +-90 degrees") {
  World w(robot(mtran("0 0 0", "+x+y", "joint_deg=\"30 -45\""), "gravity=\"0\""));
  CHECK(w.joint_angle(0, 0) == doctest::Approx(30 * kDeg));
  CHECK(w.joint_angle(0, 1) == doctest::Approx(-45 * kDeg));
  // end faces: north (connector 0) up by 30 degrees, south (connector 3) down by 45
  CHECK(w.connector_normal(0, 0).z() == doctest::Approx(std::sin(30 * kDeg)));
  CHECK(w.connector_normal(0, 3).z() == doctest::Approx(-std::sin(45 * kDeg)));
  w.rotate_to(0, 90 * kDeg, Direction::shortest, 0);
  w.rotate_to(0, 90 * kDeg, Direction::shortest, 1);
  w.step(static_cast<int>(2.0 / w.dt()));
  // a U: both end faces point the same way, along the link's +z
  CHECK(w.joint_angle(0, 0) / kDeg == doctest::Approx(90).epsilon(0.003));
  CHECK(w.joint_angle(0, 1) / kDeg == doctest::Approx(90).epsilon(0.003));
  Eigen::Vector3d up = w.part_pose(0, 0).rot * Eigen::Vector3d::UnitZ();
  CHECK(w.connector_normal(0, 0).dot(up) == doctest::Approx(1).epsilon(0.001));
  CHECK(w.connector_normal(0, 3).dot(up) == doctest::Approx(1).epsilon(0.001));
  CHECK_FALSE(w.is_rotating(0, 0));
  // a 90 degree sweep at 90 deg/s takes about 1 s plus the slow-down
  w.rotate_to(0, 0.0, Direction::shortest, 0);
  double t0 = w.time();
  w.step(1);
  while (w.is_rotating(0, 0) && w.time() - t0 < 5) w.step(1);
  MESSAGE("90 degree step of an M-TRAN joint: " << w.time() - t0 << " s");
  CHECK(w.time() - t0 == doctest::Approx(1.1).epsilon(0.15));
  CHECK_THROWS_AS(robot(mtran("0 0 0", "+x+y", "joint_deg=\"100\"")), DescriptionError);
  CHECK_THROWS_AS(robot(mtran("0 0 0", "+x+y", "joint_deg=\"0 0 0\"")), DescriptionError);
  CHECK_THROWS_AS(robot("<module cell=\"0 0 0\" joint_deg=\"0 10\"/>"), DescriptionError);
}

TEST_CASE("M-TRAN joints never pass +-90 degrees at full torque (8 N m), under load") {
  // a module standing on end in the air, pinned by one block, with two more on top of it: turning
  // the free joint by +-90 degrees tips that chain out horizontally (about 1.4 N m on the joint)
  for (int j = 0; j < 2; ++j) {
    CAPTURE(j);
    const std::string o = j == 0 ? "-z+y" : "+z+y", pin = j == 0 ? "south" : "north";
    const std::string top = j == 0 ? "2" : "2", top2 = j == 0 ? "4" : "4";
    World w(robot(mtran("0 0 0", o, "pin=\"" + pin + "\"") + mtran("0 0 " + top, o) + mtran("0 0 " + top2, o), "",
                  "offset=\"0 0 1\" rest=\"none\""));
    REQUIRE(w.connections().size() == 2);
    // a target beyond the limit is clamped to it
    w.rotate_to(0, 170 * kDeg, Direction::shortest, j);
    auto r = run_range(w, 0, j, 3.0);
    MESSAGE("joint " << j << ", target 170: angles in [" << r.first << ", " << r.second << "] deg, final "
                     << w.joint_angle(0, j) / kDeg);
    CHECK(r.second <= 90.3);
    CHECK(w.joint_angle(0, j) / kDeg == doctest::Approx(90).epsilon(0.003));
    CHECK_FALSE(w.is_rotating(0, j));
    // continuous rotation runs to the other stop and rests there
    w.rotate_continuous(0, -1.0, j);
    r = run_range(w, 0, j, 4.0);
    MESSAGE("joint " << j << ", continuous -1: angles in [" << r.first << ", " << r.second << "] deg, final "
                     << w.joint_angle(0, j) / kDeg);
    CHECK(r.first >= -90.3);
    CHECK(w.joint_angle(0, j) / kDeg == doctest::Approx(-90).epsilon(0.003));
    CHECK_FALSE(w.is_rotating(0, j));
    w.rotate_continuous(0, 1.0, j);
    r = run_range(w, 0, j, 4.0);
    MESSAGE("joint " << j << ", continuous +1: angles in [" << r.first << ", " << r.second << "] deg");
    CHECK(r.second <= 90.3);
    // the other joint held still meanwhile
    CHECK(std::abs(w.joint_angle(0, 1 - j)) < 1.0 * kDeg);
  }
}

TEST_CASE("the M-TRAN lattice: cells hold blocks, orientations name the module and axis directions") {
  CHECK(mtran_orientation_names().size() == 24);
  Eigen::Quaterniond q = mtran_orientation("-z+x");
  CHECK((q * Eigen::Vector3d::UnitX() - Eigen::Vector3d(0, 0, -1)).norm() < 1e-12);
  CHECK((q * Eigen::Vector3d::UnitY() - Eigen::Vector3d(1, 0, 0)).norm() < 1e-12);
  CHECK(mtran_orientation("+x+y").angularDistance(Eigen::Quaterniond::Identity()) < 1e-12);
  // USSR's names: ORI2 is ours +x+y (lying flat, joint axes horizontal)
  CHECK(mtran_orientation("ORI2").angularDistance(mtran_orientation("+x+y")) < 1e-12);
  CHECK_THROWS_AS(mtran_orientation("+x+x"), std::invalid_argument);
  CHECK_THROWS_AS(mtran_orientation("EW"), std::invalid_argument);
  CHECK((mtran_cell_position({1, 2, 3}, "+y-x") - Eigen::Vector3d(1, 2.5, 3) * kMtranCell).norm() < 1e-12);
  CHECK_THROWS_AS(robot(mtran("0 0 0", "NS")), DescriptionError);
  CHECK_THROWS_AS(robot(mtran("0 0 0", "+x+y") + mtran("1 0 0", "+y+x")), DescriptionError);  // share cell 1 0 0
}

TEST_CASE("M-TRAN connections are inferred where male and female faces touch") {
  // end to end along x: the south end (female) meets the next module's north end (male)
  World chain(robot(mtran("0 0 0", "+x+y") + mtran("2 0 0", "+x+y") + mtran("4 0 0", "+x+y")));
  CHECK(chain.connections().size() == 2);
  CHECK((chain.connector_position(0, 3) - chain.connector_position(1, 0)).norm() < 1e-9);
  CHECK(chain.is_connected(1, 0));
  CHECK(chain.is_connected(0, 3));
  // side by side with the same orientation: male faces meet male faces, nothing latches
  World same(robot(mtran("0 0 0", "+x+y") + mtran("0 1 0", "+x+y")));
  CHECK(same.connections().empty());
  // side by side, the second turned round: its female block lies beside the first's male block
  World turned(robot(mtran("0 0 0", "+x+y") + mtran("1 1 0", "-x-y")));
  REQUIRE(turned.connections().size() == 2);
  Connection c = turned.connections()[0];
  CHECK(turned.is_male(c.module_a, c.connector_a));
  CHECK_FALSE(turned.is_male(c.module_b, c.connector_b));
  // a T: a standing module on the end of a lying one's male block ... is male to male; on the
  // female block's side face it latches
  World tee(robot(mtran("0 0 0", "+x+y") + mtran("1 -1 0", "-y+x")));
  CHECK(tee.connections().size() == 1);
  // runs: a connected chain stays together on the ground for a second
  chain.step(200);
  CHECK((chain.module_pose(0).pos - chain.module_pose(2).pos).norm() == doctest::Approx(0.26).epsilon(0.005));
  // connect and disconnect work as for ATRON: male initiates, 3 s and 2 s
  World pair(robot(mtran("0 0 0", "+x+y") + mtran("2 0 0", "+x+y"), "", "infer_connections=\"false\""));
  CHECK(pair.connections().empty());
  CHECK_FALSE(pair.connect(0, 3));  // female
  REQUIRE(pair.connect(1, 0));
  pair.step(static_cast<int>(3.1 / pair.dt()));
  CHECK(pair.is_connected(1, 0));
  REQUIRE(pair.disconnect(1, 0));
  pair.step(static_cast<int>(2.1 / pair.dt()));
  CHECK_FALSE(pair.is_connected(1, 0));
}

TEST_CASE("legacy USSR M-TRAN robots load onto our lattice and connect") {
  Model m = load_description(std::string(USSR_TEST_DATA) + "/legacy_mtran.xml");
  REQUIRE(m.modules.size() == 3);
  // USSR's 0.14 m spacing of 140 mm modules becomes 0.13 m for our 130 mm ones; its y = -0.43 layer
  // lands on the ground; ORI2 becomes lying along +x with the joint axes along +y
  for (int i = 0; i < 3; ++i) {
    CHECK(m.modules[i].pose.pos.x() == doctest::Approx(0.13 * i));
    CHECK(m.modules[i].pose.pos.y() == doctest::Approx(0.0));
    CHECK(m.modules[i].pose.pos.z() == doctest::Approx(0.0335));
    CHECK(m.modules[i].pose.rot.angularDistance(mtran_orientation("+x+y")) < 1e-6);
  }
  World w(m);
  CHECK(w.connections().size() == 2);
  w.step(200);
  CHECK(w.module_pose(1).pos.z() == doctest::Approx(0.0325).epsilon(0.03));
}

TEST_CASE("a held M-TRAN joint is rigid: its parts are one body until the joint moves") {
  World w(robot(mtran("0 0 0", "+x+y") + mtran("2 0 0", "+x+y")));
  CHECK(w.stats().bodies == 1);  // two latched modules, all four joints holding
  w.rotate_to(1, 45 * kDeg, Direction::shortest, 1);
  w.step(1);
  CHECK(w.stats().bodies == 2);  // module 1's south block moves on its own hinge
  CHECK(w.is_rotating(1, 1));
  w.step(static_cast<int>(1.5 / w.dt()));
  CHECK_FALSE(w.is_rotating(1, 1));
  CHECK(w.stats().bodies == 1);
  CHECK(w.joint_angle(1, 1) / kDeg == doctest::Approx(45).epsilon(0.005));
  // a command to where the joint already is does not rebuild anything
  int before = w.stats().reclusters;
  w.rotate_to(1, w.joint_angle(1, 1), Direction::shortest, 1);
  w.step(2);
  CHECK(w.stats().reclusters == before);
  CHECK(w.stats().bodies == 1);
  // a limp module's joints are free
  w.power_off(0);
  w.step(1);
  CHECK(w.stats().bodies == 3);
}
