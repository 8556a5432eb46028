// SPDX-License-Identifier: MIT
// A bare ODE loop with the same bodies, shapes, joints and contacts as a World, for benchmarks.
#include "ussr/diagnostics.h"

#include <chrono>

#include "collision.h"
#include "world_impl.h"

namespace ussr {

double bare_ode_us_per_step(World& w, int steps, bool same_contacts) {
  World::Impl& im = *w.impl_for_bench();
  SteppingScope scope(&im.stats.ode_messages);
  // the world's own near callback, so that its contacts (and friction) are the world's
  NearData near{&im, !same_contacts};
  const int contacts = im.stats.contacts;
  // the world's own bodies, geoms and joints, with motors frozen at their last command, and the
  // solver the world's last step used
  const bool direct = im.stats.islands_iterative == 0;
  auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < steps; ++i) {
    dSpaceCollide(im.space, &near, &near_callback);
    if (direct)
      dWorldStep(im.world, im.model.params.world.dt);
    else
      dWorldQuickStep(im.world, im.model.params.world.dt);
    dJointGroupEmpty(im.contacts);
    im.contact_edges.clear();
  }
  auto t1 = std::chrono::steady_clock::now();
  im.stats.contacts = contacts;  // the bench's contacts are not the world's
  im.refresh_poses();
  return std::chrono::duration<double, std::micro>(t1 - t0).count() / steps;
}

}  // namespace ussr
