// SPDX-License-Identifier: MIT
// The ATRON model: two hemispheres on a continuous centre joint, eight connectors.
#include "module_spec.h"

#include <algorithm>
#include <cmath>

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
  s.parts.push_back(hemisphere("north", a.mass / 2, a.radius * a.ring_scale, a.pole_height * a.ring_scale, -1.0,
                               a.friction_scale));
  s.parts.push_back(hemisphere("south", a.mass / 2, a.radius * a.south_scale, a.pole_height * a.south_scale, 1.0,
                               a.friction_scale));
  JointSpec j;
  j.parent = 0, j.child = 1;
  j.max_speed = a.max_speed, j.max_torque = a.max_torque, j.brake_torque = a.brake_torque;
  j.brake_tolerance = a.brake_tolerance, j.kp = a.kp, j.hold_threshold = a.hold_threshold, j.hold_gain = a.hold_gain;
  s.joints.push_back(j);
  // connectors 0-3 north, 4-7 south at 45 degrees latitude, azimuth 45 + k*90; even = male
  const double c = 0.04;  // half the lattice unit: connectors of neighbours coincide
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
  s.connect_time = a.connect_time, s.disconnect_time = a.disconnect_time, s.connect_distance = a.connect_distance;
  s.align_force = a.align_force, s.align_capture = a.align_capture, s.align_tolerance = a.align_tolerance;
  return s;
}

}  // namespace

ModuleSpec build_module_spec(const ModuleType& type) {
  switch (type.kind) {
    case ModuleKind::atron: return atron_spec(type);
  }
  return atron_spec(type);
}

}  // namespace ussr
