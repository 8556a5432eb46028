// SPDX-License-Identifier: MIT
// Static terrain: limits, the geometry of each piece, and height queries (no ODE types).
#pragma once
#include <Eigen/Core>
#include <vector>

#include "ussr/model.h"

namespace ussr {

/// Most samples along either side of a height field.
constexpr int kMaxHeightfieldSide = 1024;
/// Most samples of one height field (512 x 512).
constexpr int kMaxHeightfieldSamples = 512 * 512;
/// Most height field samples of one model, all its height fields together.
constexpr int kMaxTerrainSamples = 4 * kMaxHeightfieldSamples;
/// Most terrain pieces of one model (a `<steps>` element makes one per step).
constexpr int kMaxTerrainPieces = 10000;
/// Largest extent of a piece and largest height of a height field [m].
constexpr double kMaxTerrainExtent = 1000;

/// A half-space n . p <= d in some frame (n unit).
struct Plane {
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  double d = 0;
};

/// The bounding half-spaces of a box or wedge in the world frame; empty for a height field.
std::vector<Plane> terrain_planes(const TerrainPiece& piece);

/// Height of a piece's top surface above the world point (x, y) [m], or -infinity if the vertical
/// there misses it. A height field is triangulated as ODE collides it: each cell is split by the
/// diagonal from its local (+x, +y) corner to its (-x, -y) corner.
double terrain_height(const TerrainPiece& piece, double x, double y);

/// Highest top surface of any piece above (x, y) [m], or -infinity where there is none (the ground
/// plane z = 0 is not terrain).
double terrain_height(const std::vector<TerrainPiece>& terrain, double x, double y);

/// Distance along the ray from `from` in the unit direction `dir` to where it enters a box or wedge
/// [m] (0 if it starts inside), or -1 if it misses within `length` or the piece is a height field.
double terrain_ray(const TerrainPiece& piece, const Eigen::Vector3d& from, const Eigen::Vector3d& dir, double length);

/// Check the pieces of a model (finite poses, positive bounded sizes, height field shape and
/// values, friction); throws DescriptionError naming the piece's element and line.
void validate_terrain(const Model& model);

}  // namespace ussr
