// SPDX-License-Identifier: MIT
// A running simulation: ODE bodies built from a Model, stepped with a fixed dt.
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ussr/model.h"
#include "ussr/module_types.h"

namespace ussr {

/// Which way a position command turns the joint.
enum class Direction { shortest, positive, negative };

/// Control mode of a joint motor.
enum class JointMode {
  hold,      ///< Zero speed with the motor's torque cap (stopped and braked).
  position,  ///< Moving to a target angle, then holding it.
  velocity,  ///< Continuous rotation at a commanded speed.
  off,       ///< Motor unpowered: the joint turns freely (a module whose controller failed).
};

/// Latch state of a connector.
enum class ConnectorState { idle, connecting, connected, disconnecting };

/// A rigid connection between two connectors.
struct Connection {
  int module_a = -1, connector_a = -1, module_b = -1, connector_b = -1;
};

/// The collision shape of one part in its part frame: a convex polyhedron (for drawing it).
struct PartShape {
  std::string name;                     ///< ATRON: north, south; M-TRAN: link, north, south.
  std::vector<Eigen::Vector3d> points;  ///< Vertices [m].
  std::vector<std::vector<int>> faces;  ///< Vertex indices of each face, counter-clockwise seen from outside.
};

/// Where a connector sits on its part, in the part frame.
struct ConnectorGeometry {
  int part = 0;                                       ///< Part of the module that carries it.
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();      ///< Position [m].
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  ///< Outward direction (unit).
  bool male = false;                                  ///< True for male (active) connectors.
};

/// A latch that closed or opened, as seen at the first kept frame after it.
struct ConnectionChange {
  double time = 0;         ///< Time of that frame [s].
  bool connected = false;  ///< True: the latch closed; false: it opened.
  Connection connection;
};

/// Copies of the state kept inside World::step for recordings; parts and joints in module order.
struct Frames {
  std::vector<double> time;                          ///< [frames] simulated time [s].
  std::vector<float> part_pos;                       ///< [frames x parts x 3] part frame positions [m].
  std::vector<float> part_quat;                      ///< [frames x parts x 4] part orientations (w, x, y, z).
  std::vector<float> joint_angle;                    ///< [frames x joints] joint angles [rad].
  std::vector<ConnectionChange> connection_changes;  ///< In time order.
};

/// Counters kept by the world (warnings are counted, not printed).
struct WorldStats {
  std::int64_t steps = 0;           ///< Physics steps since reset.
  int bodies = 0;                   ///< ODE bodies now (clusters of rigidly connected parts).
  int joints = 0;                   ///< ODE hinge, fixed and pin joints now.
  int contacts = 0;                 ///< Contact joints in the last step.
  std::int64_t contacts_total = 0;  ///< Contact joints since reset.
  std::int64_t ode_messages = 0;    ///< ODE warnings (dMessage) since reset.
  int connects = 0;                 ///< Latches closed since reset (initial ones not counted).
  int disconnects = 0;              ///< Latches opened since reset.
  int connect_failures = 0;         ///< Connect attempts that ended unaligned.
  int reclusters = 0;               ///< Times the rigid clusters were rebuilt.
  std::int64_t brake_steps = 0;     ///< Joint-steps in which a motor's braking rule engaged, since reset.
  int islands_direct = 0;           ///< Islands the direct solver solved in the last step.
  int islands_iterative = 0;        ///< Islands QuickStep solved in the last step.
  int max_island_rows = 0;          ///< Constraint rows of the largest island in the last step.
};

/// Wall time spent in World::step since reset [s], by stage (profiling; never part of the state).
struct StepTimings {
  double total = 0;      ///< Inside World::step.
  double collision = 0;  ///< dSpaceCollide and the near callback (contact generation).
  double solver = 0;     ///< Island building, ODE's steppers, velocity scaling.
  double recording = 0;  ///< Copying frames for a recording.
  // the rest of total is the core's own work: behaviours, connectors, clusters, motors, poses
};

/// The simulated world. Not copyable; one World steps at a time per process.
class World {
 public:
  /// Build the world of a model (validated first) and reset it with this seed.
  explicit World(const Model& model, std::uint64_t seed = 0);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// The model the world was built from.
  const Model& model() const;
  /// Rebuild the initial state and reseed ODE's random generator.
  void reset(std::uint64_t seed);
  /// Advance n physics steps of dt; throws PhysicsError and marks the world unusable on failure.
  void step(int n = 1);
  /// Simulated time since reset [s].
  double time() const;
  /// Physics step [s].
  double dt() const;
  /// Seed of the last reset.
  std::uint64_t seed() const;
  /// False once a step has thrown.
  bool usable() const;
  /// Counters since reset.
  WorldStats stats() const;
  /// Wall time by stage since reset (a few clock reads per step; see StepTimings).
  StepTimings timings() const;

  /// Number of modules.
  int num_modules() const;
  /// Index of the module with this name; throws std::out_of_range if absent.
  int module_index(const std::string& name) const;
  /// Name of module m.
  const std::string& module_name(int m) const;
  /// Family of module m (ATRON or M-TRAN).
  ModuleKind module_kind(int m) const;
  /// Number of rigid parts of module m (ATRON: 2 (north, south); M-TRAN: 3 (link, north block, south block)).
  int num_parts(int m) const;
  /// Pose of module m: its centre and the orientation of part 0 (M-TRAN: the link) [m].
  Pose module_pose(int m) const;
  /// World pose of part p of module m.
  Pose part_pose(int m, int p) const;
  /// Linear velocity of module m's centre [m/s].
  Eigen::Vector3d module_velocity(int m) const;
  /// Mass-weighted centre of all parts [m].
  Eigen::Vector3d center_of_mass() const;
  /// Mass-weighted centre of the parts of the given modules [m] (a robot without a module it lost).
  Eigen::Vector3d center_of_mass(const std::vector<int>& modules) const;
  /// Total mass of all modules [kg].
  double total_mass() const;

  /// Number of joints of module m (ATRON: 1; M-TRAN: 2, joint 0 turns the north block, joint 1 the south block).
  int num_joints(int m) const;
  /// Joint angle of the child part relative to the parent about the joint axis [rad], in (-pi, pi].
  double joint_angle(int m, int j = 0) const;
  /// Joint speed [rad/s].
  double joint_speed(int m, int j = 0) const;
  /// Range (lo, hi) [rad] of a limited joint, hi - lo < 2 pi (may reach past pi: compare offsets from the
  /// centre); nullopt for an unlimited joint (an ATRON's, which turns all the way round).
  std::optional<std::pair<double, double>> joint_range(int m, int j = 0) const;
  /// Current control mode of a joint.
  JointMode joint_mode(int m, int j = 0) const;
  /// True while a position or velocity command is being carried out.
  bool is_rotating(int m, int j = 0) const;
  /// Move the joint to an angle [rad] (any value, wrapped; clamped into a limited joint's range), then hold it.
  void rotate_to(int m, double angle, Direction dir = Direction::shortest, int j = 0);
  /// Rotate continuously at a fraction of the maximum speed, in [-1, 1] (a limited joint stops at the end of its
  /// range).
  void rotate_continuous(int m, double speed, int j = 0);
  /// Stop and hold the joint where it is.
  void stop(int m, int j = 0);
  /// Switch every motor of module m off, so its joints turn freely (until the next command).
  void power_off(int m);
  /// Push module m: add `force` [N, world frame] at its centre every step for `duration` [s] (at least one
  /// step), split evenly over its parts; pushes add up. For poking a module from a live view; reset clears them.
  void push(int m, const Eigen::Vector3d& force, double duration);
  /// Steps left of the pushes in progress, all modules.
  int pushes_pending() const;
  /// Tilt of module m: angle of each axis of the tilt part above the horizontal [deg], in [-90, 90].
  Eigen::Vector3d tilt(int m) const;

  /// Number of connectors of module m (ATRON: 8; M-TRAN: 6).
  int num_connectors(int m) const;
  /// True for male (active) connectors.
  bool is_male(int m, int c) const;
  /// Latch state of a connector.
  ConnectorState connector_state(int m, int c) const;
  /// True while the connector is latched.
  bool is_connected(int m, int c) const;
  /// True if connected or a compatible connector of another module is within reach.
  bool is_other_connector_nearby(int m, int c) const;
  /// Start closing a male latch (alignment for connect_time); false if female, busy or nobody in reach.
  bool connect(int m, int c);
  /// Start opening a male latch (released after disconnect_time); false if female or not connected.
  bool disconnect(int m, int c);
  /// The latched connections now.
  std::vector<Connection> connections() const;
  /// World position of a connector [m].
  Eigen::Vector3d connector_position(int m, int c) const;
  /// World direction a connector faces (unit, outward).
  Eigen::Vector3d connector_normal(int m, int c) const;
  /// Collision shape of part p of module m, in the part frame (the frame of part_pose).
  PartShape part_shape(int m, int p) const;
  /// Connector c of module m in the frame of the part that carries it.
  ConnectorGeometry connector_geometry(int m, int c) const;
  /// Distance from a connector along its normal to the nearest other surface within range [m], or -1 if none.
  double proximity(int m, int c, double range) const;

  /// Replace module m's built-in behaviour ("" = none; see docs/description-format.md).
  void set_behaviour(int m, const std::string& spec);

  /// Keep a frame of the state now and then every `interval` physics steps inside step(); 0 stops (so does reset).
  void keep_frames(int interval);
  /// The frames kept since the last call, which the world then forgets.
  Frames take_frames();

  /// FNV-1a hash of time and every part's pose and velocity bits.
  std::uint64_t state_hash() const;

  /// Flat state arrays, refreshed after every step() call; views stay valid for the World's life.
  /// Part rows are in module order, parts of a module consecutive.
  int num_parts_total() const;
  const double* part_positions() const;    ///< [parts x 3] [m]
  const double* part_quaternions() const;  ///< [parts x 4] (w, x, y, z)
  const double* module_positions() const;  ///< [modules x 3] [m]
  int num_joints_total() const;
  const double* joint_angles() const;  ///< [joints] [rad]

  struct Impl;
  /// Internal: the implementation, for the bare-ODE benchmark only.
  Impl* impl_for_bench() { return impl_.get(); }

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace ussr
