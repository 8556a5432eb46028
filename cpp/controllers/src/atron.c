/* SPDX-License-Identifier: MIT */
/* The ATRON part: joint and connector commands as protocol frames, and the sensor block of each
 * TICK decoded into a small state. Portable: no malloc, no stdio, no libm, float only. */
#include "ussr/atron.h"

#include "sdk.h"

#define PI_F 3.14159265f
#define TWO_PI_F 6.28318531f
#define DEG_PER_RAD 57.2957795f
#define RAD_PER_DEG 0.0174532925f

/* the last tick's sensor block (protocol.h: ATRON sensor block) */
static struct {
  float angle;                        /* joint angle [rad, (-pi, pi]] */
  float speed;                        /* joint speed [rad/s] */
  uint8_t flags;                      /* USSR_ATRON_ROTATING */
  UssrContacts contacts;             /* connectors, tilt and proximity */
} atron;

/* the fields of the block must add up to protocol.h's size (a C99 static assertion) */
typedef char atron_block_size_check[4 + 4 + 1 + USSR_CONTACTS_BYTES == USSR_ATRON_SENSOR_BYTES ? 1 : -1];

void ussr_atron_reset(void) { ussr_zero(&atron, (uint16_t)sizeof atron); }

void ussr_atron_sensors(UssrCursor* c, uint8_t length) {
  ussr_check_sensor_length(length, USSR_ATRON_SENSOR_BYTES, USSR_DIAG("an ATRON"));
  atron.angle = ussr_get_f32(c);
  atron.speed = ussr_get_f32(c);
  atron.flags = ussr_get_u8(c);
  ussr_contacts_decode(&atron.contacts, c, length, USSR_ATRON_SENSOR_BYTES);
}

/* ---- commands ----------------------------------------------------------------------------- */

/* a session with an ATRON */
static int8_t ready(void) {
  if (!ussr_session.open) return USSR_E_CLOSED;
  return ussr_session.family == USSR_FAMILY_ATRON ? USSR_OK : USSR_E_FAMILY;
}

static int8_t sign(int32_t v) { return (int8_t)(v > 0 ? 1 : v < 0 ? -1 : 0); }

int8_t atron_rotate_to_rad(float rad, int8_t dir) {
  UssrCursor* c;
  int8_t s = ready();
  int32_t turns;
  if (s != USSR_OK) return s;
  if (!(rad > -1e9f && rad < 1e9f)) return USSR_E_ARG; /* also rejects NaN */
  /* wrap into (-pi, pi] */
  turns = (int32_t)(rad / TWO_PI_F);
  rad -= (float)turns * TWO_PI_F;
  if (rad > PI_F) rad -= TWO_PI_F;
  if (rad <= -PI_F) rad += TWO_PI_F;
  c = ussr_out_begin(USSR_OP_ROTATE_TO);
  ussr_put_u8(c, 0);
  ussr_put_f32(c, rad);
  ussr_put_i8(c, sign(dir));
  return ussr_out_end_motion();
}

int8_t atron_rotate_to_deg_dir(int16_t deg, int8_t dir) {
  int16_t d = (int16_t)(deg % 360);
  if (d < 0) d = (int16_t)(d + 360);
  if (d > 180) d = (int16_t)(d - 360);
  /* 180 exactly as pi, so the product's rounding cannot wrap it to -pi */
  return atron_rotate_to_rad(d == 180 ? PI_F : (float)d * RAD_PER_DEG, dir);
}

int8_t atron_rotate_to_deg(int16_t deg) { return atron_rotate_to_deg_dir(deg, 0); }

int8_t atron_home(void) { return atron_rotate_to_deg_dir(0, 0); }

int8_t atron_rotate(int8_t dir) {
  int8_t s = ready();
  uint8_t q;
  if (s != USSR_OK) return s;
  if (!dir) return USSR_E_ARG;
  q = (uint8_t)((atron_quadrant() + (dir > 0 ? 1 : 3)) % 4);
  return atron_rotate_to_deg_dir((int16_t)(q * 90), dir);
}

int8_t atron_rotate_degrees(int16_t deg) {
  int8_t s = ready();
  if (s != USSR_OK) return s;
  if (deg <= -360 || deg >= 360) return USSR_E_ARG;
  return atron_rotate_to_rad(atron.angle + (float)deg * RAD_PER_DEG, sign(deg));
}

int8_t atron_rotate_continuous(float speed) {
  UssrCursor* c;
  int8_t s = ready();
  if (s != USSR_OK) return s;
  if (!(speed >= -1.0f && speed <= 1.0f)) return USSR_E_ARG;
  c = ussr_out_begin(USSR_OP_ROTATE_CONTINUOUS);
  ussr_put_u8(c, 0);
  ussr_put_f32(c, speed);
  return ussr_out_end_motion();
}

int8_t atron_stop(void) {
  int8_t s = ready();
  if (s != USSR_OK) return s;
  ussr_put_u8(ussr_out_begin(USSR_OP_STOP), 0);
  return ussr_out_end_motion();
}

/* CONNECT or DISCONNECT of a male connector */
static int8_t latch(UssrOpcode op, uint8_t c) {
  int8_t s = ready();
  if (s != USSR_OK) return s;
  if (c >= ussr_session.connectors || !atron_is_male(c)) return USSR_E_ARG;
  ussr_put_u8(ussr_out_begin(op), c);
  return ussr_out_end_motion();
}

int8_t atron_connect(uint8_t c) { return latch(USSR_OP_CONNECT, c); }
int8_t atron_disconnect(uint8_t c) { return latch(USSR_OP_DISCONNECT, c); }

/* ---- state -------------------------------------------------------------------------------- */

float atron_angle_rad(void) { return atron.angle; }
float atron_speed(void) { return atron.speed; }
uint8_t atron_is_rotating(void) { return (atron.flags & USSR_ATRON_ROTATING) ? 1 : 0; }

int16_t atron_angle_deg(void) {
  float d = atron.angle * DEG_PER_RAD;
  int16_t r;
  if (d < 0.0f) d += 360.0f;
  r = (int16_t)(d + 0.5f);
  return (int16_t)(r >= 360 ? r - 360 : r < 0 ? 0 : r);
}

uint8_t atron_quadrant(void) { return (uint8_t)((atron_angle_deg() + 45) / 90 % 4); }

int8_t atron_wait_idle(uint32_t timeout) {
  uint32_t deadline;
  int8_t s = ready();
  if (s != USSR_OK) return s;
  s = ussr_turn_check();
  if (s != USSR_OK) return s;
  deadline = timeout == USSR_FOREVER ? USSR_FOREVER : ussr_time_add(ussr_session.time, timeout);
  /* at least one step after a motion command, then until the simulator reports idle (or the
   * handler calls ussr_wake) */
  ussr_session.woken = 0;
  for (;;) {
    if (ussr_session.woken) return ussr_take_woken();
    if (!ussr_session.motion && !(atron.flags & USSR_ATRON_ROTATING) && !atron.contacts.latch) return USSR_OK;
    if (deadline != USSR_FOREVER && ussr_session.time >= deadline) return USSR_E_TIMEOUT;
    ussr_turn_end(deadline, (uint8_t)(USSR_SLEEP_WAKE_ON_IDLE | ussr_wake_flags()));
  }
}

/* ---- connectors and sensors --------------------------------------------------------------- */

uint8_t atron_is_male(uint8_t c) { return (uint8_t)(c < ATRON_CONNECTORS && c % 2 == 0); }
uint8_t atron_is_connected(uint8_t c) { return ussr_contacts_bit(atron.contacts.connected, c, ATRON_CONNECTORS); }
uint8_t atron_is_latch_busy(uint8_t c) { return ussr_contacts_bit(atron.contacts.latch, c, ATRON_CONNECTORS); }
uint8_t atron_is_nearby(uint8_t c) {
  return ussr_contacts_bit((uint8_t)(atron.contacts.nearby | atron.contacts.connected), c, ATRON_CONNECTORS);
}

int8_t atron_tilt_x(void) { return atron.contacts.tilt[0]; }
int8_t atron_tilt_y(void) { return atron.contacts.tilt[1]; }
int8_t atron_tilt_z(void) { return atron.contacts.tilt[2]; }

uint8_t atron_proximity(uint8_t c) { return ussr_contacts_proximity(&atron.contacts, c, ATRON_CONNECTORS, ready()); }
