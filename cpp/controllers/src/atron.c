/* SPDX-License-Identifier: MIT */
/* The ATRON API: a thin wrapper of the shared joint and latch commands (motion.c) with the ATRON's
 * ranges, and its sensor block decoded by the protocol's codec. Portable: no malloc, no stdio, no
 * libm, float only. */
#include "ussr/atron.h"

#include "sdk.h"

#define PI_F 3.14159265f
#define TWO_PI_F 6.28318531f
#define DEG_PER_RAD 57.2957795f
#define RAD_PER_DEG 0.0174532925f

/* the last tick's sensor block, decoded once per tick (all zero unless the session is an ATRON's:
 * ussr_init gets the first tick, and no process has a second session after one that ticked) */
static UssrAtronSensors atron;

static const UssrAtronSensors* sensors(void) {
  UssrSession* s = &ussr_session;
  /* the session has checked the block's length, so this cannot fail */
  if (s->fresh && s->family == USSR_FAMILY_ATRON) {
    ussr_decode_atron_sensors(s->sensors, s->sensor_size, s->connectors, &atron);
    s->fresh = 0;
  }
  return &atron;
}

/* ---- commands ----------------------------------------------------------------------------- */

/* a session with an ATRON */
static int8_t ready(void) {
  if (!ussr_session.open) return USSR_E_CLOSED;
  return ussr_session.family == USSR_FAMILY_ATRON ? USSR_OK : USSR_E_FAMILY;
}

static int8_t sign(int32_t v) { return (int8_t)(v > 0 ? 1 : v < 0 ? -1 : 0); }

int8_t atron_rotate_to_rad(float rad, int8_t dir) {
  int8_t s = ready();
  int32_t turns;
  if (s != USSR_OK) return s;
  if (!(rad > -1e9f && rad < 1e9f)) return USSR_E_ARG; /* also rejects NaN */
  /* wrap into (-pi, pi] */
  turns = (int32_t)(rad / TWO_PI_F);
  rad -= (float)turns * TWO_PI_F;
  if (rad > PI_F) rad -= TWO_PI_F;
  if (rad <= -PI_F) rad += TWO_PI_F;
  return ussr_joint_rotate_to(0, rad, sign(dir));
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
  return atron_rotate_to_rad(sensors()->angle + (float)deg * RAD_PER_DEG, sign(deg));
}

int8_t atron_rotate_continuous(float speed) {
  int8_t s = ready();
  return s != USSR_OK ? s : ussr_joint_rotate_continuous(0, speed);
}

int8_t atron_stop(void) {
  int8_t s = ready();
  return s != USSR_OK ? s : ussr_joint_stop(0);
}

/* CONNECT or DISCONNECT of a male connector */
static int8_t latch(UssrOpcode op, uint8_t c) {
  int8_t s = ready();
  return s != USSR_OK ? s : ussr_latch(op, c, atron_is_male(c));
}

int8_t atron_connect(uint8_t c) { return latch(USSR_OP_CONNECT, c); }
int8_t atron_disconnect(uint8_t c) { return latch(USSR_OP_DISCONNECT, c); }

/* ---- state -------------------------------------------------------------------------------- */

float atron_angle_rad(void) { return sensors()->angle; }
float atron_speed(void) { return sensors()->speed; }
uint8_t atron_is_rotating(void) { return (sensors()->flags & USSR_ATRON_ROTATING) ? 1 : 0; }

int16_t atron_angle_deg(void) {
  float d = sensors()->angle * DEG_PER_RAD;
  int16_t r;
  if (d < 0.0f) d += 360.0f;
  r = (int16_t)(d + 0.5f);
  return (int16_t)(r >= 360 ? r - 360 : r < 0 ? 0 : r);
}

uint8_t atron_quadrant(void) { return (uint8_t)((atron_angle_deg() + 45) / 90 % 4); }

/* the joint turns or a latch moves */
static uint8_t busy(void) {
  const UssrAtronSensors* a = sensors();
  return (uint8_t)((a->flags & USSR_ATRON_ROTATING) || a->connectors.latch);
}

int8_t atron_wait_idle(uint32_t timeout) {
  int8_t s = ready();
  return s != USSR_OK ? s : ussr_wait_idle(timeout, busy);
}

/* ---- connectors and sensors --------------------------------------------------------------- */

uint8_t atron_is_male(uint8_t c) { return (uint8_t)(c < ATRON_CONNECTORS && c % 2 == 0); }
uint8_t atron_is_connected(uint8_t c) { return ussr_sensors_bit(sensors()->connectors.connected, c, ATRON_CONNECTORS); }
uint8_t atron_is_latch_busy(uint8_t c) { return ussr_sensors_bit(sensors()->connectors.latch, c, ATRON_CONNECTORS); }
uint8_t atron_is_nearby(uint8_t c) {
  const UssrConnectorSensors* k = &sensors()->connectors;
  return ussr_sensors_bit((uint8_t)(k->nearby | k->connected), c, ATRON_CONNECTORS);
}

int8_t atron_tilt_x(void) { return sensors()->connectors.tilt[0]; }
int8_t atron_tilt_y(void) { return sensors()->connectors.tilt[1]; }
int8_t atron_tilt_z(void) { return sensors()->connectors.tilt[2]; }

uint8_t atron_proximity(uint8_t c) {
  return ussr_sensors_proximity(&sensors()->connectors, c, ATRON_CONNECTORS, ready());
}
