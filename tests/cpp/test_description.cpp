// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <string>

#include "ussr/description.h"
#include "ussr/error.h"

using namespace ussr;

namespace {
// the line a DescriptionError points at, or -1 if parsing succeeded
int error_line(const std::string& xml) {
  try {
    parse_description(xml, "t.xml");
  } catch (const DescriptionError& e) {
    CHECK(std::string(e.what()).rfind("t.xml", 0) == 0);
    return e.line();
  }
  return -1;
}
const std::string head = "<ussr>\n<robot>\n";
const std::string tail = "</robot>\n</ussr>\n";
}  // namespace

TEST_CASE("a small robot parses with cells, orientations and inferred rest height") {
  Model m =
      parse_description(head + "<module name=\"a\" cell=\"0 0 0\"/>\n<module name=\"b\" cell=\"1 1 0\"/>\n" + tail);
  REQUIRE(m.modules.size() == 2);
  CHECK(m.modules[0].pose.pos.z() == doctest::Approx(0.056));
  CHECK(m.modules[1].pose.pos.x() == doctest::Approx(0.08));
  CHECK(m.infer_connections);
}

TEST_CASE("bad input names the line") {
  CHECK(error_line("<ussr><robot>") == 1);                                                       // not well-formed
  CHECK(error_line("<robotz/>") == 1);                                                           // wrong root
  CHECK(error_line(head + "<modul name=\"a\" cell=\"0 0 0\"/>\n" + tail) == 3);                  // unknown element
  CHECK(error_line(head + "<module name=\"a\" cell=\"0 0 0\" colour=\"red\"/>\n" + tail) == 3);  // unknown attribute
  CHECK(error_line(head + "<module name=\"a\" type=\"Blob\" cell=\"0 0 0\"/>\n" + tail) == 3);   // unknown type
  CHECK(error_line(head + "<module name=\"a\" cell=\"0 0 x\"/>\n" + tail) == 3);                 // bad number
  CHECK(error_line(head + "<module name=\"a\" cell=\"0 1 1\"/>\n" + tail) == 3);                 // not a lattice site
  CHECK(error_line(head + "<module name=\"a\" cell=\"0 0 0\"/>\n<module name=\"b\" cell=\"0 0 0\"/>\n" + tail) == 4);
  CHECK(error_line(head + "<module name=\"a\" cell=\"0 0 0\"/>\n<module name=\"a\" cell=\"2 0 0\"/>\n" + tail) == 4);
  CHECK(error_line(head + "<module name=\"a\" cell=\"0 0 0\" orientation=\"UD\"/>\n" + tail) == 3);  // wrong axis
  CHECK(error_line(head + "<module name=\"a\" cell=\"0 0 0\" behaviour=\"dance\"/>\n" + tail) == 3);
  CHECK(error_line("<ussr>\n<world dt=\"-1\"/>\n<robot><module cell=\"0 0 0\"/></robot></ussr>") ==
        2);  // range, at <world>
}

TEST_CASE("explicit connections must join touching male and female connectors") {
  const std::string mods = "<module name=\"a\" cell=\"0 0 0\"/>\n<module name=\"b\" cell=\"1 1 0\"/>\n";
  // EW at the origin and NS at (1 1 0) meet at b's male connector 4 and a's female connector 7
  CHECK_NOTHROW(parse_description(head + mods + "<connection from=\"b:4\" to=\"a:7\"/>\n" + tail));
  CHECK(error_line(head + mods + "<connection from=\"b:0\" to=\"a:7\"/>\n" + tail) == 5);  // not touching
  CHECK(error_line(head + mods + "<connection from=\"b:4\" to=\"a:6\"/>\n" + tail) == 5);  // male-male
  CHECK(error_line(head + mods + "<connection from=\"b:4\" to=\"c:7\"/>\n" + tail) == 5);  // unknown module
  CHECK(error_line(head + mods + "<connection from=\"b:9\" to=\"a:7\"/>\n" + tail) == 5);  // bad connector
}

TEST_CASE("legacy USSR robot and simulation files load, converted to z-up") {
  Model m = load_description(std::string(USSR_TEST_DATA) + "/legacy_snake.xml");
  REQUIRE(m.modules.size() == 2);
  CHECK(m.modules[0].name == "snake0");
  CHECK(m.modules[0].labels.size() == 2);
  // y = -0.441 on a plane at -0.5 becomes z = 0.059 on our plane at 0; USSR z becomes -y
  CHECK(m.modules[1].pose.pos.z() == doctest::Approx(0.059));
  CHECK(m.modules[1].pose.pos.y() == doctest::Approx(-0.08));
  CHECK(m.modules[1].legacy_type);
  Model s = load_description(std::string(USSR_TEST_DATA) + "/legacy_simulation.xml");
  CHECK(s.modules.size() == 2);
  CHECK(s.params.world.dt == doctest::Approx(0.01));
  CHECK(s.params.world.ground.name == "wood");
  CHECK_THROWS_AS(load_description(std::string(USSR_TEST_DATA) + "/no_such_file.xml"), DescriptionError);
}
