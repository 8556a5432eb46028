// SPDX-License-Identifier: MIT
// The solver per island (solver.cpp): direct up to direct_max_rows, QuickStep above, both in one world.
#include <doctest/doctest.h>

#include <string>

#include "ussr/description.h"
#include "ussr/world.h"

using namespace ussr;

namespace {
// two separate robots: a quadruped-sized chain and a single module, far apart
Model two_islands(const std::string& world) {
  std::string mods;
  for (int i = 0; i < 6; ++i) mods += "<module cell=\"" + std::to_string(i) + " " + std::to_string(i) + " 0\"/>";
  return parse_description("<ussr><world " + world + "/><robot name=\"chain\">" + mods +
                           "</robot><robot name=\"lone\" offset=\"2 0 0\"><module cell=\"0 0 0\"/></robot></ussr>");
}
}  // namespace

TEST_CASE("islands are solved by the solver their size asks for") {
  World all_direct(two_islands("solver=\"direct\""), 1);
  all_direct.step(50);
  CHECK(all_direct.stats().islands_direct == 2);
  CHECK(all_direct.stats().islands_iterative == 0);

  World all_iterative(two_islands("solver=\"iterative\""), 1);
  all_iterative.step(50);
  CHECK(all_iterative.stats().islands_iterative == 2);

  // the chain has more rows than the single module: a threshold between them mixes the solvers
  World probe(two_islands(""), 1);
  probe.step(50);
  const int big = probe.stats().max_island_rows;
  REQUIRE(big > 12);
  World mixed(two_islands("direct_max_rows=\"12\""), 1);
  mixed.step(50);
  CHECK(mixed.stats().islands_direct == 1);
  CHECK(mixed.stats().islands_iterative == 1);
}

TEST_CASE("mixing the solvers steps every body once: a lone module falls as it would alone") {
  const std::string one =
      "<ussr><world solver=\"direct\"/><robot offset=\"2 0 1\" rest=\"none\"><module cell=\"0 0 0\"/></robot></ussr>";
  World alone(parse_description(one), 1);
  std::string mods;
  for (int i = 0; i < 6; ++i) mods += "<module cell=\"" + std::to_string(i) + " " + std::to_string(i) + " 0\"/>";
  World mixed(
      parse_description(
          "<ussr><world direct_max_rows=\"12\"/><robot name=\"chain\">" + mods +
          "</robot><robot name=\"lone\" offset=\"2 0 1\" rest=\"none\"><module cell=\"0 0 0\"/></robot></ussr>"),
      1);
  alone.step(40);
  mixed.step(40);
  REQUIRE(mixed.stats().islands_iterative == 1);
  CHECK(mixed.module_pose(6).pos.z() == doctest::Approx(alone.module_pose(0).pos.z()).epsilon(1e-9));
}

TEST_CASE("the world's solver keys are checked") {
  CHECK_THROWS(parse_description("<ussr><world solver=\"fast\"/><robot><module cell=\"0 0 0\"/></robot></ussr>"));
  CHECK_THROWS(World(
      parse_description("<ussr><world direct_max_rows=\"-1\"/><robot><module cell=\"0 0 0\"/></robot></ussr>"), 1));
  CHECK_THROWS(World(
      parse_description("<ussr><world linear_velocity_factor=\"1.5\"/><robot><module cell=\"0 0 0\"/></robot></ussr>"),
      1));
}

TEST_CASE("the ussr-ase preset: USSR's step and velocity damping, and attributes override it") {
  Model m = parse_description("<ussr><world preset=\"ussr-ase\"/><robot><module cell=\"0 0 0\"/></robot></ussr>");
  CHECK(m.params.world.dt == 0.01);
  CHECK(m.params.world.linear_velocity_factor == 0.5);
  Model o = parse_description(
      "<ussr><world preset=\"ussr-ase\" dt=\"0.005\"/><robot><module cell=\"0 0 0\"/></robot></ussr>");
  CHECK(o.params.world.dt == 0.005);
  CHECK_THROWS_WITH(parse_description("<ussr><world preset=\"nope\"/><robot><module cell=\"0 0 0\"/></robot></ussr>"),
                    doctest::Contains("unknown world preset 'nope'"));
}
