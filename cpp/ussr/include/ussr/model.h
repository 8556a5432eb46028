// SPDX-License-Identifier: MIT
// The immutable description of a simulation: world settings, modules, explicit connections.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "ussr/config.h"
#include "ussr/parameters.h"

namespace ussr {

/// A rigid transform: position [m] and unit quaternion.
struct Pose {
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rot = Eigen::Quaterniond::Identity();
};

/// Where something was declared in a description file, for error messages.
struct SourceRef {
  std::string file;
  int line = 0;
};

/// One module of a robot as described (not its runtime state).
struct ModuleDef {
  std::string name;            ///< Unique within the model.
  std::string type = "ATRON";  ///< Module type string, e.g. "ATRON realistic".
  bool legacy_type = false;    ///< Type string came from a USSR file (plain "ATRON" = USSR default motor).
  std::string robot;           ///< Name of the robot block it belongs to.
  Pose pose;                   ///< Module centre in world coordinates.
  double joint_angle = 0.0;    ///< Initial angle of joint 0 [rad] (ATRON: the centre joint).
  double joint_angle_1 = 0.0;  ///< Initial angle of joint 1 [rad] (M-TRAN: the south block's joint).
  std::vector<std::string> labels;
  std::string behaviour;        ///< Built-in behaviour spec ("" = idle), e.g. "spin 1".
  std::string pin;              ///< "" or the part fixed to the world: "north" or "south".
  std::string controller;       ///< "" (none), a bundled controller name, an executable or a .c file.
  std::string controller_args;  ///< Arguments handed to the controller ("key=value ...").
  std::vector<double> ir_loss;  ///< Receive loss per IR channel (empty: CommConfig::ir_loss; one value: all).
  SourceRef where;
};

/// An explicit rigid connection between connector ca of module a and connector cb of module b.
struct ConnectionDef {
  int a = -1, ca = -1, b = -1, cb = -1;
  SourceRef where;
};

/// Shape of a static terrain piece (docs/description-format.md, "<terrain>").
enum class TerrainShape {
  box,          ///< A cuboid of extents size, centred on its pose.
  wedge,        ///< A ramp inside the box of extents size: its top face rises from the bottom edge at local -x to
                ///< the top edge at local +x, its face at +x is vertical.
  heightfield,  ///< A grid of heights over size.x() by size.y() centred on its pose; columns run along local +x,
                ///< row 0 is the local +y edge; solid down to size.z() below its lowest height.
};

/// One static piece of terrain: it collides with module parts but never moves.
struct TerrainPiece {
  TerrainShape shape = TerrainShape::box;
  std::string element;  ///< Element that made it: box, slope, steps or heightfield ("" if built in code).
  std::string name;     ///< Name given in the description ("" if none).
  Pose pose;            ///< Centre of the box or wedge; a height field's footprint centre at height 0 [m].
  Eigen::Vector3d size =
      Eigen::Vector3d::Ones();  ///< Extents along the local axes [m] (height field: x, y, thickness).
  int rows = 0, cols = 0;       ///< Height field samples along local -y and +x.
  std::vector<double> heights;  ///< Height field [rows x cols], row-major, above the pose's z [m].
  Material material;            ///< Surface against module parts (friction).
  SourceRef where;
};

/// Everything needed to build a world; plain data, cheap to copy.
struct Model {
  /// Every calibrated number it is built with: its world (params.world, with the description's
  /// <world> applied), its communication model (params.comm), its module types and materials. One
  /// copy of each, so params.set("world.dt", v) is the world's dt.
  Parameters params = default_parameters();
  std::vector<ModuleDef> modules;
  std::vector<ConnectionDef> connections;  ///< Explicit connections (made at start).
  std::vector<TerrainPiece> terrain;       ///< Static terrain on the ground (none: the plane only).
  bool infer_connections = true;           ///< Also connect coincident male/female connectors.
  double duration = 10.0;                  ///< Default run length [s].
  std::uint64_t seed = 0;                  ///< Default seed.
  std::string source;                      ///< File the model came from ("" if built in code).

  /// Index of the module with this name, or -1.
  int find_module(const std::string& name) const;
};

/// Check a model for consistency (types, unique names, overlaps, connections, pins).
/// Throws DescriptionError pointing at the offending declaration.
void validate(const Model& model);

}  // namespace ussr
