// SPDX-License-Identifier: MIT
// Queries on the current state: part poses, joint angles and speeds, views, proximity, state hash.
#include <ode/ode.h>

#include <algorithm>
#include <cmath>

#include "collision.h"
#include "ussr/error.h"
#include "world_impl.h"

namespace ussr {

namespace {

void hash_bytes(std::uint64_t& h, const void* data, size_t n) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
}
void hash_double(std::uint64_t& h, double v) {
  if (v == 0) v = 0;  // fold -0 into +0
  hash_bytes(h, &v, sizeof v);
}

struct RayQuery {
  const World::Impl* impl;
  int module;
  double best;
};
}  // namespace

using Eigen::Quaterniond;
using Eigen::Vector3d;

Pose World::Impl::part_world(int p) const {
  const PartRt& part = parts[p];
  dBodyID b = clusters[part.cluster].body;
  Quaterniond br = q4(dBodyGetQuaternion(b));
  Pose out;
  out.rot = (br * part.offset.rot).normalized();
  out.pos = v3(dBodyGetPosition(b)) + br * part.offset.pos;
  return out;
}

double World::Impl::joint_angle(int m, int j) const {
  const ModuleRt& mod = modules[m];
  const JointSpec& js = mod.spec.joints[j];
  Quaterniond rp = parts[mod.first_part + js.parent].world.rot;
  Quaterniond rc = parts[mod.first_part + js.child].world.rot;
  Vector3d a = rp * js.axis, p = rp * js.ref, c = rc * js.ref;
  return std::atan2(p.cross(c).dot(a), p.dot(c));
}

double World::Impl::joint_speed(int m, int j) const {
  const ModuleRt& mod = modules[m];
  const JointSpec& js = mod.spec.joints[j];
  const PartRt& parent = parts[mod.first_part + js.parent];
  const PartRt& child = parts[mod.first_part + js.child];
  if (parent.cluster == child.cluster) return 0.0;
  Vector3d wp = v3(dBodyGetAngularVel(clusters[parent.cluster].body));
  Vector3d wc = v3(dBodyGetAngularVel(clusters[child.cluster].body));
  return (wc - wp).dot(parent.world.rot * js.axis);
}

void World::Impl::refresh_poses() {
  for (size_t p = 0; p < parts.size(); ++p) parts[p].world = part_world(static_cast<int>(p));
}

// part poses are current (refreshed by every physics step and by build)
void World::Impl::refresh_views() {
  const size_t np = parts.size();
  view_part_pos.resize(np * 3);
  view_part_quat.resize(np * 4);
  for (size_t p = 0; p < np; ++p) {
    const Pose& w = parts[p].world;
    std::copy(w.pos.data(), w.pos.data() + 3, &view_part_pos[3 * p]);
    view_part_quat[4 * p] = w.rot.w(), view_part_quat[4 * p + 1] = w.rot.x();
    view_part_quat[4 * p + 2] = w.rot.y(), view_part_quat[4 * p + 3] = w.rot.z();
  }
  view_module_pos.resize(modules.size() * 3);
  view_joint_angle.clear();
  for (size_t m = 0; m < modules.size(); ++m) {
    const Vector3d c = parts[modules[m].first_part].world.pos;
    std::copy(c.data(), c.data() + 3, &view_module_pos[3 * m]);
    for (size_t j = 0; j < modules[m].joints.size(); ++j)
      view_joint_angle.push_back(joint_angle(static_cast<int>(m), static_cast<int>(j)));
  }
}

Eigen::Vector3d World::module_velocity(int m) const {
  USSR_CHECK_INDEX(m, num_modules(), "module");
  const PartRt& p = impl_->parts[impl_->modules[m].first_part];
  dVector3 v;
  Eigen::Vector3d c = p.world.pos;
  dBodyGetPointVel(impl_->clusters[p.cluster].body, c.x(), c.y(), c.z(), v);
  return v3(v);
}

Eigen::Vector3d World::center_of_mass() const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double mass = 0;
  for (const auto& p : impl_->parts) {
    const PartSpec& ps = impl_->modules[p.module].spec.parts[p.index];
    sum += ps.mass * (p.world.pos + p.world.rot * ps.com);
    mass += ps.mass;
  }
  return mass > 0 ? Eigen::Vector3d(sum / mass) : sum;
}

Eigen::Vector3d World::center_of_mass(const std::vector<int>& modules) const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double mass = 0;
  for (int m : modules) {
    USSR_CHECK_INDEX(m, num_modules(), "module");
    const ModuleRt& mod = impl_->modules[m];
    for (int k = 0; k < num_parts(m); ++k) {
      const PartSpec& ps = mod.spec.parts[k];
      const Pose pose = part_pose(m, k);
      sum += ps.mass * (pose.pos + pose.rot * ps.com);
      mass += ps.mass;
    }
  }
  return mass > 0 ? Eigen::Vector3d(sum / mass) : sum;
}

double World::total_mass() const {
  double mass = 0;
  for (const auto& p : impl_->parts) mass += impl_->modules[p.module].spec.parts[p.index].mass;
  return mass;
}

Eigen::Vector3d World::tilt(int m) const {
  USSR_CHECK_INDEX(m, num_modules(), "module");
  const ModuleRt& mod = impl_->modules[m];
  Eigen::Matrix3d r = impl_->parts[mod.first_part + mod.spec.tilt_part].world.rot.toRotationMatrix();
  Eigen::Vector3d out;
  for (int k = 0; k < 3; ++k) out[k] = std::asin(std::clamp(r(2, k), -1.0, 1.0)) * 180.0 / M_PI;
  return out;
}

PartShape World::part_shape(int m, int p) const {
  USSR_CHECK_INDEX(p, num_parts(m), "part");
  const PartSpec& part = impl_->modules[m].spec.parts[p];
  return PartShape{part.name, part.shape.points, part.shape.faces};
}

double World::proximity(int m, int c, double range) const {
  USSR_CHECK_INDEX(c, num_connectors(m), "connector");
  USSR_THROW_UNLESS(range > 0 && std::isfinite(range), "proximity range must be positive, got ", range);
  // the ray starts inside the module (whose own parts are ignored), so a surface touching the
  // connector is seen at distance 0 rather than from inside
  const double back = impl_->model.params.world.proximity_backoff;
  const Vector3d n = impl_->connector_normal_world(m, c), p = impl_->connector_world(m, c) - back * n;
  dGeomID ray = dCreateRay(nullptr, range + back);
  dGeomRaySet(ray, p.x(), p.y(), p.z(), n.x(), n.y(), n.z());
  RayQuery q{impl_.get(), m, -1};
  // the ray against every geom in the space; the module's own parts do not count
  dSpaceCollide2(ray, reinterpret_cast<dGeomID>(impl_->space), &q, [](void* data, dGeomID a, dGeomID b) {
    auto* query = static_cast<RayQuery*>(data);
    dGeomID other = dGeomGetClass(a) == dRayClass ? b : a;
    intptr_t i = reinterpret_cast<intptr_t>(dGeomGetData(other)) - 1;
    if (i >= 0 && query->impl->parts[i].module == query->module) return;
    // boxes and wedges exactly (ODE's ray test misses turned convex geoms); height fields by ODE
    const int piece = terrain_of(dGeomGetData(other));
    if (piece >= 0 && query->impl->model.terrain[piece].shape != TerrainShape::heightfield) {
      dVector3 from, dir;
      dGeomRayGet(a == other ? b : a, from, dir);
      const double d =
          terrain_ray(query->impl->model.terrain[piece], v3(from), v3(dir), dGeomRayGetLength(a == other ? b : a));
      if (d >= 0 && (query->best < 0 || d < query->best)) query->best = d;
      return;
    }
    dContactGeom hit[4];
    int k = dCollide(a, b, 4, hit, sizeof(dContactGeom));
    for (int h = 0; h < k; ++h)
      if (query->best < 0 || hit[h].depth < query->best) query->best = hit[h].depth;
  });
  dGeomDestroy(ray);
  return q.best < 0 ? -1.0 : std::max(0.0, q.best - back);
}

std::uint64_t World::state_hash() const {
  std::uint64_t h = 14695981039346656037ull;
  hash_double(h, impl_->time);
  for (const auto& p : impl_->parts) {
    dBodyID b = impl_->clusters[p.cluster].body;
    for (int i = 0; i < 3; ++i) hash_double(h, p.world.pos[i]);
    for (double q : {p.world.rot.w(), p.world.rot.x(), p.world.rot.y(), p.world.rot.z()}) hash_double(h, q);
    const dReal* v = dBodyGetLinearVel(b);
    const dReal* w = dBodyGetAngularVel(b);
    for (int i = 0; i < 3; ++i) hash_double(h, v[i]), hash_double(h, w[i]);
  }
  return h;
}

}  // namespace ussr
