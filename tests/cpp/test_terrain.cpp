// SPDX-License-Identifier: MIT
// Terrain: a block slides down a slope or rests on it as Coulomb friction says, a module rests on a
// step at the step's height, the height query agrees with ODE's height field, the description's
// checks.
#include <doctest/doctest.h>

#include <ode/ode.h>

#include <cmath>
#include <random>
#include <string>

#include "collision.h"
#include "ussr/description.h"
#include "ussr/error.h"
#include "ussr/terrain.h"
#include "ussr/world.h"
#include "world_impl.h"

using namespace ussr;

namespace {

constexpr double kG = 9.82;

// equal heights, -infinity (no piece there) included
bool same(double a, double b) { return a == b || std::abs(a - b) < 1e-9; }

Model scene(const std::string& terrain, const std::string& modules, const std::string& robot_attrs = "") {
  return parse_description("<ussr><terrain>" + terrain + "</terrain><robot " + robot_attrs + ">" + modules +
                           "</robot></ussr>");
}

// an M-TRAN module lying on a slope of angle theta rising along +x from the origin, its blocks along the
// slope, 0.2 mm above the surface at x; how far its centre of mass moves in t seconds [m]
double slide(double theta_deg, double friction, double t) {
  const double th = theta_deg * M_PI / 180, x = 2.0;
  const Eigen::Vector3d n(-std::sin(th), 0, std::cos(th));
  const Eigen::Vector3d c = Eigen::Vector3d(x, 0, x * std::tan(th)) + n * (0.0325 + 0.0002);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(-th, Eigen::Vector3d::UnitY()));
  World w(scene(cat("<slope position=\"0 0 0\" length=\"3\" width=\"0.6\" angle_deg=\"", theta_deg, "\" friction=\"",
                    friction, "\"/>"),
                cat("<module type=\"MTRAN\" position=\"", c.x(), " ", c.y(), " ", c.z(), "\" rotation=\"", q.w(), " ",
                    q.x(), " ", q.y(), " ", q.z(), "\"/>"),
                "rest=\"none\""));
  const Eigen::Vector3d p0 = w.center_of_mass();
  w.step(static_cast<int>(std::lround(t / w.dt())));
  return (w.center_of_mass() - p0).norm();
}

}  // namespace

TEST_CASE("a block on a slope slides with g (sin - mu cos) when mu < tan, and rests when mu > tan") {
  const double t = 0.6;
  for (auto [deg, mu] : {std::pair{20.0, 0.2}, {30.0, 0.5}, {10.0, 0.1}, {45.0, 0.9}}) {
    const double th = deg * M_PI / 180, a = kG * (std::sin(th) - mu * std::cos(th));
    CAPTURE(deg);
    CAPTURE(mu);
    // measured: within 2.5 % (plus the 0.2 mm drop onto the surface)
    CHECK(slide(deg, mu, t) == doctest::Approx(0.5 * a * t * t).epsilon(0.05));
  }
  for (auto [deg, mu] : {std::pair{20.0, 0.5}, {45.0, 1.1}}) CHECK(slide(deg, mu, t) < 0.002);
}

TEST_CASE("a module resting on a step is at the step's height above one resting on the ground") {
  const std::string mod = "<module cell=\"0 0 0\"/>";
  World ground(scene("", mod));
  World step(scene("<steps position=\"-0.1 0 0\" count=\"2\" rise=\"0.03\" run=\"0.2\" width=\"0.5\"/>", mod));
  World box(scene("<box position=\"0 0 0.02\" size=\"0.3 0.3 0.04\" rotation=\"0.9238795 0 0 0.3826834\"/>", mod));
  // cell (0 0 0) is above the first step (0.03 m); the rest rule puts it 1 mm above that
  CHECK(step.module_pose(0).pos.z() == doctest::Approx(0.03 + 0.056));
  CHECK(box.module_pose(0).pos.z() == doctest::Approx(0.04 + 0.056));
  ground.step(300), step.step(300), box.step(300);
  const double z = ground.module_pose(0).pos.z();
  CHECK(step.module_pose(0).pos.z() - z == doctest::Approx(0.03).epsilon(0.01));
  CHECK(box.module_pose(0).pos.z() - z == doctest::Approx(0.04).epsilon(0.01));
}

TEST_CASE("the terrain height query agrees with ODE's height field and a vertical ray on boxes and wedges") {
  World w(
      scene("<heightfield position=\"0.3 -0.2 0.01\" size=\"0.5 0.4\" yaw_deg=\"30\""
            " heights=\"0 0.01 0.03 0; 0.02 0.05 0.01 0.02; 0 0.04 0.02 0.01\"/>"
            "<box position=\"2 0 0.05\" size=\"0.4 0.3 0.1\" rotation=\"0.9659258 0.2588190 0 0\"/>"
            "<slope position=\"4 0 0\" length=\"0.5\" width=\"0.4\" angle_deg=\"15\" yaw_deg=\"60\"/>",
            "<module cell=\"-20 0 0\"/>"));
  const Model& m = w.model();
  World::Impl& impl = *w.impl_for_bench();
  std::mt19937 rng(3);
  const Eigen::Vector3d centre[3] = {{0.3, -0.2, 0}, {2, 0, 0}, {4, 0, 0}};
  int hits = 0;
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 300; ++i) {
      std::uniform_real_distribution<double> u(-0.35, 0.35);
      const double x = centre[k].x() + u(rng), y = centre[k].y() + u(rng);
      const double h = terrain_height(m.terrain[k], x, y);
      CAPTURE(k);
      CAPTURE(x);
      CAPTURE(y);
      // the downward ray of terrain_ray (boxes and wedges) sees the same top
      const double down = terrain_ray(m.terrain[k], Eigen::Vector3d(x, y, 1.0), -Eigen::Vector3d::UnitZ(), 2.0);
      if (k > 0) CHECK(same(down < 0 ? -INFINITY : 1.0 - down, h));
      if (k == 2) {
        // the slope by its formula: rising at 15 degrees along yaw 60 from its foot at (4, 0)
        const double s = (x - 4) * std::cos(M_PI / 3) + y * std::sin(M_PI / 3);
        const double side = -(x - 4) * std::sin(M_PI / 3) + y * std::cos(M_PI / 3);
        const bool on = s >= 0 && s <= 0.5 && std::abs(side) <= 0.2;
        CHECK(same(on ? s * std::tan(15 * M_PI / 180) : -INFINITY, h));
        hits += on;
        continue;
      }
      // a ray from 1 m up, straight down, against the piece's own ODE geom (ODE's ray test misses
      // turned convex geoms, so not for the wedge)
      dGeomID ray = dCreateRay(nullptr, 2.0);
      dGeomRaySet(ray, x, y, 1.0, 0, 0, -1);
      dContactGeom hit[4];
      const int n = dCollide(ray, impl.terrain[k].geom, 4, hit, sizeof(dContactGeom));
      dGeomDestroy(ray);
      if (n == 0) {
        CHECK(h == -INFINITY);
        continue;
      }
      ++hits;
      double top = -1e9;
      for (int j = 0; j < n; ++j) top = std::max(top, hit[j].pos[2]);
      CHECK(h == doctest::Approx(top).epsilon(1e-6));
    }
  CHECK(hits > 250);  // most points fall on a piece
  // a grid point of the height field: its sample plus the field's z
  const TerrainPiece& hf = m.terrain[0];
  const Eigen::Vector3d corner = hf.pose.pos + hf.pose.rot * Eigen::Vector3d(-0.25 + 0.5 / 3, 0.2, 0);
  CHECK(terrain_height(hf, corner.x(), corner.y()) == doctest::Approx(0.01 + 0.01));
  CHECK(terrain_height(m.terrain, 10, 10) == -INFINITY);
}

TEST_CASE("a module dropped on a height field rests on its surface, and terrain leaves other physics alone") {
  World hill(scene(
      "<heightfield position=\"0 0 0\" size=\"0.6 0.6\" heights=\"0.05 0.05 0.05; 0.05 0.05 0.05; 0.05 0.05 0.05\"/>",
      "<module cell=\"0 0 0\"/>"));
  World flat(scene("", "<module cell=\"0 0 0\"/>"));
  hill.step(300), flat.step(300);
  CHECK(hill.module_pose(0).pos.z() - flat.module_pose(0).pos.z() == doctest::Approx(0.05).epsilon(0.01));
  // far-away terrain changes nothing: the same state, bit for bit
  World far(scene("<box position=\"50 50 0.5\" size=\"1 1 1\"/>", "<module cell=\"0 0 0\" behaviour=\"spin 1\"/>"));
  World none(scene("", "<module cell=\"0 0 0\" behaviour=\"spin 1\"/>"));
  far.step(300), none.step(300);
  CHECK(far.state_hash() == none.state_hash());
}

TEST_CASE("terrain pieces of the description: shapes, poses, materials") {
  Model m = parse_description(
      "<ussr><world ground=\"ice\"/><terrain material=\"wood\">"
      "<box name=\"b\" position=\"1 2 0.1\" size=\"0.4 0.2 0.2\" yaw_deg=\"90\" material=\"glass\"/>"
      "<slope position=\"0 0 0\" length=\"1\" width=\"0.5\" height=\"0.2\" yaw_deg=\"180\"/>"
      "<steps position=\"0 0 0\" count=\"3\" rise=\"0.01\" run=\"0.1\" width=\"0.3\" friction=\"0.3\"/></terrain>"
      "<terrain><box position=\"0 0 0\" size=\"1 1 1\"/></terrain>"
      "<robot><module cell=\"0 0 4\"/></robot></ussr>");
  REQUIRE(m.terrain.size() == 6);
  CHECK(m.terrain[0].material.name == "glass");
  CHECK(m.terrain[1].shape == TerrainShape::wedge);
  CHECK(m.terrain[1].material.name == "wood");
  CHECK(m.terrain[1].size.z() == doctest::Approx(0.2));
  // rising towards -x: its centre half a length back
  CHECK(m.terrain[1].pose.pos.x() == doctest::Approx(-0.5));
  CHECK(m.terrain[2].size.z() == doctest::Approx(0.01));
  CHECK(m.terrain[4].size.z() == doctest::Approx(0.03));
  CHECK(m.terrain[4].pose.pos.x() == doctest::Approx(0.25));
  CHECK(m.terrain[4].material.friction == doctest::Approx(0.3));
  // no material: the ground's
  CHECK(m.terrain[5].material.name == "ice");
  CHECK(m.terrain[5].where.line == 1);
}

TEST_CASE("bad terrain is one DescriptionError naming the element and attribute") {
  auto err = [](const std::string& piece) {
    try {
      parse_description("<ussr><terrain>\n" + piece + "</terrain><robot><module cell=\"0 0 0\"/></robot></ussr>",
                        "t.xml");
    } catch (const DescriptionError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(
      err("<box position=\"0 0 0\" size=\"0 1 1\"/>").find("t.xml:2: <box> size: every extent must be in (0, 1000]") ==
      0);
  CHECK(err("<box position=\"0 0 nan\" size=\"1 1 1\"/>").find("<box> position: expected a number, got 'nan'") !=
        std::string::npos);
  CHECK(err("<box size=\"1 1 1\"/>").find("<box> needs position=\"X Y Z\"") != std::string::npos);
  CHECK(err("<box position=\"0 0 0\" size=\"1 1 1\" colour=\"red\"/>").find("<box>: unknown attribute 'colour'") !=
        std::string::npos);
  CHECK(err("<hill/>").find("unknown element <hill> in <terrain>") != std::string::npos);
  CHECK(err("<slope position=\"0 0 0\" length=\"1\" width=\"1\" angle_deg=\"85\"/>")
            .find("<slope> angle_deg: expected an angle in (0, 80]") != std::string::npos);
  CHECK(err("<slope position=\"0 0 0\" length=\"1\" width=\"1\"/>")
            .find("<slope> give exactly one of angle_deg and height") != std::string::npos);
  CHECK(err("<steps position=\"0 0 0\" count=\"2.5\" rise=\"0.1\" run=\"0.1\" width=\"1\"/>")
            .find("<steps> count: expected an integer") != std::string::npos);
  CHECK(err("<box position=\"0 0 0\" size=\"1 1 1\" material=\"mud\"/>")
            .find("<box> material: unknown ground material 'mud'") != std::string::npos);
  CHECK(
      err("<box position=\"0 0 0\" size=\"1 1 1\" friction=\"-1\"/>").find("<box> friction: expected a non-negative") !=
      std::string::npos);
  CHECK(err("<heightfield position=\"0 0 0\" size=\"1 1\" heights=\"0 0; 0\"/>")
            .find("<heightfield> heights: row 2 has 1 values, row 1 has 2") != std::string::npos);
  CHECK(err("<heightfield position=\"0 0 0\" size=\"1 1\" heights=\"0 0\"/>").find("at least 2 rows and 2 columns") !=
        std::string::npos);
  CHECK(err("<heightfield position=\"0 0 0\" size=\"1 1\" heights=\"0 x; 0 0\"/>")
            .find("heights: row 1: expected a number, got 'x'") != std::string::npos);
  CHECK(err("<heightfield position=\"0 0 0\" size=\"1 1\" file=\"missing.png\"/>")
            .find("<heightfield> file 'missing.png': cannot open") != std::string::npos);
  CHECK(err("<heightfield position=\"0 0 0\" size=\"1 1\" file=\"h.tiff\"/>").find("a .png, .npy or .csv file") !=
        std::string::npos);
  CHECK(err("<heightfield position=\"0 0 0\" size=\"1 1\"/>").find("give exactly one of file") != std::string::npos);
  CHECK(err("<box position=\"0 0 0\" size=\"1 1 1\"><box/></box>").find("<box> has no child elements") !=
        std::string::npos);
  // a heightfield too large for the bounds, before it is stored
  std::string row, rows;
  for (int c = 0; c < 1025; ++c) row += "0 ";
  CHECK(err("<heightfield position=\"0 0 0\" size=\"1 1\" heights=\"" + row + ";" + row + "\"/>")
            .find("row 1: 1 rows of 1025 values so far, more than a height field may have") != std::string::npos);
}

TEST_CASE("a model built in code is checked too") {
  Model m = parse_description("<ussr><robot><module cell=\"0 0 0\"/></robot></ussr>");
  TerrainPiece t;
  t.material = m.params.world.ground;
  t.size = Eigen::Vector3d(1, -1, 1);
  m.terrain.push_back(t);
  CHECK_THROWS_WITH_AS(validate(m), doctest::Contains("terrain piece 0: size must be positive"), DescriptionError);
  m.terrain[0].size = Eigen::Vector3d(1, 1, 1);
  m.terrain[0].shape = TerrainShape::heightfield;
  m.terrain[0].rows = 2, m.terrain[0].cols = 3;
  m.terrain[0].heights = {0, 0, 0, 0, 0};
  CHECK_THROWS_WITH_AS(validate(m), doctest::Contains("5 heights for 2 x 3 samples"), DescriptionError);
  m.terrain[0].heights.push_back(NAN);
  CHECK_THROWS_WITH_AS(validate(m), doctest::Contains("heights must be finite"), DescriptionError);
  m.terrain[0].heights.back() = 0;
  validate(m);
}
