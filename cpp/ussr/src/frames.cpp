// SPDX-License-Identifier: MIT
// Frames for recordings: copies of the state taken inside World::step at a fixed step interval, so a
// recording costs no round trip to Python per frame.
#include <algorithm>
#include <iterator>
#include <tuple>

#include "ussr/error.h"
#include "world_impl.h"

namespace ussr {

namespace {
bool before(const Connection& a, const Connection& b) {
  return std::tie(a.module_a, a.connector_a, a.module_b, a.connector_b) <
         std::tie(b.module_a, b.connector_a, b.module_b, b.connector_b);
}

std::vector<Connection> sorted_links(const std::vector<Link>& links) {
  std::vector<Connection> out;
  for (const Link& l : links) out.push_back(Connection{l.a, l.ca, l.b, l.cb});
  std::sort(out.begin(), out.end(), before);
  return out;
}
}  // namespace

void World::Impl::keep_frame() {
  next_frame_step = stats.steps + frame_interval;
  frames.time.push_back(time);
  for (const PartRt& p : parts) {
    const Pose& w = p.world;
    frames.part_pos.insert(frames.part_pos.end(), {static_cast<float>(w.pos.x()), static_cast<float>(w.pos.y()),
                                                   static_cast<float>(w.pos.z())});
    frames.part_quat.insert(frames.part_quat.end(), {static_cast<float>(w.rot.w()), static_cast<float>(w.rot.x()),
                                                     static_cast<float>(w.rot.y()), static_cast<float>(w.rot.z())});
  }
  for (size_t m = 0; m < modules.size(); ++m)
    for (size_t j = 0; j < modules[m].joints.size(); ++j)
      frames.joint_angle.push_back(static_cast<float>(joint_angle(static_cast<int>(m), static_cast<int>(j))));
  // latches change only when the world counts a connect or disconnect
  const int changes = stats.connects + stats.disconnects;
  if (changes == frame_latch_changes) return;
  frame_latch_changes = changes;
  std::vector<Connection> now = sorted_links(links), gone, added;
  std::set_difference(frame_links.begin(), frame_links.end(), now.begin(), now.end(), std::back_inserter(gone), before);
  std::set_difference(now.begin(), now.end(), frame_links.begin(), frame_links.end(), std::back_inserter(added),
                      before);
  for (const Connection& c : gone) frames.connection_changes.push_back(ConnectionChange{time, false, c});
  for (const Connection& c : added) frames.connection_changes.push_back(ConnectionChange{time, true, c});
  frame_links = std::move(now);
}

void World::keep_frames(int interval) {
  USSR_THROW_UNLESS(interval >= 0, "frame interval must be non-negative, got ", interval);
  Impl& w = *impl_;
  w.frame_interval = interval;
  if (interval == 0) return;
  w.frame_links = sorted_links(w.links);
  w.frame_latch_changes = w.stats.connects + w.stats.disconnects;
  w.keep_frame();
}

Frames World::take_frames() {
  Frames out;
  std::swap(out, impl_->frames);
  return out;
}

}  // namespace ussr
