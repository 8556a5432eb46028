// SPDX-License-Identifier: MIT
#include "legacy.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "ussr/lattice.h"
#include "ussr/module_types.h"

namespace ussr {

namespace {

// USSR's plane top is at y = -0.5; ours is z = 0
constexpr double kLegacyPlaneTop = -0.5;

// USSR's M-TRAN model has its joint axes 75 mm apart on a 0.07 m grid, ours 65 mm on kMtranCell:
// M-TRAN positions are scaled by 65/70 (so that modules that touched there touch here) about the
// height of USSR's own M-TRAN layer (MTRANSimulation puts link centres at y = -0.43, 3.75 cm above
// its plane), which lands on our ground: a flat module's link centre half a block (plus 1 mm) up
constexpr double kLegacyMtranLayer = -0.43;
constexpr double kLegacyMtranScale = kMtranCell / 0.07;
constexpr double kMtranRestHeight = kMtranCell / 2 + 0.001;

std::string text_of(const pugi::xml_node& n) { return n.child_value(); }

std::string trim(std::string s) {
  s.erase(0, s.find_first_not_of(" \t\r\n"));
  s.erase(s.find_last_not_of(" \t\r\n") + 1);
  return s;
}

// "(x, y, z)"
Eigen::Vector3d parse_position(const XmlSource& src, const pugi::xml_node& n) {
  std::string t = trim(text_of(n));
  if (t.size() < 2 || t.front() != '(' || t.back() != ')')
    src.fail(n, cat("<POSITION>: expected (x, y, z), got '", t, "'"));
  auto v = parse_numbers(src, n, "<POSITION>", t.substr(1, t.size() - 2), 3);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

// "[x=0.27 y=0.65 z=0.27 w=0.65]"
Eigen::Quaterniond parse_quaternion(const XmlSource& src, const pugi::xml_node& n) {
  std::string t = trim(text_of(n));
  if (t.size() < 2 || t.front() != '[' || t.back() != ']')
    src.fail(n, cat("<ROTATION_QUATERNION>: expected [x=.. y=.. z=.. w=..], got '", t, "'"));
  double v[4];
  const char keys[4] = {'x', 'y', 'z', 'w'};
  std::string body = t.substr(1, t.size() - 2);
  for (int k = 0; k < 4; ++k) {
    std::string key = std::string(1, keys[k]) + "=";
    size_t at = body.find(key);
    if (at == std::string::npos) src.fail(n, cat("<ROTATION_QUATERNION>: missing ", key, " in '", t, "'"));
    size_t end = body.find_first_of(" \t]", at + 2);
    v[k] = parse_number(src, n, "<ROTATION_QUATERNION>",
                        body.substr(at + 2, end == std::string::npos ? end : end - at - 2));
  }
  Eigen::Quaterniond q(v[3], v[0], v[1], v[2]);
  if (std::abs(q.norm() - 1.0) > 1e-2) src.fail(n, "<ROTATION_QUATERNION>: not a unit quaternion");
  return q.normalized();
}

void append_modules(const XmlSource& src, const pugi::xml_node& root, Model& model, const std::string& robot) {
  static const std::set<std::string> ignored = {
      "ID",         "CONTROLLER_LOCATION", "ROTATION",          "COMPONENTS", "COLORS_COMPONENTS",
      "CONNECTORS", "COLORS_CONNECTORS",   "LABELS_CONNECTORS", "CONNECTOR"};
  const Eigen::Quaterniond conv = yup_to_zup();
  for (auto n : root.children()) {
    if (n.type() != pugi::node_element) continue;
    if (std::string(n.name()) != "MODULE")
      src.fail(n, cat("unknown element <", n.name(), "> in <MODULES> (expected <MODULE>)"));
    ModuleDef m;
    m.robot = robot;
    m.legacy_type = true;
    m.where = SourceRef{src.name, src.line(n)};
    bool have_type = false, have_pos = false, have_rot = false;
    for (auto c : n.children()) {
      if (c.type() != pugi::node_element) continue;
      std::string tag = c.name();
      if (tag == "TYPE") {
        m.type = trim(text_of(c)), have_type = true;
        try {
          parse_module_type(m.type, true);
        } catch (const std::invalid_argument& e) {
          src.fail(c, e.what());
        }
      } else if (tag == "NAME") {
        m.name = trim(text_of(c));
      } else if (tag == "POSITION") {
        m.pose.pos = parse_position(src, c);  // USSR frame; converted once the type is known
        have_pos = true;
      } else if (tag == "ROTATION_QUATERNION") {
        m.pose.rot = (conv * parse_quaternion(src, c)).normalized();
        have_rot = true;
      } else if (tag == "LABELS_MODULE") {
        std::string labels = trim(text_of(c));
        std::replace(labels.begin(), labels.end(), ',', ' ');
        std::istringstream in(labels);
        for (std::string l; in >> l;)
          if (l != "none") m.labels.push_back(l);
      } else if (!ignored.count(tag)) {
        src.fail(c, cat("unknown element <", tag, "> in <MODULE>"));
      }
    }
    if (!have_type) src.fail(n, "<MODULE> has no <TYPE>");
    if (!have_pos) src.fail(n, "<MODULE> has no <POSITION>");
    if (!have_rot) src.fail(n, "<MODULE> has no <ROTATION_QUATERNION>");
    // y-up to z-up; M-TRAN positions also from USSR's M-TRAN grid to ours
    if (parse_module_type(m.type, true).kind == ModuleKind::mtran) {
      Eigen::Vector3d p = m.pose.pos;
      p.y() -= kLegacyMtranLayer;
      m.pose.pos = conv * (p * kLegacyMtranScale) + Eigen::Vector3d(0, 0, kMtranRestHeight);
    } else {
      m.pose.pos = conv * m.pose.pos + Eigen::Vector3d(0, 0, -kLegacyPlaneTop);
    }
    if (m.name.empty()) m.name = cat(robot, ".", model.modules.size());
    if (model.find_module(m.name) >= 0) src.fail(n, cat("duplicate module name '", m.name, "'"));
    model.modules.push_back(m);
  }
}

pugi::xml_node required(const XmlSource& src, const pugi::xml_node& parent, const char* tag) {
  pugi::xml_node c = parent.child(tag);
  if (!c) src.fail(parent, cat("<", parent.name(), "> has no <", tag, ">"));
  return c;
}

}  // namespace

Model read_legacy_modules(const XmlSource& src, const pugi::xml_node& root) {
  Model model;
  model.source = src.name;
  append_modules(src, root, model, "robot");
  if (model.modules.empty()) src.fail(root, "<MODULES> has no <MODULE>");
  return model;
}

Model read_legacy_simulation(const XmlSource& src, const pugi::xml_node& root) {
  Model model;
  model.source = src.name;
  for (int i = 1;; ++i) {
    pugi::xml_node r = root.child(cat("ROBOT_NR", i).c_str());
    if (!r) break;
    std::string loc = trim(required(src, r, "MORPHOLOGY_LOCATION").child_value());
    // USSR writes FILE_SEPARATOR tokens (and sometimes raw backslashes)
    for (size_t at; (at = loc.find("FILE_SEPARATOR")) != std::string::npos;) loc.replace(at, 14, "/");
    std::replace(loc.begin(), loc.end(), '\\', '/');
    std::string path = (!loc.empty() && loc[0] == '/') ? loc : src.base_dir + "/" + loc;
    if (!is_regular_file(path) && is_regular_file(loc)) path = loc;
    std::string text;
    try {
      text = read_file(path);
    } catch (const DescriptionError& e) {
      src.fail(r, cat("MORPHOLOGY_LOCATION '", loc, "': ", path, ": ", e.reason()));
    }
    XmlSource sub{path, src.base_dir, &text};
    pugi::xml_document doc = parse_xml(sub);
    if (std::string(doc.document_element().name()) != "MODULES")
      sub.fail(doc.document_element(), "a MORPHOLOGY_LOCATION must be a <MODULES> robot file");
    append_modules(sub, doc.document_element(), model, cat("robot", i));
  }
  if (model.modules.empty()) src.fail(root, "<SIMULATION> has no ROBOT_NR1 block with modules");
  if (pugi::xml_node p = root.child("PHYSICS_PARAMETERS")) {
    WorldConfig& w = model.params.world;
    auto num = [&](const char* tag, double& out) {
      if (pugi::xml_node c = p.child(tag)) out = parse_number(src, c, cat("<", tag, ">"), c.child_value());
    };
    num("PHYSICS_SIMULATION_STEP_SIZE", w.dt);
    double g = -w.gravity;
    num("GRAVITY", g);
    w.gravity = -g;
    num("CONSTRAINT_FORCE_MIX", w.cfm);
    num("ERROR_REDUCTION_PARAMETER", w.erp);
    // USSR multiplies velocities by the damping factor after each step (0 = off)
    double lin = 0, ang = 0;
    num("WORLD_DAMPING_LINEAR_VELOCITY", lin);
    num("WORLD_DAMPING_ANGULAR_VELOCITY", ang);
    w.linear_damping = lin > 0 ? 1.0 - lin : 0.0;
    w.angular_damping = ang > 0 ? 1.0 - ang : 0.0;
    if (pugi::xml_node c = p.child("PLANE_MATERIAL")) {
      try {
        w.ground = material_by_name(trim(c.child_value()));
      } catch (const std::invalid_argument& e) {
        src.fail(c, e.what());
      }
    }
  }
  return model;
}

}  // namespace ussr
