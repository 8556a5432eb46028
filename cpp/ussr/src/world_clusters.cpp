// SPDX-License-Identifier: MIT
// Rigid clusters: parts joined by latched connectors (merge mode) or held joints become one ODE body.
#include <ode/ode.h>

#include <numeric>

#include "world_impl.h"

namespace ussr {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

void World::Impl::capture_part_state() {
  for (auto& p : parts) {
    if (p.cluster < 0) continue;
    dBodyID b = clusters[p.cluster].body;
    Pose bp{v3(dBodyGetPosition(b)), q4(dBodyGetQuaternion(b))};
    p.world.rot = (bp.rot * p.offset.rot).normalized();
    p.world.pos = bp.pos + bp.rot * p.offset.pos;
    const PartSpec& ps = modules[p.module].spec.parts[p.index];
    Vector3d com = p.world.pos + p.world.rot * ps.com;
    dVector3 v;
    dBodyGetPointVel(b, com.x(), com.y(), com.z(), v);
    p.vel = v3(v);
    p.omega = v3(dBodyGetAngularVel(b));
  }
}

void World::Impl::recluster() {
  if (!clusters.empty()) capture_part_state();
  // union-find over parts; merge mode joins the two parts of every latched connection
  std::vector<int> root(parts.size());
  std::iota(root.begin(), root.end(), 0);
  auto find = [&](int x) {
    while (root[x] != x) x = root[x] = root[root[x]];
    return x;
  };
  if (model.params.world.rigid == RigidMode::merge)
    for (const auto& l : links) {
      int pa = modules[l.a].first_part + modules[l.a].spec.connectors[l.ca].part;
      int pb = modules[l.b].first_part + modules[l.b].spec.connectors[l.cb].part;
      root[find(pa)] = find(pb);
    }
  // a holding M-TRAN joint is rigid: its two parts are one body
  for (size_t m = 0; m < modules.size(); ++m)
    for (size_t j = 0; j < modules[m].joints.size(); ++j)
      if (held_rigid(static_cast<int>(m), static_cast<int>(j))) {
        const JointSpec& js = modules[m].spec.joints[j];
        root[find(modules[m].first_part + js.parent)] = find(modules[m].first_part + js.child);
      }
  recluster_pending = false;
  std::vector<std::vector<int>> groups;
  std::vector<int> group_of(parts.size(), -1);
  for (size_t p = 0; p < parts.size(); ++p) {
    int r = find(static_cast<int>(p));
    if (group_of[r] < 0) group_of[r] = static_cast<int>(groups.size()), groups.emplace_back();
    groups[group_of[r]].push_back(static_cast<int>(p));
  }
  // keep the bodies of unchanged clusters, build the rest
  std::vector<Cluster> next;
  std::vector<char> kept(clusters.size(), 0);
  for (auto& g : groups) {
    int found = -1;
    for (size_t c = 0; c < clusters.size(); ++c)
      if (!kept[c] && clusters[c].parts == g) found = static_cast<int>(c);
    if (found >= 0) {
      kept[found] = 1;
      next.push_back(clusters[found]);
    } else {
      next.push_back(make_cluster(g));
    }
  }
  for (size_t c = 0; c < clusters.size(); ++c)
    if (!kept[c]) dBodyDestroy(clusters[c].body);
  clusters = std::move(next);
  for (size_t c = 0; c < clusters.size(); ++c) {
    dBodySetData(clusters[c].body, reinterpret_cast<void*>(static_cast<intptr_t>(c) + 1));  // for solver.cpp
    for (int p : clusters[c].parts) parts[p].cluster = static_cast<int>(c);
  }
  rebuild_joints();
  ++stats.reclusters;
}

// an M-TRAN joint that is not moving (held, arrived, or resting at a stop) is rigid; ODE's
// iterative solver cannot make velocity motors hold in a row of parallel axes with light links
// between them (docs/decisions.md)
bool World::Impl::held_rigid(int m, int j) const {
  const JointRt& jr = modules[m].joints[j];
  if (!modules[m].spec.joints[j].rigid_when_held || jr.mode == JointMode::off) return false;
  return jr.mode == JointMode::hold || !jr.active;
}

// after a command: a rigid-when-held joint that starts or stops moving needs its bodies rebuilt
void World::Impl::joint_commanded(int m, int j, bool was_held) {
  if (held_rigid(m, j) != was_held) recluster_pending = true;
}

Cluster World::Impl::make_cluster(const std::vector<int>& members) {
  Cluster c;
  c.parts = members;
  // mass, centre of mass and momentum of the members
  double mass = 0;
  Vector3d com = Vector3d::Zero(), momentum = Vector3d::Zero();
  for (int p : members) {
    const PartSpec& ps = modules[parts[p].module].spec.parts[parts[p].index];
    mass += ps.mass;
    com += ps.mass * (parts[p].world.pos + parts[p].world.rot * ps.com);
    momentum += ps.mass * parts[p].vel;
  }
  com /= mass;
  Quaterniond rot = parts[members[0]].world.rot;
  Matrix3d Rb = rot.toRotationMatrix();
  // inertia about com in body axes, angular momentum about com in world axes
  Matrix3d inertia = Matrix3d::Zero();
  Vector3d L = Vector3d::Zero();
  for (int p : members) {
    const PartSpec& ps = modules[parts[p].module].spec.parts[parts[p].index];
    Matrix3d Rp = parts[p].world.rot.toRotationMatrix();
    Vector3d d_world = parts[p].world.pos + Rp * ps.com - com;
    Vector3d d = Rb.transpose() * d_world;
    Matrix3d Rrel = Rb.transpose() * Rp;
    inertia +=
        Rrel * ps.inertia * Rrel.transpose() + ps.mass * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose());
    L += Rp * ps.inertia * Rp.transpose() * parts[p].omega + ps.mass * d_world.cross(parts[p].vel);
  }
  Matrix3d inertia_world = Rb * inertia * Rb.transpose();
  Vector3d omega = inertia_world.ldlt().solve(L);
  Vector3d vel = momentum / mass;

  c.body = dBodyCreate(world);
  dMass dm;
  dMassSetParameters(&dm, mass, 0, 0, 0, inertia(0, 0), inertia(1, 1), inertia(2, 2), inertia(0, 1), inertia(0, 2),
                     inertia(1, 2));
  dBodySetMass(c.body, &dm);
  dBodySetPosition(c.body, com.x(), com.y(), com.z());
  dQuaternion q = {rot.w(), rot.x(), rot.y(), rot.z()};
  dBodySetQuaternion(c.body, q);
  dBodySetLinearVel(c.body, vel.x(), vel.y(), vel.z());
  dBodySetAngularVel(c.body, omega.x(), omega.y(), omega.z());
  for (int p : members) {
    PartRt& part = parts[p];
    part.offset.rot = (rot.conjugate() * part.world.rot).normalized();
    part.offset.pos = rot.conjugate() * (part.world.pos - com);
    // off its old body first: ODE 0.16 moving an offset geom straight to another body loses (leaks) the
    // geom's own pose, which it frees only when the geom leaves a body (AddressSanitizer's finding)
    dGeomSetBody(part.geom, nullptr);
    dGeomSetBody(part.geom, c.body);
    const Vector3d origin = modules[part.module].spec.parts[part.index].shape.origin;
    const Vector3d gp = origin.isZero() ? part.offset.pos : Vector3d(part.offset.pos + part.offset.rot * origin);
    dGeomSetOffsetPosition(part.geom, gp.x(), gp.y(), gp.z());
    dQuaternion oq = {part.offset.rot.w(), part.offset.rot.x(), part.offset.rot.y(), part.offset.rot.z()};
    dGeomSetOffsetQuaternion(part.geom, oq);
  }
  return c;
}

void World::Impl::rebuild_joints() {
  for (auto& h : hinges) {
    dJointDestroy(h.joint);
    if (h.stops) dJointDestroy(h.stops);
  }
  hinges.clear();
  for (auto& l : links)
    if (l.joint) dJointDestroy(l.joint), l.joint = nullptr;
  // module joints as ODE hinges with velocity motors (none if both parts share a body)
  for (size_t m = 0; m < modules.size(); ++m) {
    ModuleRt& mod = modules[m];
    for (size_t j = 0; j < mod.spec.joints.size(); ++j) {
      const JointSpec& js = mod.spec.joints[j];
      const PartRt& parent = parts[mod.first_part + js.parent];
      const PartRt& child = parts[mod.first_part + js.child];
      mod.joints[j].hinge = -1;
      if (parent.cluster == child.cluster) continue;
      Vector3d anchor = parent.world.pos + parent.world.rot * js.anchor;
      Vector3d axis = parent.world.rot * js.axis;
      dJointID h = dJointCreateHinge(world, nullptr);
      dJointAttach(h, clusters[child.cluster].body, clusters[parent.cluster].body);
      dJointSetHingeAnchor(h, anchor.x(), anchor.y(), anchor.z());
      dJointSetHingeAxis(h, axis.x(), axis.y(), axis.z());
      mod.joints[j].hinge = static_cast<int>(hinges.size());
      HingeRt hr{h, static_cast<int>(m), static_cast<int>(j)};
      if (js.limited) {
        // the stops sit on a second joint between the same bodies, so that the stop and the motor
        // are two constraints (ODE's hinge has one row for both: at a stop it replaces the motor
        // by a raw full-torque push, which throws light parts about); the AMotor is told the angle
        // from the middle of the range every step, so ODE's hinge-angle wrap at +-pi never matters
        hr.stops = dJointCreateAMotor(world, nullptr);
        dJointAttach(hr.stops, clusters[child.cluster].body, clusters[parent.cluster].body);
        dJointSetAMotorMode(hr.stops, dAMotorUser);
        dJointSetAMotorNumAxes(hr.stops, 1);
        dJointSetAMotorAxis(hr.stops, 0, 2, axis.x(), axis.y(), axis.z());
        dJointSetAMotorParam(hr.stops, dParamLoStop, -range_half(js));
        dJointSetAMotorParam(hr.stops, dParamHiStop, range_half(js));
        dJointSetAMotorAngle(hr.stops, 0, range_offset(js, joint_angle(static_cast<int>(m), static_cast<int>(j))));
      }
      hinges.push_back(hr);
    }
  }
  // latched connections as fixed joints when clusters are not merged
  for (auto& l : links) {
    int pa = modules[l.a].first_part + modules[l.a].spec.connectors[l.ca].part;
    int pb = modules[l.b].first_part + modules[l.b].spec.connectors[l.cb].part;
    if (parts[pa].cluster == parts[pb].cluster) continue;
    l.joint = dJointCreateFixed(world, nullptr);
    dJointAttach(l.joint, clusters[parts[pa].cluster].body, clusters[parts[pb].cluster].body);
    dJointSetFixed(l.joint);
  }
  // pinned parts hold their cluster to the static environment
  // (kinematic: infinite mass, so no solver rows are spent on holding it)
  for (auto& p : pins) dBodySetKinematic(clusters[parts[p.part].cluster].body);
  stats.bodies = static_cast<int>(clusters.size());
  stats.joints = static_cast<int>(hinges.size());
  for (const auto& l : links) stats.joints += l.joint ? 1 : 0;
}

}  // namespace ussr
