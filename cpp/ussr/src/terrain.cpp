// SPDX-License-Identifier: MIT
// Terrain geometry without ODE: corners and half-spaces of boxes and wedges, height queries, checks.
#include "ussr/terrain.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ussr/error.h"

namespace ussr {

using Eigen::Vector3d;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMaxCoordinate = 10000;  // [m], as for module positions (model.cpp)

// half-spaces in the piece's own frame
std::vector<Plane> local_planes(const TerrainPiece& t) {
  // the top first: a point above the piece, the common case in the contact test, is out after one plane
  const Vector3d h = t.size / 2;
  std::vector<Plane> out;
  if (t.shape == TerrainShape::box)
    out.push_back({Vector3d::UnitZ(), h.z()});
  else
    out.push_back({Vector3d(-h.z(), 0, h.x()).normalized(), 0});  // the ramp: bottom edge at -x, top edge at +x
  out.insert(out.end(), {{Vector3d::UnitY(), h.y()},
                         {-Vector3d::UnitY(), h.y()},
                         {Vector3d::UnitX(), h.x()},
                         {-Vector3d::UnitZ(), h.z()}});
  if (t.shape == TerrainShape::box) out.push_back({-Vector3d::UnitX(), h.x()});
  return out;
}

}  // namespace

std::vector<Plane> terrain_planes(const TerrainPiece& t) {
  std::vector<Plane> out;
  if (t.shape == TerrainShape::heightfield) return out;
  for (const Plane& p : local_planes(t)) {
    Vector3d n = t.pose.rot * p.n;
    out.push_back({n, p.d + n.dot(t.pose.pos)});
  }
  return out;
}

double terrain_height(const TerrainPiece& t, double x, double y) {
  if (t.shape == TerrainShape::heightfield) {
    // the point in the field's frame (turned about z only), then in samples from its (-x, +y) corner
    const Vector3d l = t.pose.rot.conjugate() * Vector3d(x - t.pose.pos.x(), y - t.pose.pos.y(), 0);
    const double u = (l.x() + t.size.x() / 2) / (t.size.x() / (t.cols - 1));
    const double v = (t.size.y() / 2 - l.y()) / (t.size.y() / (t.rows - 1));
    if (!(u >= 0 && u <= t.cols - 1 && v >= 0 && v <= t.rows - 1)) return -kInf;
    const int c = std::min(static_cast<int>(u), t.cols - 2), r = std::min(static_cast<int>(v), t.rows - 2);
    const double du = u - c, dv = v - r;
    auto h = [&](int cc, int rr) { return t.heights[static_cast<size_t>(rr) * t.cols + cc]; };
    // ODE's split of a cell (dxHeightfieldData::GetHeight): the triangle at the (-x, +y) corner, or the one at (+x, -y)
    double z;
    if (du + dv <= 1) {
      const double z0 = h(c, r);
      z = z0 + (h(c + 1, r) - z0) * du + (h(c, r + 1) - z0) * dv;
    } else {
      const double z0 = h(c + 1, r + 1);
      z = z0 + (h(c + 1, r) - z0) * (1 - dv) + (h(c, r + 1) - z0) * (1 - du);
    }
    return t.pose.pos.z() + z;
  }
  // the vertical line (x, y, z) inside every half-space n . p <= d: z in [lo, hi]
  double lo = -kInf, hi = kInf;
  for (const Plane& p : terrain_planes(t)) {
    const double rest = p.d - p.n.x() * x - p.n.y() * y;
    if (std::abs(p.n.z()) < 1e-12) {
      if (rest < 0) return -kInf;
    } else if (p.n.z() > 0) {
      hi = std::min(hi, rest / p.n.z());
    } else {
      lo = std::max(lo, rest / p.n.z());
    }
  }
  return lo <= hi ? hi : -kInf;
}

double terrain_height(const std::vector<TerrainPiece>& terrain, double x, double y) {
  double best = -kInf;
  for (const TerrainPiece& t : terrain) best = std::max(best, terrain_height(t, x, y));
  return best;
}

double terrain_ray(const TerrainPiece& t, const Vector3d& from, const Vector3d& dir, double length) {
  if (t.shape == TerrainShape::heightfield) return -1;
  // clip [0, length] by every half-space: entering through the ones the ray runs against
  double enter = 0, leave = length;
  for (const Plane& p : terrain_planes(t)) {
    const double inside = p.d - p.n.dot(from), along = p.n.dot(dir);
    if (std::abs(along) < 1e-12) {
      if (inside < 0) return -1;
    } else if (along < 0) {
      enter = std::max(enter, inside / along);
    } else {
      leave = std::min(leave, inside / along);
    }
  }
  return enter <= leave ? enter : -1;
}

void validate_terrain(const Model& model) {
  const int n = static_cast<int>(model.terrain.size());
  const std::string source = model.source.empty() ? "<model>" : model.source;
  if (n > kMaxTerrainPieces)
    throw DescriptionError(source, 0,
                           cat("the terrain has ", n, " pieces, at most ", kMaxTerrainPieces, " are allowed"));
  long long samples = 0;
  for (int k = 0; k < n; ++k) {
    const TerrainPiece& t = model.terrain[k];
    std::string what = t.element.empty() ? cat("terrain piece ", k) : cat("<", t.element, ">");
    if (!t.name.empty()) what += cat(" '", t.name, "'");
    auto need = [&](bool ok, const std::string& msg) {
      if (!ok) throw DescriptionError(t.where.file.empty() ? source : t.where.file, t.where.line, cat(what, ": ", msg));
    };
    need(t.shape == TerrainShape::box || t.shape == TerrainShape::wedge || t.shape == TerrainShape::heightfield,
         "unknown shape");
    need(t.pose.pos.allFinite() && t.pose.pos.cwiseAbs().maxCoeff() <= kMaxCoordinate,
         cat("position must be finite and within ", kMaxCoordinate, " m of the origin"));
    need(t.pose.rot.coeffs().allFinite() && std::abs(t.pose.rot.norm() - 1) < 1e-6,
         "rotation is not a unit quaternion");
    need(t.size.allFinite() && t.size.minCoeff() > 0 && t.size.maxCoeff() <= kMaxTerrainExtent,
         cat("size must be positive and at most ", kMaxTerrainExtent, " m, got (", t.size.x(), ", ", t.size.y(), ", ",
             t.size.z(), ")"));
    need(std::isfinite(t.material.friction) && t.material.friction >= 0,
         cat("friction must be non-negative, got ", t.material.friction));
    if (t.shape != TerrainShape::heightfield) continue;
    need(t.rows >= 2 && t.cols >= 2 && t.rows <= kMaxHeightfieldSide && t.cols <= kMaxHeightfieldSide,
         cat("a height field needs 2 to ", kMaxHeightfieldSide, " rows and columns, got ", t.rows, " x ", t.cols));
    need(static_cast<long long>(t.rows) * t.cols <= kMaxHeightfieldSamples,
         cat("a height field has at most ", kMaxHeightfieldSamples, " samples, got ", t.rows, " x ", t.cols));
    samples += static_cast<long long>(t.rows) * t.cols;
    need(samples <= kMaxTerrainSamples,
         cat("the height fields have more than ", kMaxTerrainSamples, " samples together"));
    need(t.heights.size() == static_cast<size_t>(t.rows) * t.cols,
         cat(t.heights.size(), " heights for ", t.rows, " x ", t.cols, " samples"));
    // (the message is made only for a bad height: a field has up to 262144)
    for (double h : t.heights)
      if (!(std::isfinite(h) && std::abs(h) <= kMaxTerrainExtent))
        need(false, cat("heights must be finite and within ", kMaxTerrainExtent, " m, got ", h));
    // the height query and the drawing take a height field as level: it may only turn about z
    need((t.pose.rot * Vector3d::UnitZ()).z() > 1 - 1e-9, "a height field may only be turned about z (yaw)");
  }
}

}  // namespace ussr
