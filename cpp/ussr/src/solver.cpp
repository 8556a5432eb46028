// SPDX-License-Identifier: MIT
// The constraint solver per island: ODE's direct solver (dWorldStep) where an island is small enough
// for its cubic cost, QuickStep with solver_iterations above that (docs/decisions.md, "Solver").
#include <ode/ode.h>

#include <cmath>
#include <numeric>

#include "world_impl.h"

namespace ussr {

namespace {

// constraint rows ODE builds for each joint: a hinge's 5 plus its motor, a limited joint's stop,
// a fixed joint's 6, a contact's normal and two friction directions (dContactApprox1)
constexpr int kHingeRows = 5, kMotorRows = 1, kStopRows = 1, kFixedRows = 6, kContactRows = 3;

int cluster_of(dBodyID b) { return b ? static_cast<int>(reinterpret_cast<intptr_t>(dBodyGetData(b))) - 1 : -1; }

}  // namespace

void World::Impl::solve(double dt) {
  const int limit = model.params.world.direct_max_rows;
  const int nc = static_cast<int>(clusters.size());
  // islands: clusters joined by hinges, fixed joints and contacts (the ground joins nothing)
  // buffers kept in the world, so that the step allocates nothing
  std::vector<int>& root = island_root;
  std::vector<int>& rows = island_rows;
  root.resize(nc), rows.assign(nc, 0);
  std::iota(root.begin(), root.end(), 0);
  auto find = [&](int x) {
    while (root[x] != x) x = root[x] = root[root[x]];
    return x;
  };
  auto edge = [&](int a, int b, int r) {
    if (a < 0 && b < 0) return;
    if (a < 0 || b < 0) return void(rows[find(a < 0 ? b : a)] += r);
    const int ra = find(a), rb = find(b);
    if (ra != rb) root[ra] = rb, rows[rb] += rows[ra];
    rows[rb] += r;
  };
  for (const HingeRt& h : hinges)
    edge(cluster_of(dJointGetBody(h.joint, 0)), cluster_of(dJointGetBody(h.joint, 1)),
         kHingeRows + kMotorRows + (h.stops ? kStopRows : 0));
  for (const Link& l : links)
    if (l.joint) edge(cluster_of(dJointGetBody(l.joint, 0)), cluster_of(dJointGetBody(l.joint, 1)), kFixedRows);
  for (const ContactEdge& c : contact_edges) edge(c.a, c.b, kContactRows * c.n);
  contact_edges.clear();

  int direct = 0, iterative = 0, largest = 0, largest_iterative = 0;
  std::vector<char>& is_direct = island_direct;
  is_direct.assign(nc, 0);
  for (int c = 0; c < nc; ++c)
    if (find(c) == c) {
      largest = std::max(largest, rows[c]);
      if (rows[c] <= limit)
        is_direct[c] = 1, ++direct;
      else
        ++iterative, largest_iterative = std::max(largest_iterative, rows[c]);
    }
  stats.islands_direct = direct, stats.islands_iterative = iterative, stats.max_island_rows = largest;
  if (iterative == 0) return void(dWorldStep(world, dt));
  const int sweeps = static_cast<int>(std::ceil(model.params.world.iterations_per_row * largest_iterative));
  dWorldSetQuickStepNumIterations(world, std::max(model.params.world.solver_iterations, sweeps));
  if (direct == 0) return void(dWorldQuickStep(world, dt));
  // both kinds: ODE steps only enabled bodies, so each solver in turn gets its own islands
  auto enable_only = [&](bool want_direct) {
    for (int c = 0; c < nc; ++c) {
      if (is_direct[find(c)] == static_cast<char>(want_direct))
        dBodyEnable(clusters[c].body);
      else
        dBodyDisable(clusters[c].body);
    }
  };
  enable_only(true);
  dWorldStep(world, dt);
  enable_only(false);
  dWorldQuickStep(world, dt);
  for (const Cluster& c : clusters) dBodyEnable(c.body);
}

// USSR's world effects (JMESimulation.addWorldEffects): velocities scaled after every step
void World::Impl::scale_velocities() {
  const double fv = model.params.world.linear_velocity_factor, fw = model.params.world.angular_velocity_factor;
  if (fv == 1.0 && fw == 1.0) return;
  for (const Cluster& c : clusters) {
    const dReal* v = dBodyGetLinearVel(c.body);
    const dReal* w = dBodyGetAngularVel(c.body);
    dBodySetLinearVel(c.body, fv * v[0], fv * v[1], fv * v[2]);
    dBodySetAngularVel(c.body, fw * w[0], fw * w[1], fw * w[2]);
  }
}

}  // namespace ussr
