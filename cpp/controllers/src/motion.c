/* SPDX-License-Identifier: MIT */
/* The joint and latch commands of every family, as protocol frames, and the wait for idleness:
 * the families check their own ranges and call these. Portable: no malloc, no stdio. */
#include "sdk.h"

int8_t ussr_joint_rotate_to(uint8_t joint, float rad, int8_t dir) {
  UssrRotateTo m;
  m.joint = joint, m.angle = rad, m.dir = dir;
  return ussr_out_end_motion(ussr_encode_rotate_to(ussr_out(), &m));
}

int8_t ussr_joint_rotate_continuous(uint8_t joint, float speed) {
  UssrRotateContinuous m;
  if (!(speed >= -1.0f && speed <= 1.0f)) return USSR_E_ARG; /* also rejects NaN */
  m.joint = joint, m.speed = speed;
  return ussr_out_end_motion(ussr_encode_rotate_continuous(ussr_out(), &m));
}

int8_t ussr_joint_stop(uint8_t joint) { return ussr_out_end_motion(ussr_encode_u8(ussr_out(), USSR_OP_STOP, joint)); }

int8_t ussr_latch(UssrOpcode op, uint8_t c, uint8_t male) {
  if (c >= ussr_session.connectors || !male) return USSR_E_ARG;
  return ussr_out_end_motion(ussr_encode_u8(ussr_out(), op, c));
}

int8_t ussr_wait_idle(uint32_t timeout, uint8_t (*busy)(void)) {
  uint32_t deadline;
  int8_t s = ussr_turn_check();
  if (s != USSR_OK) return s;
  deadline = timeout == USSR_FOREVER ? USSR_FOREVER : ussr_time_add(ussr_session.time, timeout);
  /* at least one step after a motion command, then until the simulator reports idle (or the
   * handler calls ussr_wake) */
  ussr_session.woken = 0;
  for (;;) {
    if (ussr_session.woken) return ussr_take_woken();
    if (!ussr_session.motion && !busy()) return USSR_OK;
    if (deadline != USSR_FOREVER && ussr_session.time >= deadline) return USSR_E_TIMEOUT;
    ussr_turn_end(deadline, (uint8_t)(USSR_SLEEP_WAKE_ON_IDLE | ussr_wake_flags()));
  }
}
