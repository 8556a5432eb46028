// SPDX-License-Identifier: MIT
// Static terrain on ODE: one geom per piece (box, convex wedge, height field) in the world's space,
// and the contacts of module parts with boxes and wedges (used by collision.cpp).
#include <ode/ode.h>

#include <algorithm>

#include "collision.h"
#include "world_impl.h"

namespace ussr {

using Eigen::Vector3d;

namespace {

void place(dGeomID g, const Vector3d& pos, const Eigen::Quaterniond& rot) {
  dQuaternion q = {rot.w(), rot.x(), rot.y(), rot.z()};
  dGeomSetPosition(g, pos.x(), pos.y(), pos.z());
  dGeomSetQuaternion(g, q);
}

}  // namespace

void World::Impl::build_terrain() {
  terrain.clear();
  terrain.resize(model.terrain.size());  // never resized again: ODE keeps pointers into the wedges' arrays
  for (size_t k = 0; k < model.terrain.size(); ++k) {
    const TerrainPiece& t = model.terrain[k];
    TerrainRt& rt = terrain[k];
    const Vector3d h = t.size / 2;
    if (t.shape == TerrainShape::box) {
      rt.geom = dCreateBox(space, t.size.x(), t.size.y(), t.size.z());
      place(rt.geom, t.pose.pos, t.pose.rot);
    } else if (t.shape == TerrainShape::wedge) {
      // a convex polyhedron about its centroid (ODE's convex needs its origin inside): the bottom
      // rectangle and the top edge at +x; faces counter-clockwise seen from outside
      const Vector3d c(h.x() / 3, 0, -h.z() / 3);
      const Vector3d v[6] = {{-h.x(), -h.y(), -h.z()}, {h.x(), -h.y(), -h.z()}, {h.x(), h.y(), -h.z()},
                             {-h.x(), h.y(), -h.z()},  {h.x(), -h.y(), h.z()},  {h.x(), h.y(), h.z()}};
      const std::vector<std::vector<unsigned>> faces = {{0, 3, 2, 1}, {1, 2, 5, 4}, {0, 1, 4}, {3, 5, 2}, {0, 4, 5, 3}};
      for (const Vector3d& p : v) rt.points.insert(rt.points.end(), {p.x() - c.x(), p.y() - c.y(), p.z() - c.z()});
      for (const auto& f : faces) {
        const Vector3d a = v[f[0]] - c, b = v[f[1]] - c, d = v[f[2]] - c;
        const Vector3d n = (b - a).cross(d - a).normalized();
        rt.convex_planes.insert(rt.convex_planes.end(), {n.x(), n.y(), n.z(), n.dot(a)});
        rt.polygons.push_back(static_cast<unsigned>(f.size()));
        rt.polygons.insert(rt.polygons.end(), f.begin(), f.end());
      }
      rt.geom = dCreateConvex(space, rt.convex_planes.data(), static_cast<unsigned>(faces.size()), rt.points.data(), 6,
                              rt.polygons.data());
      place(rt.geom, t.pose.pos + t.pose.rot * c, t.pose.rot);
    } else {
      // ODE's height field has y up and its rows along +z: turned +90 degrees about x, rows run along -y
      rt.heightfield = dGeomHeightfieldDataCreate();
      dGeomHeightfieldDataBuildDouble(rt.heightfield, t.heights.data(), 1, t.size.x(), t.size.y(), t.cols, t.rows, 1.0,
                                      0.0, t.size.z(), 0);
      const auto [lo, hi] = std::minmax_element(t.heights.begin(), t.heights.end());
      dGeomHeightfieldDataSetBounds(rt.heightfield, *lo, *hi);
      rt.geom = dCreateHeightfield(space, rt.heightfield, 1);
      place(rt.geom, t.pose.pos, t.pose.rot * Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitX())));
    }
    rt.planes = terrain_planes(t);
    dGeomSetData(rt.geom, terrain_geom_data(static_cast<int>(k)));
  }
}

void World::Impl::destroy_terrain() {
  // after the space (and with it the geoms); a broken world keeps its space, so its data stays too
  if (!broken)
    for (TerrainRt& rt : terrain)
      if (rt.heightfield) dGeomHeightfieldDataDestroy(rt.heightfield);
  terrain.clear();
}

// Like ODE's convex-plane contacts with the ground: every vertex of the part inside the box or
// wedge is a contact, pushed out through the nearest face, the deepest `max` of them kept. ODE's
// own convex-box and convex-convex tests give a single contact, on which a flat face rocks.
int World::Impl::terrain_contacts(int piece, const PartRt& part, dContact* out, int max) const {
  const TerrainRt& rt = terrain[piece];
  if (rt.planes.empty() || !part.shape) return 0;
  const dReal* p = dGeomGetPosition(part.geom);
  const dReal* r = dGeomGetRotation(part.geom);  // 3 x 4, row-major
  // a part whose bounding sphere lies outside a face has no vertex inside
  for (const Plane& pl : rt.planes)
    if (pl.n.dot(v3(p)) - pl.d > part.shape->radius) return 0;
  const std::vector<double>& pts = part.shape->points;
  int n = 0;
  for (size_t i = 0; i + 2 < pts.size(); i += 3) {
    const Vector3d w(r[0] * pts[i] + r[1] * pts[i + 1] + r[2] * pts[i + 2] + p[0],
                     r[4] * pts[i] + r[5] * pts[i + 1] + r[6] * pts[i + 2] + p[1],
                     r[8] * pts[i] + r[9] * pts[i + 1] + r[10] * pts[i + 2] + p[2]);
    double depth = 1e300;
    const Plane* face = nullptr;
    for (const Plane& pl : rt.planes) {
      const double d = pl.d - pl.n.dot(w);
      if (d < 0) {
        face = nullptr;
        break;
      }
      if (d < depth) depth = d, face = &pl;
    }
    if (!face) continue;
    // keep the deepest max: replace the shallowest kept one when full
    int slot = n;
    if (n == max) {
      slot = 0;
      for (int k = 1; k < n; ++k)
        if (out[k].geom.depth < out[slot].geom.depth) slot = k;
      if (out[slot].geom.depth >= depth) continue;
    } else {
      ++n;
    }
    dContactGeom& g = out[slot].geom;
    g.pos[0] = w.x(), g.pos[1] = w.y(), g.pos[2] = w.z(), g.pos[3] = 0;
    g.normal[0] = face->n.x(), g.normal[1] = face->n.y(), g.normal[2] = face->n.z(), g.normal[3] = 0;
    g.depth = depth;
    g.g1 = part.geom, g.g2 = rt.geom;
    g.side1 = g.side2 = -1;
  }
  return n;
}

}  // namespace ussr
