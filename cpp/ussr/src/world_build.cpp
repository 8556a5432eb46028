// SPDX-License-Identifier: MIT
// Building and destroying a World: ODE world, parts and their geoms, initial connections.
#include <ode/ode.h>

#include <algorithm>
#include <map>

#include "near_pairs.h"
#include "world_impl.h"

namespace ussr {

using Eigen::Vector3d;

World::Impl::Impl(const Model& m) : model(m) {}

World::Impl::~Impl() {
  // a destructor must not throw: ODE's errors are exceptions here (ode_guard.cpp)
  try {
    destroy();
  } catch (...) {}
}

void World::Impl::destroy() {
  if (!world) return;
  if (contacts) dJointGroupDestroy(contacts);
  // a step that failed inside collision leaves the space locked, and ODE refuses to destroy a locked
  // space: its geoms are then left (a leak of one failed world) rather than the process aborted
  if (space && !broken) dSpaceDestroy(space);  // destroys the geoms it holds
  destroy_terrain();
  for (auto& [key, s] : shapes)
    if (s->mesh) dGeomTriMeshDataDestroy(s->mesh);
  shapes.clear();
  dWorldDestroy(world);  // destroys bodies and joints
  world = nullptr, space = nullptr, contacts = nullptr;
  parts.clear(), clusters.clear(), modules.clear(), links.clear(), hinges.clear(), pins.clear(), pushes.clear();
}

void World::Impl::build(std::uint64_t s) {
  destroy();
  seed = s;
  time = 0;
  stats = WorldStats{};
  timings = StepTimings{};
  frame_interval = 0, frames = Frames{};
  broken = false;
  rand_state = static_cast<unsigned long>(s ^ (s >> 32));
  const WorldConfig& wc = model.params.world;

  world = dWorldCreate();
  dWorldSetGravity(world, 0, 0, -wc.gravity);
  dWorldSetERP(world, wc.erp);
  dWorldSetCFM(world, wc.cfm);
  dWorldSetQuickStepNumIterations(world, wc.solver_iterations);
  dWorldSetQuickStepW(world, wc.solver_sor);
  dWorldSetLinearDamping(world, wc.linear_damping);
  dWorldSetAngularDamping(world, wc.angular_damping);
  dWorldSetContactSurfaceLayer(world, wc.contact_surface_layer);
  space = dHashSpaceCreate(nullptr);
  contacts = dJointGroupCreate(0);
  ground = dCreatePlane(space, 0, 0, 1, 0);
  dGeomSetData(ground, nullptr);
  build_terrain();

  // modules and their parts at their initial poses
  const int nm = static_cast<int>(model.modules.size());
  modules.resize(nm);
  // one spec per module type, built once: a large robot has thousands of modules of a few types
  std::map<std::pair<std::string, bool>, ModuleSpec> specs;
  for (int m = 0; m < nm; ++m) {
    const ModuleDef& def = model.modules[m];
    ModuleRt& mod = modules[m];
    auto type = specs.find(std::pair{def.type, def.legacy_type});
    if (type == specs.end())
      type = specs
                 .emplace(std::pair{def.type, def.legacy_type},
                          build_module_spec(parse_module_type(def.type, def.legacy_type, model.params)))
                 .first;
    mod.spec = type->second;
    // ranges given around the initial angle (ATRON limited) become absolute
    for (size_t j = 0; j < mod.spec.joints.size(); ++j) {
      JointSpec& js = mod.spec.joints[j];
      if (!js.limited || !js.about_home) continue;
      double home = wrap_pi(initial_joint_angle(def, static_cast<int>(j)));
      js.lo += home, js.hi += home, js.about_home = false;
    }
    mod.behaviour = parse_behaviour(def.behaviour);
    mod.first_part = static_cast<int>(parts.size());
    const ModuleSpec& spec = mod.spec;
    const std::vector<Pose> local = initial_part_frames(spec, def);  // part frames in the module frame
    for (size_t p = 0; p < spec.parts.size(); ++p) {
      PartRt part;
      part.module = m;
      part.index = static_cast<int>(p);
      part.world.rot = (def.pose.rot * local[p].rot).normalized();
      part.world.pos = def.pose.pos + def.pose.rot * local[p].pos;
      parts.push_back(std::move(part));
    }
    mod.joints.resize(spec.joints.size());
    for (size_t j = 0; j < spec.joints.size(); ++j)
      mod.joints[j].target = wrap_pi(initial_joint_angle(def, static_cast<int>(j)));
    mod.connectors.resize(spec.connectors.size());
    if (!def.pin.empty()) pins.push_back(PinRt{mod.first_part + part_index(spec, def.pin)});
  }
  for (auto& p : parts) make_geom(p);
  neighbours.assign(nm, {});

  // initial connections: explicit ones, then coincident male/female pairs
  for (const auto& c : model.connections) add_link(c.a, c.ca, c.b, c.cb);
  if (model.infer_connections) infer_links();

  // one body per part, then merge what is rigidly connected
  for (size_t p = 0; p < parts.size(); ++p) {
    parts[p].vel.setZero();
    parts[p].omega.setZero();
  }
  recluster();
  stats.reclusters = 0;
  refresh_views();
}

void World::Impl::make_geom(PartRt& part) {
  const PartSpec& ps = modules[part.module].spec.parts[part.index];
  const ShapeSpec& sh = ps.shape;
  const ModuleDef& def = model.modules[part.module];
  std::unique_ptr<ShapeData>& data = shapes[{def.type, def.legacy_type, part.index}];
  const bool convex = model.params.world.shape == CollisionShape::convex;
  if (!data) {
    data = std::make_unique<ShapeData>();
    ShapeData& d = *data;
    // vertices relative to the geom's origin (make_cluster places the geom there)
    for (const auto& pt : sh.points) {
      const Vector3d q = pt - sh.origin;
      d.points.insert(d.points.end(), {q.x(), q.y(), q.z()});
      d.radius = std::max(d.radius, q.norm());
    }
    if (convex) {
      for (const auto& f : sh.faces) {
        Vector3d a = sh.points[f[0]] - sh.origin, b = sh.points[f[1]] - sh.origin, c = sh.points[f[2]] - sh.origin;
        Vector3d n = (b - a).cross(c - a).normalized();
        d.planes.insert(d.planes.end(), {n.x(), n.y(), n.z(), n.dot(a)});
        d.polygons.push_back(static_cast<unsigned>(f.size()));
        for (int i : f) d.polygons.push_back(static_cast<unsigned>(i));
      }
    } else {
      for (const auto& f : sh.faces)
        for (size_t i = 1; i + 1 < f.size(); ++i) d.triangles.insert(d.triangles.end(), {f[0], f[i], f[i + 1]});
      d.mesh = dGeomTriMeshDataCreate();
      dGeomTriMeshDataBuildDouble(d.mesh, d.points.data(), 3 * sizeof(double), static_cast<int>(sh.points.size()),
                                  d.triangles.data(), static_cast<int>(d.triangles.size()), 3 * sizeof(int));
    }
  }
  ShapeData& d = *data;
  part.shape = &d;
  if (convex)
    part.geom = dCreateConvex(space, d.planes.data(), static_cast<unsigned>(sh.faces.size()), d.points.data(),
                              static_cast<unsigned>(sh.points.size()), d.polygons.data());
  else
    part.geom = dCreateTriMesh(space, d.mesh, nullptr, nullptr, nullptr);
  dGeomSetData(part.geom, reinterpret_cast<void*>(static_cast<intptr_t>(&part - parts.data()) + 1));
}

void World::Impl::add_link(int a, int ca, int b, int cb) {
  // keep the male side first
  if (!modules[a].spec.connectors[ca].male) std::swap(a, b), std::swap(ca, cb);
  Link l{a, ca, b, cb, nullptr};
  links.push_back(l);
  modules[a].connectors[ca].state = ConnectorState::connected;
  modules[a].connectors[ca].partner = {b, cb};
  modules[b].connectors[cb].state = ConnectorState::connected;
  modules[b].connectors[cb].partner = {a, ca};
  neighbours[a].push_back(b), neighbours[b].push_back(a);
}

void World::Impl::infer_links() {
  const int nm = static_cast<int>(modules.size());
  const WorldConfig& wc = model.params.world;
  // candidate pairs in the order of a double loop over a < b, so that links are made in that order
  std::vector<Eigen::Vector3d> centres;
  std::vector<int> owner;
  for (int m = 0; m < nm; ++m) centres.push_back(model.modules[m].pose.pos), owner.push_back(m);
  for (auto [a, b] : near_pairs(centres, owner, wc.infer_range)) {
    if ((model.modules[a].pose.pos - model.modules[b].pose.pos).norm() > wc.infer_range) continue;
    for (int ca = 0; ca < static_cast<int>(modules[a].connectors.size()); ++ca)
      for (int cb = 0; cb < static_cast<int>(modules[b].connectors.size()); ++cb) {
        if (modules[a].connectors[ca].state == ConnectorState::connected ||
            modules[b].connectors[cb].state == ConnectorState::connected)
          continue;
        if (modules[a].spec.connectors[ca].male == modules[b].spec.connectors[cb].male) continue;
        if ((connector_world(a, ca) - connector_world(b, cb)).norm() < wc.infer_tolerance) add_link(a, ca, b, cb);
      }
  }
}

bool World::Impl::latched(int a, int b) const {
  const std::vector<int>& n = neighbours[a];  // at most one entry per connector
  return std::find(n.begin(), n.end(), b) != n.end();
}

}  // namespace ussr
