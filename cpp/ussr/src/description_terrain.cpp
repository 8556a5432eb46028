// SPDX-License-Identifier: MIT
// The <terrain> element of the ussr XML format: boxes, slopes, steps and height fields.
#include "description_terrain.h"

#include <cmath>

#include "heightfield_io.h"
#include "ussr/terrain.h"

namespace ussr {

namespace {

// the attributes every piece accepts, then its own
constexpr const char* kCommon[] = {"name", "position", "yaw_deg", "material", "friction"};

Eigen::Quaterniond yaw(double deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * M_PI / 180, Eigen::Vector3d::UnitZ()));
}

struct Reader {
  const XmlSource& src;
  const pugi::xml_node& n;
  std::string tag = n.name();

  [[noreturn]] void fail(const std::string& what) const { src.fail(n, cat("<", tag, "> ", what)); }

  double number(const char* key) const { return num_attr(src, n, key); }
  // a required positive length, at most kMaxTerrainExtent [m]
  double length(const char* key) const {
    if (!has_attr(n, key)) fail(cat("needs ", key, "=\"METRES\""));
    double v = number(key);
    if (!(v > 0 && v <= kMaxTerrainExtent))
      fail(cat(key, ": expected a length in (0, ", kMaxTerrainExtent, "] m, got '", attr(n, key), "'"));
    return v;
  }
  std::vector<double> numbers(const char* key, size_t count) const {
    if (!has_attr(n, key)) fail(cat("needs ", key, "=\"", count == 3 ? "X Y Z" : "X Y", "\""));
    return parse_numbers(src, n, cat("<", tag, "> ", key), attr(n, key), count);
  }
  Eigen::Vector3d position() const {
    auto v = numbers("position", 3);
    Eigen::Vector3d p(v[0], v[1], v[2]);
    if (p.cwiseAbs().maxCoeff() > 10000) fail("position: more than 10000 m from the origin");
    return p;
  }
  double yaw_deg() const { return has_attr(n, "yaw_deg") ? number("yaw_deg") : 0.0; }
};

}  // namespace

void read_terrain(const XmlSource& src, const pugi::xml_node& tn, Model& model, std::vector<TerrainMaterial>& pending) {
  check_attributes(src, tn, {"material", "friction"});
  // defaults for the pieces: the element's material, else the ground's (resolved once <world> is read)
  std::string base_material = attr(tn, "material");
  const bool base_friction = has_attr(tn, "friction");
  const double base_mu = base_friction ? num_attr(src, tn, "friction") : 0.0;
  for (auto n : tn.children()) {
    if (n.type() != pugi::node_element) continue;
    Reader r{src, n};
    const std::string& tag = r.tag;
    std::vector<const char*> allowed(std::begin(kCommon), std::end(kCommon));
    if (tag == "box")
      allowed.insert(allowed.end(), {"size", "rotation"});
    else if (tag == "slope")
      allowed.insert(allowed.end(), {"length", "width", "angle_deg", "height"});
    else if (tag == "steps")
      allowed.insert(allowed.end(), {"count", "rise", "run", "width"});
    else if (tag == "heightfield")
      allowed.insert(allowed.end(), {"size", "file", "heights", "height_scale", "thickness"});
    else
      src.fail(n, cat("unknown element <", tag, "> in <terrain> (expected <box>, <slope>, <steps> or <heightfield>)"));
    check_attributes(src, n, allowed);

    TerrainPiece t;
    t.element = tag;
    t.name = attr(n, "name");
    t.where = SourceRef{src.name, src.line(n)};
    // material: the piece's, else the element's, else the ground's
    TerrainMaterial m;
    const std::string material = has_attr(n, "material") ? attr(n, "material") : base_material;
    if (!material.empty()) {
      try {
        t.material = material_by_name(material, model.params.materials);
      } catch (const std::invalid_argument& e) {
        src.fail(n, cat("<", tag, "> material: ", e.what()));
      }
    } else {
      m.ground = true;
    }
    if (has_attr(n, "friction") || base_friction) {
      const double mu = has_attr(n, "friction") ? r.number("friction") : base_mu;
      if (mu < 0) r.fail(cat("friction: expected a non-negative number, got ", mu));
      m.friction_given = true, m.friction = mu;
      t.material.friction = mu;
    }
    const Eigen::Vector3d pos = r.position();
    const Eigen::Quaterniond rot = yaw(r.yaw_deg());
    const size_t first = model.terrain.size();

    if (tag == "box") {
      auto s = r.numbers("size", 3);
      for (double v : s)
        if (!(v > 0 && v <= kMaxTerrainExtent))
          r.fail(cat("size: every extent must be in (0, ", kMaxTerrainExtent, "] m, got '", attr(n, "size"), "'"));
      t.shape = TerrainShape::box;
      t.size = Eigen::Vector3d(s[0], s[1], s[2]);
      t.pose.pos = pos;
      t.pose.rot = rot;
      if (has_attr(n, "rotation")) {
        if (has_attr(n, "yaw_deg")) r.fail("give yaw_deg or rotation, not both");
        auto q = parse_numbers(src, n, "<box> rotation (w x y z)", attr(n, "rotation"), 4);
        Eigen::Quaterniond qr(q[0], q[1], q[2], q[3]);
        if (std::abs(qr.norm() - 1.0) > 1e-3) r.fail("rotation: not a unit quaternion");
        t.pose.rot = qr.normalized();
      }
      model.terrain.push_back(t);
    } else if (tag == "slope") {
      // a ramp rising along yaw from its foot edge, whose middle is at position
      const double len = r.length("length"), width = r.length("width");
      double height = 0;
      if (has_attr(n, "angle_deg") == has_attr(n, "height")) r.fail("give exactly one of angle_deg and height");
      if (has_attr(n, "angle_deg")) {
        const double a = r.number("angle_deg");
        if (!(a > 0 && a <= 80))
          r.fail(cat("angle_deg: expected an angle in (0, 80] degrees, got '", attr(n, "angle_deg"), "'"));
        height = len * std::tan(a * M_PI / 180);
        if (height > kMaxTerrainExtent) r.fail(cat("is ", height, " m high, more than ", kMaxTerrainExtent, " m"));
      } else {
        height = r.length("height");
      }
      t.shape = TerrainShape::wedge;
      t.size = Eigen::Vector3d(len, width, height);
      t.pose.rot = rot;
      t.pose.pos = pos + rot * Eigen::Vector3d(len / 2, 0, height / 2);
      model.terrain.push_back(t);
    } else if (tag == "steps") {
      // count steps rising along yaw, the first one's front edge centred on position; each a solid
      // block from the base up to its tread
      if (!has_attr(n, "count")) r.fail("needs count=\"N\"");
      const double c = r.number("count");
      if (c != std::floor(c) || c < 1 || c > 1000)
        r.fail(cat("count: expected an integer in [1, 1000], got '", attr(n, "count"), "'"));
      const int count = static_cast<int>(c);
      const double rise = r.length("rise"), run = r.length("run"), width = r.length("width");
      if (count * rise > kMaxTerrainExtent || count * run > kMaxTerrainExtent)
        r.fail(cat("are ", count * run, " m long and ", count * rise, " m high, more than ", kMaxTerrainExtent, " m"));
      if (first + count > static_cast<size_t>(kMaxTerrainPieces))
        r.fail(cat("would make the terrain more than ", kMaxTerrainPieces, " pieces"));
      t.shape = TerrainShape::box;
      t.pose.rot = rot;
      for (int k = 1; k <= count; ++k) {
        t.size = Eigen::Vector3d(run, width, k * rise);
        t.pose.pos = pos + rot * Eigen::Vector3d((k - 0.5) * run, 0, k * rise / 2);
        model.terrain.push_back(t);
      }
    } else {
      auto s = r.numbers("size", 2);
      for (double v : s)
        if (!(v > 0 && v <= kMaxTerrainExtent))
          r.fail(cat("size: both extents must be in (0, ", kMaxTerrainExtent, "] m, got '", attr(n, "size"), "'"));
      if (has_attr(n, "file") == has_attr(n, "heights"))
        r.fail("give exactly one of file=\"PATH\" (.png, .npy or .csv) and heights=\"ROW; ROW; ...\"");
      HeightGrid g;
      const std::string file = attr(n, "file");
      try {
        if (has_attr(n, "file")) {
          if (file.empty()) r.fail("file: empty path");
          g = read_height_file(file[0] == '/' ? file : src.base_dir + "/" + file);
        } else {
          g = parse_height_rows(attr(n, "heights"), false);
        }
      } catch (const std::invalid_argument& e) {
        r.fail(has_attr(n, "file") ? cat("file '", file, "': ", e.what()) : cat("heights: ", e.what()));
      }
      long long samples = static_cast<long long>(g.rows) * g.cols;
      for (const TerrainPiece& other : model.terrain) samples += static_cast<long long>(other.rows) * other.cols;
      if (samples > kMaxTerrainSamples)
        r.fail(cat("makes the height fields more than ", kMaxTerrainSamples, " samples together"));
      double scale = 1;
      if (has_attr(n, "height_scale")) {
        scale = r.number("height_scale");
        if (!(scale > 0 && scale <= kMaxTerrainExtent))
          r.fail(cat("height_scale: expected a number in (0, ", kMaxTerrainExtent, "], got '", attr(n, "height_scale"),
                     "'"));
      } else if (g.full_scale > 0) {
        r.fail(cat("file '", file, "': an image needs height_scale=\"METRES\", the height of white"));
      }
      const double full = g.full_scale > 0 ? g.full_scale : 1;
      t.shape = TerrainShape::heightfield;
      t.rows = g.rows, t.cols = g.cols;
      t.heights.resize(g.values.size());
      for (size_t i = 0; i < g.values.size(); ++i) {
        t.heights[i] = g.values[i] / full * scale;
        if (!(std::abs(t.heights[i]) <= kMaxTerrainExtent))
          r.fail(cat(has_attr(n, "file") ? "file" : "heights", ": height ", t.heights[i], " m at row ", i / g.cols,
                     ", column ", i % g.cols, " is more than ", kMaxTerrainExtent, " m"));
      }
      const double thickness = has_attr(n, "thickness") ? r.length("thickness") : 0.1;
      t.size = Eigen::Vector3d(s[0], s[1], thickness);
      t.pose.pos = pos;
      t.pose.rot = rot;
      model.terrain.push_back(t);
    }
    for (size_t k = first; k < model.terrain.size(); ++k) {
      m.piece = k;
      pending.push_back(m);
    }
  }
}

void resolve_terrain_materials(Model& model, const std::vector<TerrainMaterial>& pending) {
  for (const TerrainMaterial& m : pending) {
    if (!m.ground) continue;
    TerrainPiece& t = model.terrain[m.piece];
    t.material = model.params.world.ground;
    if (m.friction_given) t.material.friction = m.friction;
  }
}

}  // namespace ussr
