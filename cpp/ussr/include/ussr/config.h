// SPDX-License-Identifier: MIT
// Definition structs with defaults for worlds and module parameters (Box2D b2DefaultWorldDef style).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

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
  std::string name = "concrete";
  double friction = 1.0;  ///< Coulomb coefficient mu [-].
  double bounce = 0.01;   ///< Restitution [-].
};

/// Look up a ground material by USSR name (rubber, concrete, wood, ice, glass, iron, granite, default).
Material material_by_name(const std::string& name);

/// Names of the known ground materials.
std::vector<std::string> material_names();

/// Physics settings of a world; every field has the USSR default unless noted.
struct WorldConfig {
  double dt = 0.005;             ///< Physics step [s].
  int solver_iterations = 15;    ///< QuickStep iterations [-].
  double erp = 0.8;              ///< Global error reduction parameter [-].
  double cfm = 1e-4;             ///< Global constraint force mixing [-].
  double gravity = 9.82;         ///< Gravity magnitude along -z [m/s^2].
  Material ground;               ///< Ground plane at z = 0.
  double module_friction = 1.0;  ///< Friction between parts of different modules [-].
  double linear_damping = 0.0;   ///< ODE linear damping scale per step [-].
  double angular_damping = 0.0;  ///< ODE angular damping scale per step [-].
  int max_contacts = 4;          ///< Contact points per colliding geom pair [-].
  RigidMode rigid = RigidMode::merge;
  CollisionShape shape = CollisionShape::convex;
};

/// The IR and radio model (USSR's ATRON values; docs/decisions.md).
struct CommConfig {
  double ir_range = 0.05;      ///< Largest distance between facing connectors that still hear each other [m].
  double ir_cone_deg = 24.0;   ///< Full opening angle: connector normals within half of it from facing [deg].
  double baud = 19200.0;       ///< Bit rate of every channel [bit/s].
  int bits_per_byte = 10;      ///< Bits on the line per payload byte (start, 8 data, stop) [-].
  int tx_queue_bytes = 128;    ///< Transmit queue of a channel; a packet that would overflow it is dropped [bytes].
  int rx_packets = 10;         ///< Receive buffer of a channel; packets beyond it are dropped [packets].
  double ir_loss = 0.0;        ///< Default probability that a received IR packet is lost [-].
  double radio_loss = 0.0;     ///< Probability that a received radio packet is lost [-].
  bool radio = true;           ///< Modules have the broadcast radio.
};

}  // namespace ussr
