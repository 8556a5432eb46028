// SPDX-License-Identifier: MIT
// Contacts: which geom pairs collide, with what friction (used by World::step and bench_bare.cpp).
#include "collision.h"

#include <algorithm>

#include "world_impl.h"

namespace ussr {

void near_callback(void* data, dGeomID g1, dGeomID g2) {
  const auto* nd = static_cast<const NearData*>(data);
  World::Impl* self = nd->impl;
  dBodyID b1 = dGeomGetBody(g1), b2 = dGeomGetBody(g2);
  if (b1 == b2) return;  // one body, or two static geoms (ground and terrain)
  intptr_t i1 = reinterpret_cast<intptr_t>(dGeomGetData(g1)) - 1;
  intptr_t i2 = reinterpret_cast<intptr_t>(dGeomGetData(g2)) - 1;
  const WorldConfig& wc = self->model.params.world;
  const int c1 = b1 ? self->parts[i1].cluster : -1, c2 = b2 ? self->parts[i2].cluster : -1;
  double mu;
  dContact contact[16];
  const int maxc = std::min(16, std::max(1, wc.max_contacts));
  int n = -1;  // -1: ODE's collider decides
  if (i1 >= 0 && i2 >= 0) {
    // no contacts inside a module or between latched neighbours (or, joint_filter_only: between
    // bodies a joint connects)
    int m1 = self->parts[i1].module, m2 = self->parts[i2].module;
    if (nd->joint_filter_only ? dAreConnectedExcluding(b1, b2, dJointTypeContact) != 0
                              : (m1 == m2 || self->latched(m1, m2)))
      return;
    mu = wc.module_friction;
  } else {
    // a part against the ground or a terrain piece, of that surface's material
    const bool first = i1 >= 0;
    const PartRt& p = self->parts[first ? i1 : i2];
    const int k = terrain_of(dGeomGetData(first ? g2 : g1));
    mu = (k >= 0 ? self->model.terrain[k].material.friction : wc.ground.friction) *
         self->modules[p.module].spec.parts[p.index].friction_scale;
    if (k >= 0) {
      // boxes and wedges: the part's vertices inside, as against the ground; ODE's collider for what they miss
      n = self->terrain_contacts(k, p, contact, maxc);
      if (n > 0 && !first) std::swap(b1, b2);  // those contacts push the part (g1) out of the piece
      if (n == 0) n = -1;
    }
  }
  if (n < 0) n = dCollide(g1, g2, maxc, &contact[0].geom, sizeof(dContact));
  for (int i = 0; i < n; ++i) {
    contact[i].surface.mode = dContactApprox1;
    contact[i].surface.mu = mu;
    dJointID c = dJointCreateContact(self->world, self->contacts, &contact[i]);
    dJointAttach(c, b1, b2);
  }
  if (n > 0) self->contact_edges.push_back(ContactEdge{c1, c2, n});
  self->stats.contacts += n;
}

}  // namespace ussr
