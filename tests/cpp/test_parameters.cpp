// SPDX-License-Identifier: MIT
// The parameter loader: embedded calibration files, overlays, keys, and errors with file and line.
#include <doctest/doctest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "ussr/description.h"
#include "ussr/error.h"
#include "ussr/parameters.h"
#include "ussr/world.h"

using namespace ussr;

namespace {
// the (line, message) of the DescriptionError an overlay raises, or (-1, "") if it loads
std::pair<int, std::string> overlay_error(const std::string& text) {
  try {
    parse_parameters(text, "p.toml", default_parameters());
  } catch (const DescriptionError& e) {
    CHECK(std::string(e.what()).rfind("p.toml", 0) == 0);
    return {e.line(), e.reason()};
  }
  return {-1, ""};
}
}  // namespace

TEST_CASE("the embedded files give the calibrated values and every field") {
  const Parameters& p = default_parameters();
  CHECK(p.sources.size() == 3);
  CHECK(p.atron.mass == 0.85);
  CHECK(p.atron.max_torque == 3.0);
  CHECK(p.atron.max_speed == 6.283185307179586 / 6.0);  // bit for bit, so trajectories are unchanged
  CHECK(p.mtran.max_speed == 1.5707963267948966);
  CHECK(p.mtran.cylinder_facets == 12);
  CHECK(p.world.dt == 0.01);
  CHECK(p.world.ground.name == "concrete");
  CHECK(p.world.ground.friction == 1.0);
  CHECK(p.comm.baud == 19200.0);
  CHECK(p.comm.radio);
  CHECK(p.materials.size() == 8);
  CHECK(material_by_name("WOOD").friction == 0.65);
  // a model starts from them, and the variant words take their fields from them
  Model m;
  CHECK(m.params.world.dt == 0.01);
  CHECK(m.params.comm.ir_range == 0.05);
  CHECK(parse_module_type("ATRON super").atron.max_torque == 500.0);
  CHECK(parse_module_type("ATRON smooth").atron.ring_scale == 0.9 / 0.935);
  CHECK(parse_module_type("ATRON limited").atron.limit_deg == 90.0);
  for (const auto& k : p.keys()) CHECK_NOTHROW(p.get(k));
}

TEST_CASE("an overlay changes only the keys it gives") {
  Parameters p = parse_parameters(
      "[atron]\nmax_torque = 2.5\n[atron.variant.gentle]\nmax_torque = 0.5\n"
      "[[material]]\nname = \"concrete\"\nfriction = 0.7\n",
      "fit.toml", default_parameters());
  CHECK(p.atron.max_torque == 2.5);
  CHECK(p.atron.mass == 0.85);
  CHECK(p.get("atron.variant.gentle.max_torque") == 0.5);
  CHECK(p.get("atron.variant.gentle.brake_torque") == 1.0);
  CHECK(p.world.ground.friction == 0.7);  // the ground follows its material
  CHECK(p.sources.back() == "fit.toml");
  CHECK(parse_module_type("ATRON", false, p).atron.max_torque == 2.5);
  CHECK(parse_module_type("ATRON gentle", false, p).atron.max_torque == 0.5);
}

TEST_CASE("keys get and set with range checks") {
  Parameters p = default_parameters();
  p.set("atron.max_torque", 2.0);
  CHECK(p.get("atron.max_torque") == 2.0);
  p.set("material.concrete.friction", 0.8);
  CHECK(p.world.ground.friction == 0.8);
  p.set("comm.radio", 0);
  CHECK_FALSE(p.comm.radio);
  CHECK_THROWS_AS(p.get("atron.torque"), std::out_of_range);
  CHECK_THROWS_AS(p.set("atron.mass", -1), std::invalid_argument);
  CHECK_THROWS_AS(p.set("mtran.cylinder_facets", 2.5), std::invalid_argument);
  CHECK_THROWS_AS(p.set("comm.radio", 2), std::invalid_argument);
  CHECK_THROWS_AS(p.set("material.mud.friction", 1), std::out_of_range);
}

TEST_CASE("one field list: defaults, fields by name, range checks") {
  CHECK(WorldConfig{}.dt == 0.0);  // value-initialised: zeros, not a world
  CHECK(default_world_config().dt == default_parameters().world.dt);
  CHECK(default_world_config().dt > 0);
  CHECK(default_comm_config().baud > 0);
  CHECK(default_atron_params().mass > 0);
  CHECK(default_mtran_params().block_mass > 0);
  WorldConfig w = default_world_config();
  set_field(w, "solver_iterations", 33);
  CHECK(w.solver_iterations == 33);
  CHECK_THROWS_AS(set_field(w, "iterations", 3), std::out_of_range);
  CHECK_THROWS_AS(set_field(w, "solver_iterations", 2.5), std::invalid_argument);
  CHECK_THROWS_WITH_AS(set_field(w, "dt", 1), "world.dt must be in [1e-06, 0.05] s, got 1", std::invalid_argument);
  CHECK_NOTHROW(check_fields(w));
  w.erp = 2;
  CHECK_THROWS_WITH_AS(check_fields(w), "world.erp must be in [0, 1], got 2", std::invalid_argument);
  // every key of the table is a key of Parameters, and the other way round for the four sections
  Parameters p = default_parameters();
  int n = 0;
  for (const FieldInfo& f : parameter_fields()) {
    CHECK(p.get(f.key) >= f.lo);
    CHECK(p.get(f.key) <= f.hi);
    ++n;
  }
  int keys = 0;
  for (const auto& k : p.keys())
    if (k.rfind("material.", 0) != 0 && k.rfind("atron.variant.", 0) != 0) ++keys;
  CHECK(n == keys);
}

TEST_CASE("bad parameter files name the file, the line and what is wrong") {
  auto e = overlay_error("[atron]\nmax_torque = \n");
  CHECK(e.first == 2);
  CHECK(e.second.find("TOML") != std::string::npos);
  e = overlay_error("[atron]\nmass = 0.85\nmax_torqe = 3\n");
  CHECK(e.first == 3);
  CHECK(e.second.find("unknown key 'atron.max_torqe'") != std::string::npos);
  e = overlay_error("[atron]\nmass = \"heavy\"\n");
  CHECK(e.first == 2);
  CHECK(e.second.find("expected a number") != std::string::npos);
  e = overlay_error("\n[atron]\nmass = -0.1\n");
  CHECK(e.first == 3);
  CHECK(e.second.find("atron.mass must be in") != std::string::npos);
  e = overlay_error("[mtran]\ncylinder_facets = 6.5\n");
  CHECK(e.second.find("must be an integer") != std::string::npos);
  e = overlay_error("[comm]\nradio = 1\n");
  CHECK(e.second.find("expected true or false") != std::string::npos);
  e = overlay_error("[atron.variant.turbo]\nmax_torque = 9\n");
  CHECK(e.first == 1);
  CHECK(e.second.find("unknown ATRON variant word 'turbo'") != std::string::npos);
  e = overlay_error("[odin]\nmass = 1\n");
  CHECK(e.second.find("unknown section 'odin'") != std::string::npos);
  e = overlay_error("[world]\nground = \"mud\"\n");
  CHECK(e.second.find("unknown ground material 'mud'") != std::string::npos);
  e = overlay_error("[[material]]\nfriction = 1\n");
  CHECK(e.second.find("needs a name") != std::string::npos);
  CHECK(overlay_error("[fit.max_torque]\nchosen = 3.0\nresidual = 0\n").first == -1);  // records are ignored
  CHECK_THROWS_AS(load_parameters("/nonexistent/p.toml", default_parameters()), DescriptionError);
}

TEST_CASE("a description's <parameters> overlays a file on the model and its module types") {
  const std::string path = "test_parameters_overlay.toml";
  std::ofstream(path) << "[atron]\nmax_torque = 1.0\n[world]\ngravity = 0.0\n";
  Model m = parse_description("<ussr><parameters file=\"" + path +
                                  "\"/><world dt=\"0.01\"/><robot>"
                                  "<module cell=\"0 0 0\"/></robot></ussr>",
                              "t.xml", ".");
  CHECK(m.params.atron.max_torque == 1.0);
  CHECK(m.params.world.gravity == 0.0);
  CHECK(m.params.world.dt == 0.01);  // <world> still overrides
  auto line_of = [](const std::string& xml) {
    try {
      parse_description(xml, "t.xml", ".");
    } catch (const DescriptionError& e) {
      return e.line();
    }
    return -1;
  };
  CHECK(line_of("<ussr>\n<robot><module cell=\"0 0 0\"/></robot>\n<parameters file=\"" + path + "\"/>\n</ussr>") == 3);
  CHECK(line_of("<ussr>\n<parameters file=\"missing.toml\"/>\n<robot><module cell=\"0 0 0\"/></robot></ussr>") == 2);
  CHECK(line_of("<ussr>\n<parameters/>\n<robot><module cell=\"0 0 0\"/></robot></ussr>") == 2);
  std::remove(path.c_str());
}
