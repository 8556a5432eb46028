// SPDX-License-Identifier: MIT
// The world on ODE: the public interface and the order of one step.
#include "ussr/world.h"

#include <ode/ode.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "collision.h"
#include "ode_guard.h"
#include "ussr/error.h"
#include "world_impl.h"

namespace ussr {

namespace {
double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

// The stages of one step and their files:
//   behaviours (scripted joint commands)      world_motors.cpp
//   connector timers: latch, unlatch, align   world_latches.cpp
//   bodies rebuilt after a held joint moved   world_clusters.cpp
//   motor speeds and torques                  world_motors.cpp (servo law: servo.cpp)
//   contacts                                  collision.cpp
//   solver per island, velocity scaling       solver.cpp
//   part poses                                world_queries.cpp
// Building: world_build.cpp; frames for recordings: frames.cpp.
void World::Impl::step_once(World& w) {
  stats.contacts = 0;
  apply_behaviours(w);
  update_connectors();
  if (recluster_pending) recluster();
  apply_motors();
  apply_pushes();  // after reclustering: forces go to this step's bodies
  const double t0 = wall_seconds();
  NearData near{this, false};
  dSpaceCollide(space, &near, &near_callback);
  const double t1 = wall_seconds();
  solve(model.params.world.dt);
  scale_velocities();
  const double t2 = wall_seconds();
  timings.collision += t1 - t0;
  timings.solver += t2 - t1;
  dJointGroupEmpty(contacts);
  ++stats.steps;
  stats.contacts_total += stats.contacts;
  time = static_cast<double>(stats.steps) * model.params.world.dt;
  refresh_poses();
}

World::World(const Model& model, std::uint64_t seed) {
  validate(model);
  impl_ = std::make_unique<Impl>(model);
  impl_->build(seed);
}

World::~World() = default;

const Model& World::model() const { return impl_->model; }

void World::reset(std::uint64_t seed) { impl_->build(seed); }

void World::step(int n) {
  USSR_THROW_UNLESS(n >= 0, "step count must be non-negative, got ", n);
  if (impl_->broken) throw PhysicsError("this World is unusable: an earlier step failed; reset it");
  SteppingScope scope(&impl_->stats.ode_messages);
  // each world keeps its own copy of ODE's global random state (QuickStep reorders with it)
  dRandSetSeed(impl_->rand_state);
  const double start = wall_seconds();
  try {
    for (int i = 0; i < n; ++i) {
      impl_->step_once(*this);
      if (impl_->frame_interval > 0 && impl_->stats.steps >= impl_->next_frame_step) {
        const double t = wall_seconds();
        impl_->keep_frame();
        impl_->timings.recording += wall_seconds() - t;
      }
    }
  } catch (...) {
    impl_->broken = true;
    impl_->rand_state = dRandGetSeed();
    impl_->timings.total += wall_seconds() - start;
    throw;
  }
  impl_->rand_state = dRandGetSeed();
  impl_->refresh_views();
  impl_->timings.total += wall_seconds() - start;
}

double World::time() const { return impl_->time; }
double World::dt() const { return impl_->model.params.world.dt; }
std::uint64_t World::seed() const { return impl_->seed; }
bool World::usable() const { return !impl_->broken; }
WorldStats World::stats() const { return impl_->stats; }
StepTimings World::timings() const { return impl_->timings; }

int World::num_modules() const { return static_cast<int>(impl_->modules.size()); }

int World::module_index(const std::string& name) const {
  int i = impl_->model.find_module(name);
  if (i < 0) throw std::out_of_range(cat("no module named '", name, "'"));
  return i;
}

const std::string& World::module_name(int m) const {
  USSR_CHECK_INDEX(m, num_modules(), "module");
  return impl_->model.modules[m].name;
}

ModuleKind World::module_kind(int m) const {
  USSR_CHECK_INDEX(m, num_modules(), "module");
  return impl_->modules[m].spec.type.kind;
}

int World::num_parts(int m) const {
  USSR_CHECK_INDEX(m, num_modules(), "module");
  return static_cast<int>(impl_->modules[m].spec.parts.size());
}

Pose World::module_pose(int m) const { return part_pose(m, 0); }

Pose World::part_pose(int m, int p) const {
  USSR_CHECK_INDEX(p, num_parts(m), "part");
  return impl_->parts[impl_->modules[m].first_part + p].world;
}

int World::num_joints(int m) const {
  USSR_CHECK_INDEX(m, num_modules(), "module");
  return static_cast<int>(impl_->modules[m].joints.size());
}

double World::joint_angle(int m, int j) const {
  USSR_CHECK_INDEX(j, num_joints(m), "joint");
  return impl_->joint_angle(m, j);
}

double World::joint_speed(int m, int j) const {
  USSR_CHECK_INDEX(j, num_joints(m), "joint");
  return impl_->joint_speed(m, j);
}

std::optional<std::pair<double, double>> World::joint_range(int m, int j) const {
  USSR_CHECK_INDEX(j, num_joints(m), "joint");
  const JointSpec& js = impl_->modules[m].spec.joints[j];
  if (!js.limited) return std::nullopt;
  return std::make_pair(js.lo, js.hi);
}

JointMode World::joint_mode(int m, int j) const {
  USSR_CHECK_INDEX(j, num_joints(m), "joint");
  return impl_->modules[m].joints[j].mode;
}

bool World::is_rotating(int m, int j) const {
  USSR_CHECK_INDEX(j, num_joints(m), "joint");
  const JointRt& jr = impl_->modules[m].joints[j];
  return (jr.mode == JointMode::velocity || jr.mode == JointMode::position) && jr.active;
}

void World::push(int m, const Eigen::Vector3d& force, double duration) {
  USSR_CHECK_INDEX(m, num_modules(), "module");
  USSR_THROW_UNLESS(force.allFinite(), "push force must be finite");
  USSR_THROW_UNLESS(std::isfinite(duration) && duration > 0, "push duration must be positive, got ", duration);
  const int steps = std::max(1, static_cast<int>(std::lround(duration / impl_->model.params.world.dt)));
  impl_->pushes.push_back(PushRt{m, force, steps});
}

int World::pushes_pending() const {
  int n = 0;
  for (const PushRt& p : impl_->pushes) n += p.steps_left;
  return n;
}

void World::Impl::apply_pushes() {
  for (PushRt& p : pushes) {
    const ModuleRt& mod = modules[p.module];
    const int np = static_cast<int>(mod.spec.parts.size());
    const Eigen::Vector3d at = parts[mod.first_part].world.pos, f = p.force / np;
    for (int k = 0; k < np; ++k) {
      dBodyID b = clusters[parts[mod.first_part + k].cluster].body;
      dBodyAddForceAtPos(b, f.x(), f.y(), f.z(), at.x(), at.y(), at.z());
    }
    --p.steps_left;
  }
  pushes.erase(std::remove_if(pushes.begin(), pushes.end(), [](const PushRt& p) { return p.steps_left <= 0; }),
               pushes.end());
}

void World::set_behaviour(int m, const std::string& spec) {
  USSR_CHECK_INDEX(m, num_modules(), "module");
  impl_->modules[m].behaviour = parse_behaviour(spec);
}

int World::num_parts_total() const { return static_cast<int>(impl_->parts.size()); }
const double* World::part_positions() const { return impl_->view_part_pos.data(); }
const double* World::part_quaternions() const { return impl_->view_part_quat.data(); }
const double* World::module_positions() const { return impl_->view_module_pos.data(); }
int World::num_joints_total() const { return static_cast<int>(impl_->view_joint_angle.size()); }
const double* World::joint_angles() const { return impl_->view_joint_angle.data(); }

}  // namespace ussr
