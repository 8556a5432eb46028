// SPDX-License-Identifier: MIT
// Internal: the geometry, mass and devices of one module type, in the module frame.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "ussr/model.h"
#include "ussr/module_types.h"

namespace ussr {

/// A convex polyhedron; faces list vertex indices counter-clockwise seen from outside.
struct ShapeSpec {
  std::vector<Eigen::Vector3d> points;  // part frame [m]
  std::vector<std::vector<int>> faces;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // where the collision geom's frame sits; ODE's convex
                                                     // needs its origin inside the solid [m]
};

/// One rigid part; its frame coincides with the module frame when every joint is at 0.
struct PartSpec {
  std::string name;
  double mass = 0;                                    // [kg]
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      // centre of mass in the part frame [m]
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about com, part axes [kg m^2]
  ShapeSpec shape;
  double friction_scale = 1.0;
};

/// A motorised revolute joint between a parent part (at home) and a child part.
struct JointSpec {
  int parent = 0, child = 1;
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();  // module frame [m]
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();   // module frame, unit
  Eigen::Vector3d ref = Eigen::Vector3d::UnitX();    // unit vector normal to axis, for the angle
  bool limited = false;
  double lo = 0, hi = 0;         // [rad] when limited, hi - lo < 2 pi
  bool about_home = false;       // lo and hi are relative to the module's initial joint angle
  JointServoParams servo;        // from the module type's parameters
  double brake_torque = 1;       // [N m]
  bool rigid_when_held = false;  // while the joint holds, its two parts are one rigid body
};

/// A connector: a point on a part with an outward normal and a sex.
struct ConnectorSpec {
  int part = 0;
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();      // module frame [m]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  // module frame, unit, outward
  bool male = false;
};

/// Everything the world needs to instantiate a module of one type.
struct ModuleSpec {
  ModuleType type;
  std::vector<PartSpec> parts;
  std::vector<JointSpec> joints;
  std::vector<ConnectorSpec> connectors;
  int tilt_part = 0;                 // part carrying the tilt sensor
  double min_centre_distance = 0.1;  // closer overlap points of two modules overlap [m]
  std::vector<Eigen::Vector3d> overlap_points{Eigen::Vector3d::Zero()};  // module frame [m]
  bool rest_on_radius = false;  // rest on the ground by the ATRON rule (centre one radius up)
  ConnectorParams connection;   // latch timing and alignment, from the type's parameters
};

/// Build the spec of a parsed module type.
ModuleSpec build_module_spec(const ModuleType& type);

/// Initial angle of joint j of a described module [rad] (joint_angle, joint_angle_1, then 0).
double initial_joint_angle(const ModuleDef& def, int j);

/// The frames of a module's parts in the module frame, each joint at its initial angle (joints
/// are listed parent before child).
std::vector<Pose> initial_part_frames(const ModuleSpec& spec, const ModuleDef& def);

/// Index of the part with this name (ATRON: north, south; M-TRAN: link, north, south), or -1.
int part_index(const ModuleSpec& spec, const std::string& name);

/// How far the module reaches below its centre at its initial pose [m]: the ATRON radius, or the
/// depth of the lowest vertex of any part.
double rest_depth(const ModuleSpec& spec, const ModuleDef& def);

}  // namespace ussr
