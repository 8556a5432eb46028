// SPDX-License-Identifier: MIT
// Internal: reading <terrain> (description_terrain.cpp) for the ussr XML reader (description.cpp).
#pragma once
#include <vector>

#include "ussr/model.h"
#include "xml_util.h"

namespace ussr {

/// A piece whose material is the ground's, known only once the whole file is read.
struct TerrainMaterial {
  size_t piece = 0;
  bool ground = false;          ///< No material named: the ground's.
  bool friction_given = false;  ///< A friction attribute replaces the material's.
  double friction = 0;
};

/// Append the pieces of a <terrain> element to model.terrain, materials named in it resolved against
/// model.params; the others are listed in pending.
void read_terrain(const XmlSource& src, const pugi::xml_node& n, Model& model, std::vector<TerrainMaterial>& pending);

/// Give the pending pieces the ground's material (model.params.world.ground) and their friction.
void resolve_terrain_materials(Model& model, const std::vector<TerrainMaterial>& pending);

}  // namespace ussr
