// SPDX-License-Identifier: MIT
// The ATRON model: two hemispheres on a continuous centre joint, eight connectors.
#include "module_spec.h"

#include <algorithm>
#include <cmath>

#include "ussr/error.h"

namespace ussr {

namespace {

// a dome over the disc of radius r in the plane z = 0, pole at z = sign * h, as a convex polyhedron
ShapeSpec make_dome(double r, double h, double sign) {
  const int seg = 16, rings = 4;
  ShapeSpec s;
  // ring k at polar angle k * (pi/2) / rings from the equator (k = 0) towards the pole
  for (int k = 0; k < rings; ++k) {
    double a = k * (M_PI / 2) / rings;
    for (int i = 0; i < seg; ++i) {
      double phi = 2 * M_PI * (i + 0.5 * (k % 2)) / seg;
      s.points.emplace_back(r * std::cos(a) * std::cos(phi), r * std::cos(a) * std::sin(phi), sign * h * std::sin(a));
    }
  }
  int pole = static_cast<int>(s.points.size());
  s.points.emplace_back(0, 0, sign * h);
  auto idx = [&](int k, int i) { return k * seg + ((i % seg) + seg) % seg; };
  // faces are written for the south dome (sign > 0) and reversed for the north one
  std::vector<std::vector<int>> faces;
  std::vector<int> base;
  for (int i = seg - 1; i >= 0; --i) base.push_back(idx(0, i));  // flat face, normal -z
  faces.push_back(base);
  for (int k = 0; k + 1 < rings; ++k) {
    for (int i = 0; i < seg; ++i) {
      // staggered rings: two triangles per segment
      if (k % 2 == 0) {
        faces.push_back({idx(k, i), idx(k, i + 1), idx(k + 1, i)});
        faces.push_back({idx(k + 1, i), idx(k, i + 1), idx(k + 1, i + 1)});
      } else {
        faces.push_back({idx(k, i), idx(k + 1, i + 1), idx(k + 1, i)});
        faces.push_back({idx(k, i), idx(k, i + 1), idx(k + 1, i + 1)});
      }
    }
  }
  for (int i = 0; i < seg; ++i) faces.push_back({idx(rings - 1, i), idx(rings - 1, i + 1), pole});
  if (sign < 0)
    for (auto& f : faces) std::reverse(f.begin(), f.end());
  s.faces = faces;
  return s;
}

PartSpec hemisphere(const char* name, double mass, double r, double h, double sign, double friction) {
  PartSpec p;
  p.name = name;
  p.mass = mass;
  p.shape = make_dome(r, h, sign);
  // solid half ellipsoid: com at 3h/8 from the flat face
  p.com = Eigen::Vector3d(0, 0, sign * 3.0 * h / 8.0);
  double ixx = mass * (r * r / 5.0 + h * h * (1.0 / 5.0 - 9.0 / 64.0));
  p.inertia = Eigen::Vector3d(ixx, ixx, 2.0 / 5.0 * mass * r * r).asDiagonal();
  p.friction_scale = friction;
  return p;
}

ModuleSpec atron_spec(const ModuleType& type) {
  const AtronParams& a = type.atron;
  ModuleSpec s;
  s.type = type;
  // north half (part 0) on local -z, south half (part 1) on local +z; the axis is local z
  s.parts.push_back(
      hemisphere("north", a.mass / 2, a.radius * a.ring_scale, a.pole_height * a.ring_scale, -1.0, a.friction_scale));
  s.parts.push_back(
      hemisphere("south", a.mass / 2, a.radius * a.south_scale, a.pole_height * a.south_scale, 1.0, a.friction_scale));
  JointSpec j;
  j.parent = 0, j.child = 1;
  j.servo = a, j.brake_torque = a.brake_torque;
  j.rigid_when_held = a.rigid_hold;
  USSR_THROW_UNLESS(a.limit_deg >= 0 && a.limit_deg <= 90, "ATRON limit_deg must be in [0, 90], got ", a.limit_deg);
  if (a.limit_deg > 0) {
    // stops around the initial angle; the world shifts them by joint_deg
    j.limited = true, j.about_home = true;
    j.lo = -a.limit_deg * M_PI / 180.0, j.hi = a.limit_deg * M_PI / 180.0;
  }
  s.joints.push_back(j);
  // connectors 0-3 north, 4-7 south at 45 degrees latitude, azimuth 45 + k*90; even = male
  const double c =
      kAtronUnit / 2;  // half the lattice unit (lattice structure, not calibrated): neighbours' connectors coincide
  const double sx[4] = {1, -1, -1, 1}, sy[4] = {1, 1, -1, -1};
  for (int i = 0; i < 8; ++i) {
    ConnectorSpec k;
    k.part = i < 4 ? 0 : 1;
    k.pos = Eigen::Vector3d(sx[i % 4] * c / std::sqrt(2.0), sy[i % 4] * c / std::sqrt(2.0), i < 4 ? -c : c);
    k.normal = k.pos.normalized();
    k.male = (i % 2) == 0;
    s.connectors.push_back(k);
  }
  s.tilt_part = 0;
  s.min_centre_distance = 0.9 * kAtronUnit * std::sqrt(2.0);
  s.rest_on_radius = true;
  s.connection = a;
  return s;
}

// turn every face of a convex polyhedron outward (counter-clockwise seen from outside)
void orient_faces(ShapeSpec& s) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& p : s.points) centre += p;
  centre /= static_cast<double>(s.points.size());
  for (auto& f : s.faces) {
    // Newell's normal, robust for polygons with nearly collinear corners
    Eigen::Vector3d n = Eigen::Vector3d::Zero(), mid = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < f.size(); ++i) {
      const Eigen::Vector3d& a = s.points[f[i]];
      const Eigen::Vector3d& b = s.points[f[(i + 1) % f.size()]];
      n += a.cross(b);
      mid += a;
    }
    mid /= static_cast<double>(f.size());
    if (n.dot(mid - centre) < 0) std::reverse(f.begin(), f.end());
  }
}

// a prism: the convex polygon (x, z) swept along y from y0 to y1
ShapeSpec prism_y(const std::vector<Eigen::Vector2d>& poly, double y0, double y1) {
  ShapeSpec s;
  const int n = static_cast<int>(poly.size());
  for (double y : {y0, y1})
    for (const auto& p : poly) s.points.emplace_back(p.x(), y, p.y());
  std::vector<int> bottom, top;
  for (int i = 0; i < n; ++i) bottom.push_back(i), top.push_back(n + i);
  // the geom's origin at the centre of the prism, well inside it
  for (const auto& p : s.points) s.origin += p;
  s.origin /= static_cast<double>(s.points.size());
  s.faces.push_back(bottom);
  s.faces.push_back(top);
  for (int i = 0; i < n; ++i) s.faces.push_back({i, (i + 1) % n, n + (i + 1) % n, n + i});
  orient_faces(s);
  return s;
}

// mass, centre of mass and inertia (about it) of a solid convex polyhedron of uniform density
void solid_mass(PartSpec& part, double mass) {
  const ShapeSpec& s = part.shape;
  double volume = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // integral of x x^T over the solid
  // tetrahedra from the origin to the triangles of each face
  for (const auto& f : s.faces)
    for (size_t i = 1; i + 1 < f.size(); ++i) {
      const Eigen::Vector3d &a = s.points[f[0]], &b = s.points[f[i]], &c = s.points[f[i + 1]];
      double v = a.dot(b.cross(c)) / 6.0;
      Eigen::Vector3d sum = a + b + c;
      volume += v;
      first += v * sum / 4.0;
      second += v / 20.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + sum * sum.transpose());
    }
  Eigen::Vector3d com = first / volume;
  Eigen::Matrix3d cov = (second - volume * com * com.transpose()) * (mass / volume);
  part.mass = mass;
  part.com = com;
  part.inertia = cov.trace() * Eigen::Matrix3d::Identity() - cov;
}

// M-TRAN III: link (part 0) between two blocks (1 north, male; 2 south, female), each block a half
// cube and a half cylinder about its joint axis; module frame: x from the north block to the south
// block, y along joint 0's axis, z = x cross y
ModuleSpec mtran_spec(const ModuleType& type) {
  const MtranParams& p = type.mtran;
  USSR_THROW_UNLESS(p.size > 0 && p.axis_distance >= p.size && p.block_mass > 0 && p.link_mass > 0,
                    "MTRAN needs size > 0, axis_distance >= size and positive masses");
  USSR_THROW_UNLESS(p.limit_deg > 0 && p.limit_deg <= 90, "MTRAN limit_deg must be in (0, 90], got ", p.limit_deg);
  USSR_THROW_UNLESS(p.cylinder_facets >= 2, "MTRAN cylinder_facets must be at least 2");
  const double r = p.size / 2, h = p.axis_distance / 2;
  ModuleSpec s;
  s.type = type;
  PartSpec link;
  link.name = "link";
  // a bar between the axes, thin across them (USSR: 65 x 16 x 16 mm)
  const double t = p.size / 8;
  // link_block_inertia: its mass spread like a solid between the axes, as wide as the blocks (the
  // bar's own roll inertia is some 150 times smaller than a block's, which stalls QuickStep)
  const double w = p.link_block_inertia ? r : t;
  link.shape = prism_y({{-h, -w}, {h, -w}, {h, w}, {-h, w}}, -w, w);
  solid_mass(link, p.link_mass);
  link.shape = prism_y({{-h, -t}, {h, -t}, {h, t}, {-h, t}}, -t, t);
  s.parts.push_back(link);
  for (int side : {-1, 1}) {
    // cross-section in (x, z): the half square on the outer side of the axis, the half disc towards
    // the link
    const double ax = side * h;
    std::vector<Eigen::Vector2d> poly;
    poly.emplace_back(ax + side * r, -r);
    for (int k = 0; k <= p.cylinder_facets; ++k) {
      double phi = M_PI * k / p.cylinder_facets;
      poly.emplace_back(ax - side * r * std::sin(phi), -r * std::cos(phi));
    }
    poly.emplace_back(ax + side * r, r);
    PartSpec block;
    block.name = side < 0 ? "north" : "south";
    block.shape = prism_y(poly, -r, r);
    solid_mass(block, p.block_mass);
    s.parts.push_back(block);
    // joint: the link is the parent; a positive angle turns the block's end face towards +z
    JointSpec j;
    j.parent = 0, j.child = side < 0 ? 1 : 2;
    j.anchor = Eigen::Vector3d(ax, 0, 0);
    j.axis = Eigen::Vector3d(0, side < 0 ? 1 : -1, 0);
    j.ref = Eigen::Vector3d::UnitX();
    j.limited = true;
    j.lo = -p.limit_deg * M_PI / 180.0, j.hi = p.limit_deg * M_PI / 180.0;
    j.servo = p, j.brake_torque = p.max_torque;
    j.rigid_when_held = p.rigid_hold;
    s.joints.push_back(j);
  }
  // connectors 0-2 on the north block (male), 3-5 on the south block (female): end face, then the
  // side faces at -y and +y (the faces across the joint axis)
  for (int side : {-1, 1}) {
    const double ax = side * h;
    const Eigen::Vector3d pos[3] = {{ax + side * r, 0, 0}, {ax, -r, 0}, {ax, r, 0}};
    const Eigen::Vector3d normal[3] = {{static_cast<double>(side), 0, 0}, {0, -1, 0}, {0, 1, 0}};
    for (int k = 0; k < 3; ++k) {
      ConnectorSpec c;
      c.part = side < 0 ? 1 : 2;
      c.pos = pos[k], c.normal = normal[k];
      c.male = side < 0;
      s.connectors.push_back(c);
    }
  }
  s.tilt_part = 0;
  s.overlap_points = {Eigen::Vector3d(-h, 0, 0), Eigen::Vector3d(h, 0, 0)};
  s.min_centre_distance = 0.9 * p.size;
  s.connection = p;
  return s;
}

}  // namespace

ModuleSpec build_module_spec(const ModuleType& type) {
  switch (type.kind) {
    case ModuleKind::atron:
      return atron_spec(type);
    case ModuleKind::mtran:
      return mtran_spec(type);
  }
  return atron_spec(type);
}

double initial_joint_angle(const ModuleDef& def, int j) {
  return j == 0 ? def.joint_angle : j == 1 ? def.joint_angle_1 : 0.0;
}

std::vector<Pose> initial_part_frames(const ModuleSpec& spec, const ModuleDef& def) {
  std::vector<Pose> local(spec.parts.size());
  for (size_t j = 0; j < spec.joints.size(); ++j) {
    const JointSpec& js = spec.joints[j];
    const Pose& parent = local[js.parent];
    Eigen::Quaterniond r(Eigen::AngleAxisd(initial_joint_angle(def, static_cast<int>(j)), js.axis));
    local[js.child].rot = parent.rot * r;
    local[js.child].pos = parent.pos + parent.rot * (js.anchor - r * js.anchor);
  }
  return local;
}

int part_index(const ModuleSpec& spec, const std::string& name) {
  for (size_t p = 0; p < spec.parts.size(); ++p)
    if (spec.parts[p].name == name) return static_cast<int>(p);
  return -1;
}

double rest_depth(const ModuleSpec& spec, const ModuleDef& def) {
  if (spec.rest_on_radius) return spec.type.atron.radius;
  std::vector<Pose> local = initial_part_frames(spec, def);
  double depth = 0;
  for (size_t p = 0; p < spec.parts.size(); ++p)
    for (const auto& v : spec.parts[p].shape.points)
      depth = std::max(depth, -(def.pose.rot * (local[p].pos + local[p].rot * v)).z());
  return depth;
}

}  // namespace ussr
