/* SPDX-License-Identifier: MIT */
/* The M-TRAN part: joint and connector commands as protocol frames, and the sensor block of each
 * TICK decoded into a small state. Portable: no malloc, no stdio, no libm, float only. */
#include "ussr/mtran.h"

#include "sdk.h"

#define HALF_PI_F 1.57079633f
#define DEG_PER_RAD 57.2957795f
#define RAD_PER_DEG 0.0174532925f

/* the last tick's sensor block (protocol.h: M-TRAN sensor block) */
static struct {
  float angle[MTRAN_JOINTS];           /* joint angles [rad] */
  float speed[MTRAN_JOINTS];           /* joint speeds [rad/s] */
  uint8_t flags;                       /* USSR_MTRAN_ROTATING_0, USSR_MTRAN_ROTATING_1 */
  UssrContacts contacts;             /* connectors, tilt and proximity */
} mtran;

/* the fields of the block must add up to protocol.h's size (a C99 static assertion) */
typedef char mtran_block_size_check[4 * MTRAN_JOINTS * 2 + 1 + USSR_CONTACTS_BYTES == USSR_MTRAN_SENSOR_BYTES ? 1 : -1];

void ussr_mtran_reset(void) { ussr_zero(&mtran, (uint16_t)sizeof mtran); }

void ussr_mtran_sensors(UssrCursor* c, uint8_t length) {
  uint8_t i;
  ussr_check_sensor_length(length, USSR_MTRAN_SENSOR_BYTES, USSR_DIAG("an M-TRAN"));
  for (i = 0; i < MTRAN_JOINTS; ++i) mtran.angle[i] = ussr_get_f32(c);
  for (i = 0; i < MTRAN_JOINTS; ++i) mtran.speed[i] = ussr_get_f32(c);
  mtran.flags = ussr_get_u8(c);
  ussr_contacts_decode(&mtran.contacts, c, length, USSR_MTRAN_SENSOR_BYTES);
}

/* ---- commands ----------------------------------------------------------------------------- */

/* a session with an M-TRAN */
static int8_t ready(void) {
  if (!ussr_session.open) return USSR_E_CLOSED;
  return ussr_session.family == USSR_FAMILY_MTRAN ? USSR_OK : USSR_E_FAMILY;
}

int8_t mtran_rotate_to_rad(uint8_t j, float rad) {
  UssrCursor* c;
  int8_t s = ready();
  if (s != USSR_OK) return s;
  /* also rejects NaN; a hair of slack for a degree value converted to radians */
  if (j >= MTRAN_JOINTS || !(rad >= -HALF_PI_F * 1.000001f && rad <= HALF_PI_F * 1.000001f)) return USSR_E_ARG;
  c = ussr_out_begin(USSR_OP_ROTATE_TO);
  ussr_put_u8(c, j);
  ussr_put_f32(c, rad);
  ussr_put_i8(c, 0); /* the shortest way is the only way inside the range */
  return ussr_out_end_motion();
}

int8_t mtran_rotate_to_deg(uint8_t j, int16_t deg) {
  int8_t s = ready();
  if (s != USSR_OK) return s;
  if (deg < -MTRAN_LIMIT_DEG || deg > MTRAN_LIMIT_DEG) return USSR_E_ARG;
  /* the ends exactly, so the product's rounding cannot put them outside */
  return mtran_rotate_to_rad(j, deg == MTRAN_LIMIT_DEG ? HALF_PI_F
                                    : deg == -MTRAN_LIMIT_DEG ? -HALF_PI_F : (float)deg * RAD_PER_DEG);
}

int8_t mtran_home(uint8_t j) { return mtran_rotate_to_rad(j, 0.0f); }

int8_t mtran_rotate_continuous(uint8_t j, float speed) {
  UssrCursor* c;
  int8_t s = ready();
  if (s != USSR_OK) return s;
  if (j >= MTRAN_JOINTS || !(speed >= -1.0f && speed <= 1.0f)) return USSR_E_ARG;
  c = ussr_out_begin(USSR_OP_ROTATE_CONTINUOUS);
  ussr_put_u8(c, j);
  ussr_put_f32(c, speed);
  return ussr_out_end_motion();
}

int8_t mtran_stop(uint8_t j) {
  int8_t s = ready();
  if (s != USSR_OK) return s;
  if (j >= MTRAN_JOINTS) return USSR_E_ARG;
  ussr_put_u8(ussr_out_begin(USSR_OP_STOP), j);
  return ussr_out_end_motion();
}

/* CONNECT or DISCONNECT of a male connector */
static int8_t latch(UssrOpcode op, uint8_t c) {
  int8_t s = ready();
  if (s != USSR_OK) return s;
  if (c >= ussr_session.connectors || !mtran_is_male(c)) return USSR_E_ARG;
  ussr_put_u8(ussr_out_begin(op), c);
  return ussr_out_end_motion();
}

int8_t mtran_connect(uint8_t c) { return latch(USSR_OP_CONNECT, c); }
int8_t mtran_disconnect(uint8_t c) { return latch(USSR_OP_DISCONNECT, c); }

/* ---- state -------------------------------------------------------------------------------- */

float mtran_angle_rad(uint8_t j) { return j < MTRAN_JOINTS ? mtran.angle[j] : 0.0f; }
float mtran_speed(uint8_t j) { return j < MTRAN_JOINTS ? mtran.speed[j] : 0.0f; }

int16_t mtran_angle_deg(uint8_t j) {
  float d = mtran_angle_rad(j) * DEG_PER_RAD;
  return (int16_t)(d < 0.0f ? d - 0.5f : d + 0.5f);
}

uint8_t mtran_is_rotating(uint8_t j) {
  if (j >= MTRAN_JOINTS) return 0;
  return (mtran.flags & (j == 0 ? USSR_MTRAN_ROTATING_0 : USSR_MTRAN_ROTATING_1)) ? 1 : 0;
}

int8_t mtran_wait_idle(uint32_t timeout) {
  uint32_t deadline;
  int8_t s = ready();
  if (s != USSR_OK) return s;
  s = ussr_turn_check();
  if (s != USSR_OK) return s;
  deadline = timeout == USSR_FOREVER ? USSR_FOREVER : ussr_time_add(ussr_session.time, timeout);
  /* at least one step after a motion command, then until the simulator reports idle */
  for (;;) {
    if (!ussr_session.motion && !(mtran.flags & (USSR_MTRAN_ROTATING_0 | USSR_MTRAN_ROTATING_1)) && !mtran.contacts.latch)
      return USSR_OK;
    if (deadline != USSR_FOREVER && ussr_session.time >= deadline) return USSR_E_TIMEOUT;
    ussr_turn_end(deadline, (uint8_t)(USSR_SLEEP_WAKE_ON_IDLE | ussr_wake_flags()));
  }
}

/* ---- connectors and sensors --------------------------------------------------------------- */

uint8_t mtran_is_male(uint8_t c) { return (uint8_t)(c < MTRAN_CONNECTORS / 2); }
uint8_t mtran_is_connected(uint8_t c) { return ussr_contacts_bit(mtran.contacts.connected, c, MTRAN_CONNECTORS); }
uint8_t mtran_is_latch_busy(uint8_t c) { return ussr_contacts_bit(mtran.contacts.latch, c, MTRAN_CONNECTORS); }
uint8_t mtran_is_nearby(uint8_t c) {
  return ussr_contacts_bit((uint8_t)(mtran.contacts.nearby | mtran.contacts.connected), c, MTRAN_CONNECTORS);
}

int8_t mtran_tilt_x(void) { return mtran.contacts.tilt[0]; }
int8_t mtran_tilt_y(void) { return mtran.contacts.tilt[1]; }
int8_t mtran_tilt_z(void) { return mtran.contacts.tilt[2]; }

uint8_t mtran_proximity(uint8_t c) { return ussr_contacts_proximity(&mtran.contacts, c, MTRAN_CONNECTORS, ready()); }
