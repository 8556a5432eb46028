// SPDX-License-Identifier: MIT
// Joint commands, behaviours and the per-step motor settings (the servo law is in servo.cpp).
#include <ode/ode.h>

#include <algorithm>
#include <cmath>

#include "ussr/error.h"
#include "world_impl.h"

namespace ussr {

void World::Impl::apply_behaviours(World& w) {
  for (size_t m = 0; m < modules.size(); ++m) {
    Behaviour& b = modules[m].behaviour;
    int mi = static_cast<int>(m);
    switch (b.kind) {
      case Behaviour::Kind::none:
        break;
      case Behaviour::Kind::spin:
        if (b.phase < 0) w.rotate_continuous(mi, b.a), b.phase = 0;
        break;
      case Behaviour::Kind::stop:
        if (b.phase < 0) w.stop(mi), b.phase = 0;
        break;
      case Behaviour::Kind::sweep: {
        long phase = static_cast<long>(std::floor(2.0 * time / b.b));
        if (phase != b.phase) {
          b.phase = phase;
          double home = model.modules[m].joint_angle;
          w.rotate_to(mi, home + ((phase % 2 == 0) ? b.a : -b.a));
        }
        break;
      }
    }
  }
}

void World::Impl::apply_motors() {
  for (const HingeRt& h : hinges) {
    ModuleRt& mod = modules[h.module];
    const JointSpec& js = mod.spec.joints[h.joint_index];
    JointRt& jr = mod.joints[h.joint_index];
    const double angle = joint_angle(h.module, h.joint_index), cur = joint_speed(h.module, h.joint_index);
    const bool was_active = jr.active;
    const ServoCommand cmd = servo_command(js, jr, angle, cur);
    stats.brake_steps += cmd.brake;
    // a rigid-when-held joint that came to rest becomes rigid
    if (js.rigid_when_held && was_active && !jr.active) recluster_pending = true;
    double vel = cmd.speed;
    if (h.stops) {
      // ODE looks for a stop only at the start of a step, so a joint that would cross one within
      // this step meets it here and now (up to one step's travel short of it) instead of beyond
      // (the travel is judged by the faster of the joint's speed and the motor's target speed)
      const double off = range_offset(js, angle);
      const double dt = model.params.world.dt;
      double lo = -range_half(js), hi = range_half(js);
      if (off < hi && off + std::max(cur, vel) * dt > hi) hi = off;
      if (off > lo && off + std::min(cur, vel) * dt < lo) lo = off;
      // and the motor does not drive on into a stop it meets (two constraints pushing against each
      // other leak through the iterative solver)
      if ((off >= hi && vel > 0) || (off <= lo && vel < 0)) vel = 0;
      dJointSetAMotorAngle(h.stops, 0, off);
      dJointSetAMotorParam(h.stops, dParamHiStop, dInfinity);
      dJointSetAMotorParam(h.stops, dParamLoStop, lo);
      dJointSetAMotorParam(h.stops, dParamHiStop, hi);
    }
    dJointSetHingeParam(h.joint, dParamVel, vel);
    dJointSetHingeParam(h.joint, dParamFMax, cmd.torque);
  }
}

void World::rotate_to(int m, double angle, Direction dir, int j) {
  USSR_CHECK_INDEX(j, num_joints(m), "joint");
  USSR_THROW_UNLESS(std::isfinite(angle), "rotate_to: angle must be finite, got ", angle);
  JointRt& jr = impl_->modules[m].joints[j];
  const JointSpec& js = impl_->modules[m].spec.joints[j];
  double target = wrap_pi(angle);
  // a limited joint's target is clamped into its range
  if (js.limited)
    target = wrap_pi(range_centre(js) + std::clamp(range_offset(js, target), -range_half(js), range_half(js)));
  const bool was = impl_->held_rigid(m, j);
  jr.mode = JointMode::position, jr.target = target, jr.dir = dir, jr.active = true;
  // a rigidly held joint told to go where it already is stays rigid (no rebuild of its bodies)
  if (was && js.limited &&
      std::abs(range_offset(js, target) - range_offset(js, impl_->joint_angle(m, j))) <
          2 * M_PI * js.servo.hold_threshold)
    jr.active = false;
  impl_->joint_commanded(m, j, was);
}

void World::rotate_continuous(int m, double speed, int j) {
  USSR_CHECK_INDEX(j, num_joints(m), "joint");
  USSR_THROW_UNLESS(speed >= -1.0 && speed <= 1.0, "rotate_continuous: speed must be in [-1, 1], got ", speed);
  JointRt& jr = impl_->modules[m].joints[j];
  const bool was = impl_->held_rigid(m, j);
  jr.mode = JointMode::velocity, jr.speed = speed, jr.active = speed != 0.0;
  impl_->joint_commanded(m, j, was);
}

void World::stop(int m, int j) {
  USSR_CHECK_INDEX(j, num_joints(m), "joint");
  JointRt& jr = impl_->modules[m].joints[j];
  const bool was = impl_->held_rigid(m, j);
  jr.mode = JointMode::hold, jr.active = false, jr.speed = 0, jr.target = impl_->joint_angle(m, j);
  impl_->joint_commanded(m, j, was);
  const JointSpec& js = impl_->modules[m].spec.joints[j];
  if (js.limited)
    jr.target = wrap_pi(range_centre(js) + std::clamp(range_offset(js, jr.target), -range_half(js), range_half(js)));
}

void World::power_off(int m) {
  USSR_CHECK_INDEX(m, num_modules(), "module");
  for (size_t j = 0; j < impl_->modules[m].joints.size(); ++j) {
    JointRt& jr = impl_->modules[m].joints[j];
    const bool was = impl_->held_rigid(m, static_cast<int>(j));
    jr = JointRt{}, jr.mode = JointMode::off;
    impl_->joint_commanded(m, static_cast<int>(j), was);
  }
}

}  // namespace ussr
