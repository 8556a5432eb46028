// SPDX-License-Identifier: MIT
// Internal: the runtime state behind ussr::World (ODE handles live only here and in the World's .cpp files).
#pragma once
#include <ode/ode.h>

#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "behaviour.h"
#include "module_spec.h"
#include "ode_guard.h"
#include "servo.h"
#include "ussr/terrain.h"
#include "ussr/world.h"

namespace ussr {

inline Eigen::Vector3d v3(const dReal* p) { return Eigen::Vector3d(p[0], p[1], p[2]); }
inline Eigen::Quaterniond q4(const dReal* q) { return Eigen::Quaterniond(q[0], q[1], q[2], q[3]); }

struct ShapeData;

/// One rigid part at run time.
struct PartRt {
  int module = 0, index = 0;  // owner module and part index within it
  int cluster = -1;           // body it belongs to
  Pose offset;                // part frame in the cluster body frame
  Pose world;                 // part frame in the world, refreshed after each step
  Eigen::Vector3d vel = Eigen::Vector3d::Zero(), omega = Eigen::Vector3d::Zero();  // captured before reclustering
  dGeomID geom = nullptr;
  const ShapeData* shape = nullptr;  // its vertices, for contacts with terrain (world_terrain.cpp)
};

/// Collision geometry of one part shape, shared by every part of that shape: ODE keeps pointers to
/// it, and one copy per shape instead of per part keeps a large robot's collision data in cache.
struct ShapeData {
  std::vector<double> points, planes;
  double radius = 0;  // of the points about the geom's origin [m]
  std::vector<unsigned> polygons;
  std::vector<int> triangles;
  dTriMeshDataID mesh = nullptr;
};

/// One static terrain piece at run time (world_terrain.cpp).
struct TerrainRt {
  dGeomID geom = nullptr;
  dHeightfieldDataID heightfield = nullptr;
  std::vector<Plane> planes;                  // box or wedge: its half-spaces in the world frame, for vertex contacts
  std::vector<double> points, convex_planes;  // wedge: ODE's convex keeps pointers to these
  std::vector<unsigned> polygons;
};

/// Parts rigidly joined into one ODE body.
struct Cluster {
  dBodyID body = nullptr;
  std::vector<int> parts;
};

struct ConnectorRt {
  ConnectorState state = ConnectorState::idle;
  double deadline = 0;  // [s] end of connecting / disconnecting
  std::pair<int, int> partner{-1, -1};
};

struct ModuleRt {
  ModuleSpec spec;
  int first_part = 0;
  std::vector<JointRt> joints;
  std::vector<ConnectorRt> connectors;
  Behaviour behaviour;
};

/// A latched connection; joint is set only when the two parts are separate bodies.
struct Link {
  int a, ca, b, cb;  // male side first
  dJointID joint;
};

struct HingeRt {
  dJointID joint;
  int module, joint_index;
  dJointID stops = nullptr;  // limited joints: an unpowered user-mode AMotor that carries the stops
};

/// The clusters (-1: the ground) and point count of one geom pair's contacts in this step.
struct ContactEdge {
  int a, b, n;
};

/// A push in progress (World::push).
struct PushRt {
  int module;
  Eigen::Vector3d force;
  int steps_left;
};

struct PinRt {
  int part;  // its cluster's body is made kinematic
};

struct World::Impl {
  explicit Impl(const Model& m);
  ~Impl();

  OdeLibrary ode;  // first member: ODE stays initialised while the world exists
  Model model;
  std::uint64_t seed = 0;
  unsigned long rand_state = 0;
  double time = 0;
  bool broken = false;
  WorldStats stats;
  StepTimings timings;

  dWorldID world = nullptr;
  dSpaceID space = nullptr;
  dJointGroupID contacts = nullptr;
  dGeomID ground = nullptr;
  std::vector<TerrainRt> terrain;  // one per model.terrain piece

  std::vector<ModuleRt> modules;
  std::vector<PartRt> parts;
  std::vector<Cluster> clusters;
  std::vector<Link> links;
  std::vector<HingeRt> hinges;
  std::vector<PinRt> pins;
  std::vector<PushRt> pushes;
  std::map<std::tuple<std::string, bool, int>, std::unique_ptr<ShapeData>> shapes;  // (type, legacy, part)
  std::vector<std::vector<int>> neighbours;   // per module: the modules it is latched to, once per link
  bool recluster_pending = false;             // a rigid-when-held joint started or stopped moving
  std::vector<ContactEdge> contact_edges;     // this step's contacts, for the islands (solver.cpp)
  std::vector<int> island_root, island_rows;  // solver.cpp's union-find, reused every step
  std::vector<char> island_direct;

  std::vector<double> view_part_pos, view_part_quat, view_module_pos, view_joint_angle;

  // frames kept for recordings (frames.cpp)
  int frame_interval = 0;  // steps between frames, 0: none
  std::int64_t next_frame_step = 0;
  Frames frames;
  std::vector<Connection> frame_links;  // latches at the last frame
  int frame_latch_changes = 0;          // stats.connects + stats.disconnects at the last frame

  void build(std::uint64_t seed);
  void destroy();
  void make_geom(PartRt& part);
  void build_terrain();
  void destroy_terrain();
  int terrain_contacts(int piece, const PartRt& part, dContact* out, int max) const;
  void add_link(int a, int ca, int b, int cb);
  void remove_link(int m, int c);
  void infer_links();
  bool latched(int a, int b) const;
  void capture_part_state();
  void recluster();
  Cluster make_cluster(const std::vector<int>& members);
  void rebuild_joints();
  bool held_rigid(int m, int j) const;
  void joint_commanded(int m, int j, bool was_held);

  Pose part_world(int p) const;
  double joint_angle(int m, int j) const;
  double joint_speed(int m, int j) const;
  Eigen::Vector3d connector_world(int m, int c) const;
  Eigen::Vector3d connector_normal_world(int m, int c) const;
  std::pair<int, int> nearest_partner(int m, int c) const;
  void alignment_points(int m, int c, int o, int k, Eigen::Vector3d (&a)[2], Eigen::Vector3d (&b)[2]) const;
  bool aligned(int m, int c, int o, int k) const;
  void apply_alignment(int m, int c);

  void refresh_poses();
  void refresh_views();
  void keep_frame();
  void apply_behaviours(World& w);
  void apply_motors();
  void apply_pushes();
  void update_connectors();
  void step_once(World& w);
  void solve(double dt);
  void scale_velocities();
};

}  // namespace ussr
