// SPDX-License-Identifier: MIT
// The ussr XML description format (docs/description-format.md).
#include "ussr/description.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <cmath>
#include <set>
#include <sstream>

#include "description_terrain.h"
#include "legacy.h"
#include "module_spec.h"
#include "ussr/lattice.h"
#include "ussr/module_types.h"
#include "ussr/terrain.h"
#include "xml_util.h"

namespace ussr {

namespace {

// the attributes an element accepts: its own, then the fields of a parameter section by name
// ("world.dt" -> "dt"); kept for the program's life, as check_attributes takes C strings
const std::vector<const char*>& attribute_names(const char* section, const std::vector<const char*>& own) {
  static std::map<std::string, std::pair<std::vector<std::string>, std::vector<const char*>>> cache;
  auto& [names, pointers] = cache[section];
  if (pointers.empty()) {
    names.assign(own.begin(), own.end());
    const std::string prefix = cat(section, ".");
    for (const FieldInfo& f : parameter_fields())
      if (f.key.compare(0, prefix.size(), prefix) == 0) names.push_back(f.key.substr(prefix.size()));
    for (const auto& s : names) pointers.push_back(s.c_str());
  }
  return pointers;
}

// a numeric attribute onto its field (set_field checks range and integrality)
template <class Config>
void set_attribute(const XmlSource& src, const pugi::xml_node& n, Config& c, const std::string& field,
                   const char* attribute) {
  const double v = num_attr(src, n, attribute);
  try {
    set_field(c, field, v);
  } catch (const std::invalid_argument& e) {
    src.fail(n, e.what());
  }
}

// <world>: every numeric field of WorldConfig by its name (ussr/parameter_fields.h), and these
void read_world(const XmlSource& src, const pugi::xml_node& n, WorldConfig& w, const Parameters& params) {
  static const std::vector<const char*> own = {"preset", "solver", "ground", "friction", "rigid", "collision"};
  check_attributes(src, n, attribute_names("world", own));
  // a preset first, so that the element's other attributes override it
  if (has_attr(n, "preset")) {
    try {
      apply_world_preset(w, attr(n, "preset"), params);
    } catch (const std::invalid_argument& e) {
      src.fail(n, e.what());
    }
  }
  for (const pugi::xml_attribute& a : n.attributes())
    if (std::none_of(own.begin(), own.end(), [&](const char* o) { return std::string(o) == a.name(); }))
      set_attribute(src, n, w, a.name(), a.name());
  if (has_attr(n, "solver")) {
    // direct / iterative everywhere, or auto: by island size (direct_max_rows)
    std::string s = attr(n, "solver");
    if (s == "direct")
      w.direct_max_rows = kDirectAlways;
    else if (s == "iterative")
      w.direct_max_rows = 0;
    else if (s != "auto")
      src.fail(n, cat("<world> solver: expected auto, direct or iterative, got '", s, "'"));
  }
  if (has_attr(n, "ground")) {
    try {
      w.ground = material_by_name(attr(n, "ground"), params.materials);
    } catch (const std::invalid_argument& e) {
      src.fail(n, e.what());
    }
  }
  if (has_attr(n, "friction")) w.ground.friction = num_attr(src, n, "friction");
  if (has_attr(n, "rigid")) {
    std::string r = attr(n, "rigid");
    if (r == "merge")
      w.rigid = RigidMode::merge;
    else if (r == "fixed_joint")
      w.rigid = RigidMode::fixed_joint;
    else
      src.fail(n, cat("<world> rigid: expected merge or fixed_joint, got '", r, "'"));
  }
  if (has_attr(n, "collision")) {
    std::string c = attr(n, "collision");
    if (c == "convex")
      w.shape = CollisionShape::convex;
    else if (c == "mesh")
      w.shape = CollisionShape::mesh;
    else
      src.fail(n, cat("<world> collision: expected convex or mesh, got '", c, "'"));
  }
}

// <comm>: every field of CommConfig by its name, and USSR's shorter names for two of them
void read_comm(const XmlSource& src, const pugi::xml_node& n, CommConfig& c) {
  static const std::vector<std::pair<std::string, std::string>> alias = {{"ir_cone", "ir_cone_deg"},
                                                                         {"tx_queue", "tx_queue_bytes"}};
  check_attributes(src, n, attribute_names("comm", {"ir_cone", "tx_queue"}));
  for (const pugi::xml_attribute& a : n.attributes()) {
    std::string field = a.name();
    for (const auto& [short_name, full] : alias)
      if (field == short_name) field = full;
    if (field == "radio")
      c.radio = parse_bool(src, n, "<comm> radio", a.value());
    else
      set_attribute(src, n, c, field, a.name());
  }
}

// controller="PROGRAM key=value ...": the first word names the program, the rest are its arguments
void split_controller(const std::string& spec, std::string& program, std::string& args) {
  std::istringstream in(spec);
  in >> program;
  std::string word;
  args.clear();
  while (in >> word) args += (args.empty() ? "" : " ") + word;
}

std::pair<int, int> parse_endpoint(const XmlSource& src, const pugi::xml_node& n, const char* which,
                                   const Model& model) {
  std::string v = attr(n, which);
  size_t colon = v.rfind(':');
  if (colon == std::string::npos)
    src.fail(n, cat("<connection> ", which, ": expected MODULE:CONNECTOR, got '", v, "'"));
  int m = model.find_module(v.substr(0, colon));
  if (m < 0) src.fail(n, cat("<connection> ", which, ": no module named '", v.substr(0, colon), "'"));
  double c = parse_number(src, n, cat("<connection> ", which, " connector"), v.substr(colon + 1));
  if (c != std::floor(c)) src.fail(n, cat("<connection> ", which, ": connector must be an integer, got '", v, "'"));
  return {m, static_cast<int>(c)};
}

// a robot resting on the ground: its modules [first, last), lowered once the terrain is known
struct Resting {
  size_t first, last;
};

void read_robot(const XmlSource& src, const pugi::xml_node& rn, Model& model, std::vector<Resting>& resting) {
  check_attributes(src, rn, {"name", "offset", "rest", "infer_connections", "controller"});
  const std::string robot_controller = attr(rn, "controller");
  std::string robot = has_attr(rn, "name") ? attr(rn, "name") : cat("robot", src.line(rn));
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  if (has_attr(rn, "offset")) {
    auto v = parse_numbers(src, rn, "<robot> offset", attr(rn, "offset"), 3);
    offset = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  if (has_attr(rn, "infer_connections"))
    model.infer_connections = parse_bool(src, rn, "<robot> infer_connections", attr(rn, "infer_connections"));
  const size_t first = model.modules.size();
  bool all_cells = true;
  for (auto n : rn.children()) {
    if (n.type() != pugi::node_element) continue;
    std::string tag = n.name();
    if (tag == "module") {
      check_attributes(src, n,
                       {"name", "type", "cell", "position", "orientation", "rotation", "joint_deg", "behaviour",
                        "labels", "pin", "controller", "ir_loss"});
      ModuleDef m;
      m.robot = robot;
      m.where = SourceRef{src.name, src.line(n)};
      m.name = has_attr(n, "name") ? attr(n, "name") : cat(robot, ".", model.modules.size() - first);
      if (has_attr(n, "type")) m.type = attr(n, "type");
      ModuleKind kind = ModuleKind::atron;
      try {
        kind = parse_module_type(m.type).kind;
      } catch (const std::invalid_argument& e) {
        src.fail(n, cat("module '", m.name, "': ", e.what()));
      }
      const bool mtran = kind == ModuleKind::mtran;
      if (has_attr(n, "cell") == has_attr(n, "position"))
        src.fail(n, cat("module '", m.name, "': give exactly one of cell=\"I J K\" or position=\"X Y Z\""));
      std::string orientation = attr(n, "orientation");
      if (has_attr(n, "cell")) {
        auto v = parse_numbers(src, n, "<module> cell", attr(n, "cell"), 3);
        std::array<int, 3> cell{};
        for (int k = 0; k < 3; ++k) {
          if (v[k] != std::floor(v[k])) src.fail(n, cat("module '", m.name, "': cell coordinates must be integers"));
          cell[k] = static_cast<int>(v[k]);
        }
        if (mtran) {
          // a cubic lattice: the cell holds the north block, the orientation says where the rest goes
          if (orientation.empty()) orientation = "+x+y";
          try {
            m.pose.pos = mtran_cell_position(cell, orientation);
          } catch (const std::invalid_argument& e) {
            src.fail(n, cat("module '", m.name, "': ", e.what()));
          }
        } else {
          try {
            std::string def = atron_cell_orientation(cell);
            if (orientation.empty()) orientation = def;
            if (atron_orientation_axis(orientation) != atron_cell_axis(cell))
              src.fail(n, cat("module '", m.name, "': orientation ", orientation, " does not fit cell (", cell[0], " ",
                              cell[1], " ", cell[2], "), whose axis is ", "xyz"[atron_cell_axis(cell)], " (use ", def,
                              " or its opposite)"));
          } catch (const std::invalid_argument& e) {
            src.fail(n, cat("module '", m.name, "': ", e.what()));
          }
          m.pose.pos = atron_cell_position(cell);
        }
      } else {
        all_cells = false;
        auto v = parse_numbers(src, n, "<module> position", attr(n, "position"), 3);
        m.pose.pos = Eigen::Vector3d(v[0], v[1], v[2]);
      }
      if (has_attr(n, "rotation")) {
        if (!orientation.empty()) src.fail(n, cat("module '", m.name, "': give orientation or rotation, not both"));
        auto q = parse_numbers(src, n, "<module> rotation (w x y z)", attr(n, "rotation"), 4);
        Eigen::Quaterniond r(q[0], q[1], q[2], q[3]);
        if (std::abs(r.norm() - 1.0) > 1e-3)
          src.fail(n, cat("module '", m.name, "': rotation is not a unit quaternion"));
        m.pose.rot = r.normalized();
      } else if (!orientation.empty()) {
        try {
          m.pose.rot = mtran ? mtran_orientation(orientation) : atron_orientation(orientation);
        } catch (const std::invalid_argument& e) {
          src.fail(n, cat("module '", m.name, "': ", e.what()));
        }
      }
      m.pose.pos += offset;
      if (has_attr(n, "joint_deg")) {
        // one angle per joint: ATRON one, M-TRAN one or two (the second defaults to 0)
        std::string text = attr(n, "joint_deg");
        std::replace(text.begin(), text.end(), ',', ' ');
        std::istringstream in(text);
        std::vector<double> v;
        for (std::string w; in >> w;) v.push_back(parse_number(src, n, "<module> joint_deg", w));
        if (v.empty() || v.size() > (mtran ? 2u : 1u))
          src.fail(n, cat("module '", m.name, "': joint_deg needs ",
                          mtran ? "1 or 2 angles (joints 0 and 1)" : "1 angle", ", got '", attr(n, "joint_deg"), "'"));
        m.joint_angle = v[0] * M_PI / 180.0;
        if (v.size() > 1) m.joint_angle_1 = v[1] * M_PI / 180.0;
      }
      m.behaviour = attr(n, "behaviour");
      m.pin = attr(n, "pin");
      split_controller(has_attr(n, "controller") ? attr(n, "controller") : robot_controller, m.controller,
                       m.controller_args);
      if (m.controller_args.size() > 127)
        src.fail(n, cat("module '", m.name, "': controller arguments are ", m.controller_args.size(),
                        " characters; at most 127 fit the hello"));
      if (has_attr(n, "ir_loss")) {
        std::istringstream in(attr(n, "ir_loss"));
        for (std::string w; in >> w;) m.ir_loss.push_back(parse_number(src, n, "<module> ir_loss", w));
      }
      std::istringstream labels(attr(n, "labels"));
      for (std::string l; labels >> l;) m.labels.push_back(l);
      if (model.find_module(m.name) >= 0) src.fail(n, cat("duplicate module name '", m.name, "'"));
      model.modules.push_back(m);
    } else if (tag == "connection") {
      check_attributes(src, n, {"from", "to"});
      if (!has_attr(n, "from") || !has_attr(n, "to"))
        src.fail(n, "<connection> needs from=\"MODULE:CONNECTOR\" and to=\"MODULE:CONNECTOR\"");
      auto a = parse_endpoint(src, n, "from", model);
      auto b = parse_endpoint(src, n, "to", model);
      model.connections.push_back(ConnectionDef{a.first, a.second, b.first, b.second, {src.name, src.line(n)}});
    } else {
      src.fail(n, cat("unknown element <", tag, "> in <robot> (expected <module> or <connection>)"));
    }
  }
  if (model.modules.size() == first) src.fail(rn, cat("robot '", robot, "' has no modules"));
  std::string rest = has_attr(rn, "rest") ? attr(rn, "rest") : (all_cells ? "ground" : "none");
  if (rest != "ground" && rest != "none") src.fail(rn, cat("<robot> rest: expected ground or none, got '", rest, "'"));
  if (rest == "ground") resting.push_back({first, model.modules.size()});
}

// rest on the ground: modules [first, last) move along z together until the lowest is 1 mm above
// z = 0 (an ATRON by its centre, one radius up; an M-TRAN by its lowest corner) or 1 mm above the
// terrain under it (by the vertices of its parts' shapes), whichever comes first
void rest_robot(Model& model, size_t first, size_t last) {
  double lift = 1e9;
  for (size_t i = first; i < last; ++i) {
    const ModuleDef& m = model.modules[i];
    ModuleSpec spec;
    try {
      spec = build_module_spec(parse_module_type(m.type, m.legacy_type, model.params));
    } catch (const std::invalid_argument&) {
      continue;  // reported with its line by validate
    }
    lift = std::min(lift, m.pose.pos.z() - rest_depth(spec, m));
    if (model.terrain.empty()) continue;
    const std::vector<Pose> frames = initial_part_frames(spec, m);
    for (size_t p = 0; p < spec.parts.size(); ++p)
      for (const Eigen::Vector3d& v : spec.parts[p].shape.points) {
        const Eigen::Vector3d w = m.pose.pos + m.pose.rot * (frames[p].pos + frames[p].rot * v);
        const double h = terrain_height(model.terrain, w.x(), w.y());
        if (h > -1e300) lift = std::min(lift, w.z() - h);
      }
  }
  for (size_t i = first; i < last; ++i) model.modules[i].pose.pos.z() += 0.001 - lift;
}

Model read_ussr(const XmlSource& src, const pugi::xml_node& root) {
  Model model;
  model.source = src.name;
  check_attributes(src, root, {"version", "name"});
  if (has_attr(root, "version") && attr(root, "version") != "1")
    src.fail(root, cat("unsupported description version '", attr(root, "version"), "' (this ussr reads version 1)"));
  bool have_world = false, have_run = false, have_comm = false, have_robot = false, have_params = false;
  bool have_terrain = false;
  std::vector<Resting> resting;
  std::vector<TerrainMaterial> ground_pieces;
  for (auto n : root.children()) {
    if (n.type() != pugi::node_element) continue;
    std::string tag = n.name();
    if (tag == "parameters") {
      // a parameter file overlaid on the calibrated ones; first, since the world, comm and module
      // types are built from it
      if (have_params) src.fail(n, "more than one <parameters>");
      if (have_world || have_comm || have_robot || have_terrain)
        src.fail(n, "<parameters> must come before <world>, <comm>, <terrain> and <robot>");
      have_params = true;
      check_attributes(src, n, {"file"});
      std::string file = attr(n, "file");
      if (file.empty()) src.fail(n, "<parameters> needs file=\"PATH.toml\"");
      std::string path = file[0] == '/' ? file : src.base_dir + "/" + file;
      if (!is_regular_file(path))
        src.fail(n, cat("<parameters> file '", file, "': cannot open ", path, " (missing, or not a regular file)"));
      model.params = load_parameters(path, model.params);
      model.params.world = model.params.world;
      model.params.comm = model.params.comm;
    } else if (tag == "world") {
      if (have_world) src.fail(n, "more than one <world>");
      have_world = true;
      read_world(src, n, model.params.world, model.params);
    } else if (tag == "run") {
      if (have_run) src.fail(n, "more than one <run>");
      have_run = true;
      check_attributes(src, n, {"duration", "seed"});
      if (has_attr(n, "duration")) model.duration = num_attr(src, n, "duration");
      if (has_attr(n, "seed")) {
        double s = num_attr(src, n, "seed");
        if (s < 0 || s != std::floor(s) || s > 9007199254740992.0)
          src.fail(n, "<run> seed: expected an integer in [0, 2^53]");
        model.seed = static_cast<std::uint64_t>(s);
      }
    } else if (tag == "robot") {
      have_robot = true;
      read_robot(src, n, model, resting);
    } else if (tag == "terrain") {
      have_terrain = true;
      read_terrain(src, n, model, ground_pieces);
    } else if (tag == "comm") {
      if (have_comm) src.fail(n, "more than one <comm>");
      have_comm = true;
      read_comm(src, n, model.params.comm);
    } else {
      src.fail(n, cat("unknown element <", tag,
                      "> in <ussr> (expected <parameters>, <world>, <comm>, <run>, <terrain> or <robot>)"));
    }
  }
  if (model.modules.empty()) src.fail(root, "the description has no <robot> with modules");
  // the whole file is read: pieces of the ground's material get it, robots rest on ground and terrain
  resolve_terrain_materials(model, ground_pieces);
  for (const Resting& r : resting) rest_robot(model, r.first, r.last);
  return model;
}

}  // namespace

Model parse_description(const std::string& text, const std::string& name, const std::string& base_dir) {
  XmlSource src{name, base_dir, &text};
  pugi::xml_document doc = parse_xml(src);
  pugi::xml_node root = doc.document_element();
  if (!root) throw DescriptionError(name, 0, "empty document");
  std::string tag = root.name();
  Model model;
  if (tag == "ussr")
    model = read_ussr(src, root);
  else if (tag == "MODULES")
    model = read_legacy_modules(src, root);
  else if (tag == "SIMULATION")
    model = read_legacy_simulation(src, root);
  else
    src.fail(root, cat("unknown root element <", tag, "> (expected <ussr>, or a USSR <MODULES> or <SIMULATION> file)"));
  validate(model);
  return model;
}

Model load_description(const std::string& path) {
  std::string text = read_file(path);
  size_t slash = path.find_last_of('/');
  std::string dir = slash == std::string::npos ? "." : path.substr(0, slash);
  return parse_description(text, path, dir);
}

}  // namespace ussr
