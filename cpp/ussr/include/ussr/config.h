// SPDX-License-Identifier: MIT
// The settings of a world and of its communication model: plain structs whose fields are listed once in
// ussr/parameter_fields.h; their calibrated defaults come from default_world_config() and
// default_comm_config() (ussr/parameters.h), as Box2D's b2DefaultWorldDef gives a b2WorldDef's.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "ussr/parameter_fields.h"

namespace ussr {

/// How rigid connections between modules are simulated.
enum class RigidMode {
  merge,        ///< Rigidly connected parts become one ODE body with several geoms (exact, no solver rows).
  fixed_joint,  ///< One ODE body per part, connections are ODE fixed joints (soft, as in USSR).
};

/// Collision shape of curved module parts.
enum class CollisionShape {
  convex,  ///< Convex polyhedron (ODE dConvex).
  mesh,    ///< Triangle mesh of the same vertices (ODE dTriMesh).
};

/// Surface of the ground: Coulomb friction and restitution against module parts.
struct Material {
  std::string name;
  double friction{};  ///< Coulomb coefficient mu [-].
  double bounce{};    ///< Restitution [-].
};

/// Look up a ground material of default_parameters() by USSR name (rubber, concrete, wood, ice, glass,
/// iron, granite, default; any case); throws std::invalid_argument listing the names.
Material material_by_name(const std::string& name);

/// Names of the ground materials of default_parameters().
std::vector<std::string> material_names();

/// Physics settings of a world: the numeric fields of USSR_WORLD_FIELDS (ussr/parameter_fields.h, with
/// their units, ranges and docs), the ground and two choices. A value-initialised WorldConfig is all
/// zeros (not a usable world); default_world_config() gives the calibrated one
/// (calibration/parameters/world.toml).
struct WorldConfig {
  USSR_WORLD_FIELDS(USSR_DECLARE_FIELD)
  Material ground;  ///< Ground plane at z = 0.
  RigidMode rigid = RigidMode::merge;
  CollisionShape shape = CollisionShape::convex;
};

/// The IR and radio model: the fields of USSR_COMM_FIELDS (ussr/parameter_fields.h); all zeros when
/// value-initialised, default_comm_config() gives the calibrated one (calibration/parameters/world.toml).
struct CommConfig {
  USSR_COMM_FIELDS(USSR_DECLARE_FIELD)
};

}  // namespace ussr
