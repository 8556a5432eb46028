// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <cmath>

#include "module_spec.h"
#include "ussr/lattice.h"
#include "ussr/module_types.h"

using namespace ussr;

TEST_CASE("named orientations put the south side where USSR does, in z-up") {
  auto south = [](const char* n) { return Eigen::Vector3d(atron_orientation(n) * Eigen::Vector3d::UnitZ()); };
  CHECK(south("EW").isApprox(Eigen::Vector3d(1, 0, 0), 1e-6));
  CHECK(south("WE").isApprox(Eigen::Vector3d(-1, 0, 0), 1e-6));
  CHECK(south("DU").isApprox(Eigen::Vector3d(0, 0, 1), 1e-6));
  CHECK(south("UD").isApprox(Eigen::Vector3d(0, 0, -1), 1e-6));
  CHECK(south("NS").isApprox(Eigen::Vector3d(0, -1, 0), 1e-6));
  CHECK(south("SN").isApprox(Eigen::Vector3d(0, 1, 0), 1e-6));
  CHECK_THROWS_AS(atron_orientation("XY"), std::invalid_argument);
}

TEST_CASE("lattice sites and their axes") {
  CHECK(atron_cell_axis({0, 0, 0}) == 0);
  CHECK(atron_cell_axis({1, 1, 0}) == 1);
  CHECK(atron_cell_axis({1, 0, 1}) == 2);
  CHECK(atron_cell_axis({0, 1, 1}) == -1);
  CHECK(atron_cell_axis({1, 0, 0}) == -1);
  CHECK_THROWS_AS(atron_cell_orientation({0, 1, 1}), std::invalid_argument);
  CHECK(atron_cell_position({1, 1, 0}).norm() == doctest::Approx(0.1131370850).epsilon(1e-9));
}

TEST_CASE("connectors of lattice neighbours coincide, male on female") {
  ModuleSpec spec = build_module_spec(parse_module_type("ATRON"));
  REQUIRE(spec.connectors.size() == 8);
  for (const char* name : {"EW", "NS", "UD"}) {
    Eigen::Quaterniond q = atron_orientation(name);
    for (const auto& c : spec.connectors) {
      // every connector sits at half the neighbour distance along a face diagonal
      Eigen::Vector3d p = q * c.pos;
      CHECK(p.norm() == doctest::Approx(kAtronUnit * std::sqrt(2.0) / 2).epsilon(1e-6));
      int zeros = 0;
      for (int k = 0; k < 3; ++k) zeros += std::abs(p[k]) < 1e-9;
      CHECK(zeros == 1);
    }
  }
  int males = 0;
  for (const auto& c : spec.connectors) males += c.male;
  CHECK(males == 4);
}

TEST_CASE("variant words select the motor") {
  CHECK(parse_module_type("ATRON").atron.max_torque == doctest::Approx(3.0));
  CHECK(parse_module_type("ATRON", true).atron.max_torque == doctest::Approx(500.0));
  CHECK(parse_module_type("ATRON gentle").atron.max_torque == doctest::Approx(1.0));
  CHECK(parse_module_type("ATRON super realistic").atron.max_speed == doctest::Approx(2.0));
  CHECK(parse_module_type("ATRON rubberRing").atron.ring_scale == doctest::Approx(1.05));
  CHECK_THROWS_AS(parse_module_type("ATRON turbo"), std::invalid_argument);
  CHECK_THROWS_AS(parse_module_type("Odin"), std::invalid_argument);
}
