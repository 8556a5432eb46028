// SPDX-License-Identifier: MIT
// Frames kept for recordings, and the geometry a viewer draws.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "ussr/description.h"
#include "ussr/world.h"

using namespace ussr;

namespace {
// on a 5 ms step grid: 8 steps a frame are 0.04 s
Model pair_of_atrons() {
  return parse_description(
      "<ussr><world gravity=\"0\" dt=\"0.005\"/><robot infer_connections=\"false\">"
      "<module name=\"a\" cell=\"0 0 0\" behaviour=\"spin 1\"/><module name=\"b\" cell=\"1 1 0\"/></robot></ussr>");
}
}  // namespace

TEST_CASE("keep_frames copies the state now and every interval steps, exactly as the state views show it") {
  World w(pair_of_atrons());
  w.keep_frames(8);
  w.step(3);
  w.step(77);  // frames do not depend on how step() is called
  Frames f = w.take_frames();
  REQUIRE(f.time.size() == 11);  // t = 0, 0.04, ..., 0.40
  for (size_t k = 0; k < f.time.size(); ++k) CHECK(f.time[k] == doctest::Approx(0.04 * static_cast<double>(k)));
  const int parts = w.num_parts_total(), joints = w.num_joints_total();
  REQUIRE(f.part_pos.size() == 11u * parts * 3);
  REQUIRE(f.part_quat.size() == 11u * parts * 4);
  REQUIRE(f.joint_angle.size() == 11u * joints);
  // the last frame is the state now
  for (int i = 0; i < parts * 3; ++i)
    CHECK(f.part_pos[10 * parts * 3 + i] == doctest::Approx(w.part_positions()[i]).epsilon(1e-6));
  for (int i = 0; i < parts * 4; ++i)
    CHECK(f.part_quat[10 * parts * 4 + i] == doctest::Approx(w.part_quaternions()[i]).epsilon(1e-6));
  CHECK(f.joint_angle[10 * joints] == doctest::Approx(w.joint_angle(0)).epsilon(1e-6));
  CHECK(f.joint_angle[10 * joints] != doctest::Approx(f.joint_angle[0]));  // module a spins
  CHECK(w.take_frames().time.empty());                                     // taken frames are forgotten
  w.keep_frames(0);
  w.step(16);
  CHECK(w.take_frames().time.empty());
  w.keep_frames(8);
  w.reset(1);  // reset stops keeping frames
  w.step(16);
  CHECK(w.take_frames().time.empty());
  CHECK_THROWS_AS(w.keep_frames(-1), std::invalid_argument);
}

TEST_CASE("frames report latches that close and open, at the first frame after") {
  World w(pair_of_atrons());
  w.keep_frames(8);
  REQUIRE(w.connect(1, 4));
  w.step(static_cast<int>(3.2 / w.dt()));
  REQUIRE(w.is_connected(1, 4));
  REQUIRE(w.disconnect(1, 4));
  w.step(static_cast<int>(2.2 / w.dt()));
  Frames f = w.take_frames();
  REQUIRE(f.connection_changes.size() == 2);
  const ConnectionChange &on = f.connection_changes[0], &off = f.connection_changes[1];
  CHECK(on.connected);
  CHECK_FALSE(off.connected);
  CHECK(on.connection.module_a == 1);
  CHECK(on.connection.connector_a == 4);
  CHECK(on.connection.module_b == 0);
  CHECK(on.connection.connector_b == 7);
  CHECK(on.time == doctest::Approx(3.0).epsilon(0.02));   // 3 s of alignment, seen within a frame
  CHECK(off.time == doctest::Approx(5.2).epsilon(0.01));  // released 2 s after the disconnect at 3.2 s
}

TEST_CASE("part shapes and connector geometry are those the physics uses") {
  World w(pair_of_atrons());
  PartShape north = w.part_shape(0, 0), south = w.part_shape(0, 1);
  CHECK(north.name == "north");
  CHECK(south.name == "south");
  REQUIRE_FALSE(north.points.empty());
  for (const auto& p : north.points) CHECK(p.z() <= 1e-12);  // the north dome is on local -z
  for (const auto& p : south.points) CHECK(p.z() >= -1e-12);
  for (const auto& f : north.faces)
    for (int i : f) CHECK((i >= 0 && i < static_cast<int>(north.points.size())));
  for (int c = 0; c < 8; ++c) {
    ConnectorGeometry g = w.connector_geometry(0, c);
    CHECK(g.part == (c < 4 ? 0 : 1));
    CHECK(g.male == (c % 2 == 0));
    CHECK(g.normal.norm() == doctest::Approx(1.0));
    // the connector in its part's frame lands where the world says it is
    const Pose p = w.part_pose(0, g.part);
    CHECK((p.pos + p.rot * g.pos - w.connector_position(0, c)).norm() < 1e-9);
  }
  CHECK_THROWS_AS(w.part_shape(0, 2), std::out_of_range);
  CHECK_THROWS_AS(w.connector_geometry(0, 8), std::out_of_range);
}
