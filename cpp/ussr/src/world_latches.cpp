// SPDX-License-Identifier: MIT
// Connectors: latching and unlatching over time, alignment forces, and the public connector calls.
#include <ode/ode.h>

#include <algorithm>

#include "ussr/error.h"
#include "world_impl.h"

namespace ussr {

using Eigen::Vector3d;

Vector3d World::Impl::connector_world(int m, int c) const {
  const ModuleRt& mod = modules[m];
  const ConnectorSpec& cs = mod.spec.connectors[c];
  const PartRt& p = parts[mod.first_part + cs.part];
  return p.world.pos + p.world.rot * cs.pos;
}

Vector3d World::Impl::connector_normal_world(int m, int c) const {
  const ModuleRt& mod = modules[m];
  const ConnectorSpec& cs = mod.spec.connectors[c];
  return parts[mod.first_part + cs.part].world.rot * cs.normal;
}

void World::Impl::update_connectors() {
  const double eps = 1e-9;
  bool changed = false;
  for (size_t m = 0; m < modules.size(); ++m) {
    ModuleRt& mod = modules[m];
    for (size_t c = 0; c < mod.connectors.size(); ++c) {
      ConnectorRt& cr = mod.connectors[c];
      int mi = static_cast<int>(m), ci = static_cast<int>(c);
      if (cr.state == ConnectorState::connecting) {
        if (time + eps >= cr.deadline) {
          auto cand = nearest_partner(mi, ci);
          cr.state = ConnectorState::idle;
          if (cand.first >= 0 && aligned(mi, ci, cand.first, cand.second)) {
            add_link(mi, ci, cand.first, cand.second);
            ++stats.connects;
            changed = true;
          } else {
            ++stats.connect_failures;
          }
        } else {
          apply_alignment(mi, ci);
        }
      } else if (cr.state == ConnectorState::disconnecting && time + eps >= cr.deadline) {
        remove_link(mi, ci);
        ++stats.disconnects;
        changed = true;
      }
    }
  }
  if (changed) recluster();
}

std::pair<int, int> World::Impl::nearest_partner(int m, int c) const {
  // a free connector of the opposite sex on another module within connect distance
  const ModuleSpec& spec = modules[m].spec;
  Vector3d p = connector_world(m, c);
  std::pair<int, int> best{-1, -1};
  double best_d = spec.connection.connect_distance;
  const double range = model.params.world.partner_range;
  for (size_t o = 0; o < modules.size(); ++o) {
    if (static_cast<int>(o) == m) continue;
    if ((parts[modules[o].first_part].world.pos - parts[modules[m].first_part].world.pos).norm() > range) continue;
    for (size_t k = 0; k < modules[o].connectors.size(); ++k) {
      if (modules[o].spec.connectors[k].male == spec.connectors[c].male) continue;
      if (modules[o].connectors[k].state == ConnectorState::connected) continue;
      double d = (connector_world(static_cast<int>(o), static_cast<int>(k)) - p).norm();
      if (d < best_d) best_d = d, best = {static_cast<int>(o), static_cast<int>(k)};
    }
  }
  return best;
}

// two point pairs per connector pair: the connector points, and points align_depth inside along the normals
void World::Impl::alignment_points(int m, int c, int o, int k, Vector3d (&a)[2], Vector3d (&b)[2]) const {
  const double d = modules[m].spec.connection.align_depth;
  a[0] = connector_world(m, c), b[0] = connector_world(o, k);
  a[1] = a[0] - d * connector_normal_world(m, c);
  b[1] = b[0] + d * connector_normal_world(o, k);
}

bool World::Impl::aligned(int m, int c, int o, int k) const {
  Vector3d a[2], b[2];
  alignment_points(m, c, o, k, a, b);
  const double tol = modules[m].spec.connection.align_tolerance;
  return (a[0] - b[0]).norm() < tol && (a[1] - b[1]).norm() < tol;
}

void World::Impl::apply_alignment(int m, int c) {
  auto cand = nearest_partner(m, c);
  if (cand.first < 0) return;
  const ModuleSpec& spec = modules[m].spec;
  Vector3d a[2], b[2];
  alignment_points(m, c, cand.first, cand.second, a, b);
  if ((a[0] - b[0]).norm() > spec.connection.align_capture) return;
  dBodyID ba = clusters[parts[modules[m].first_part + spec.connectors[c].part].cluster].body;
  int ob = modules[cand.first].first_part + modules[cand.first].spec.connectors[cand.second].part;
  dBodyID bb = clusters[parts[ob].cluster].body;
  if (ba == bb) return;
  for (int i = 0; i < 2; ++i) {
    Vector3d d = b[i] - a[i];
    double len = d.norm();
    if (len < 1e-9) continue;
    // saturated spring: full force beyond the tolerance, proportional inside it
    Vector3d f = d / len * spec.connection.align_force * std::min(1.0, len / spec.connection.align_tolerance);
    dBodyAddForceAtPos(ba, f.x(), f.y(), f.z(), a[i].x(), a[i].y(), a[i].z());
    dBodyAddForceAtPos(bb, -f.x(), -f.y(), -f.z(), b[i].x(), b[i].y(), b[i].z());
  }
}

void World::Impl::remove_link(int m, int c) {
  for (size_t i = 0; i < links.size(); ++i) {
    Link& l = links[i];
    if ((l.a == m && l.ca == c) || (l.b == m && l.cb == c)) {
      if (l.joint) dJointDestroy(l.joint);
      modules[l.a].connectors[l.ca] = ConnectorRt{};
      modules[l.b].connectors[l.cb] = ConnectorRt{};
      for (auto [x, y] : {std::pair{l.a, l.b}, std::pair{l.b, l.a}}) {
        std::vector<int>& n = neighbours[x];
        n.erase(std::find(n.begin(), n.end(), y));
      }
      links.erase(links.begin() + static_cast<long>(i));
      return;
    }
  }
}

int World::num_connectors(int m) const {
  USSR_CHECK_INDEX(m, num_modules(), "module");
  return static_cast<int>(impl_->modules[m].connectors.size());
}

bool World::is_male(int m, int c) const {
  USSR_CHECK_INDEX(c, num_connectors(m), "connector");
  return impl_->modules[m].spec.connectors[c].male;
}

ConnectorState World::connector_state(int m, int c) const {
  USSR_CHECK_INDEX(c, num_connectors(m), "connector");
  return impl_->modules[m].connectors[c].state;
}

bool World::is_connected(int m, int c) const {
  ConnectorState s = connector_state(m, c);
  return s == ConnectorState::connected || s == ConnectorState::disconnecting;
}

bool World::is_other_connector_nearby(int m, int c) const {
  if (is_connected(m, c)) return true;
  return impl_->nearest_partner(m, c).first >= 0;
}

bool World::connect(int m, int c) {
  USSR_CHECK_INDEX(c, num_connectors(m), "connector");
  ConnectorRt& cr = impl_->modules[m].connectors[c];
  if (!is_male(m, c) || cr.state != ConnectorState::idle) return false;
  if (impl_->nearest_partner(m, c).first < 0) return false;
  cr.state = ConnectorState::connecting;
  cr.deadline = impl_->time + impl_->modules[m].spec.connection.connect_time;
  return true;
}

bool World::disconnect(int m, int c) {
  USSR_CHECK_INDEX(c, num_connectors(m), "connector");
  ConnectorRt& cr = impl_->modules[m].connectors[c];
  if (!is_male(m, c) || cr.state != ConnectorState::connected) return false;
  cr.state = ConnectorState::disconnecting;
  cr.deadline = impl_->time + impl_->modules[m].spec.connection.disconnect_time;
  return true;
}

std::vector<Connection> World::connections() const {
  std::vector<Connection> out;
  for (const auto& l : impl_->links) out.push_back(Connection{l.a, l.ca, l.b, l.cb});
  return out;
}

Eigen::Vector3d World::connector_position(int m, int c) const {
  USSR_CHECK_INDEX(c, num_connectors(m), "connector");
  return impl_->connector_world(m, c);
}

Eigen::Vector3d World::connector_normal(int m, int c) const {
  USSR_CHECK_INDEX(c, num_connectors(m), "connector");
  return impl_->connector_normal_world(m, c);
}

ConnectorGeometry World::connector_geometry(int m, int c) const {
  USSR_CHECK_INDEX(c, num_connectors(m), "connector");
  // part frames coincide with the module frame at joint angle 0, where the spec gives connectors
  const ConnectorSpec& k = impl_->modules[m].spec.connectors[c];
  return ConnectorGeometry{k.part, k.pos, k.normal, k.male};
}

}  // namespace ussr
