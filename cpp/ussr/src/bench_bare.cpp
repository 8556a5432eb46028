// SPDX-License-Identifier: MIT
// A bare ODE loop with the same bodies, shapes, joints and contacts as a World, for benchmarks.
#include "ussr/diagnostics.h"

#include <chrono>

#include "world_impl.h"

namespace ussr {

namespace {
struct Bare {
  dWorldID world;
  dJointGroupID contacts;
  double mu;
};

// only what ODE itself needs: skip same-body pairs, collide, add contacts
void bare_near(void* data, dGeomID g1, dGeomID g2) {
  auto* b = static_cast<Bare*>(data);
  dBodyID b1 = dGeomGetBody(g1), b2 = dGeomGetBody(g2);
  if (b1 && b1 == b2) return;
  if (b1 && b2 && dAreConnectedExcluding(b1, b2, dJointTypeContact)) return;
  dContact c[4];
  int n = dCollide(g1, g2, 4, &c[0].geom, sizeof(dContact));
  for (int i = 0; i < n; ++i) {
    c[i].surface.mode = dContactApprox1;
    c[i].surface.mu = b->mu;
    dJointAttach(dJointCreateContact(b->world, b->contacts, &c[i]), b1, b2);
  }
}
}  // namespace

double bare_ode_us_per_step(World& w, int steps) {
  World::Impl& im = *w.impl_for_bench();
  SteppingScope scope(&im.stats.ode_messages);
  Bare bare{im.world, dJointGroupCreate(0), im.model.world.ground.friction};
  // the world's own bodies, geoms and joints, with motors frozen at their last command
  auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < steps; ++i) {
    dSpaceCollide(im.space, &bare, bare_near);
    dWorldQuickStep(im.world, im.model.world.dt);
    dJointGroupEmpty(bare.contacts);
  }
  auto t1 = std::chrono::steady_clock::now();
  dJointGroupDestroy(bare.contacts);
  im.refresh_poses();
  return std::chrono::duration<double, std::micro>(t1 - t0).count() / steps;
}

}  // namespace ussr
