/* SPDX-License-Identifier: MIT */
/* The M-TRAN API: a thin wrapper of the shared joint and latch commands (motion.c) with the
 * M-TRAN's ranges, and its sensor block decoded by the protocol's codec. Portable: no malloc, no
 * stdio, no libm, float only. */
#include "ussr/mtran.h"

#include "sdk.h"

#define HALF_PI_F 1.57079633f
#define DEG_PER_RAD 57.2957795f
#define RAD_PER_DEG 0.0174532925f

/* the last tick's sensor block, decoded once per tick (all zero unless the session is an M-TRAN's:
 * ussr_init gets the first tick, and no process has a second session after one that ticked) */
static UssrMtranSensors mtran;

static const UssrMtranSensors* sensors(void) {
  UssrSession* s = &ussr_session;
  /* the session has checked the block's length, so this cannot fail */
  if (s->fresh && s->family == USSR_FAMILY_MTRAN) {
    ussr_decode_mtran_sensors(s->sensors, s->sensor_size, s->connectors, &mtran);
    s->fresh = 0;
  }
  return &mtran;
}

/* ---- commands ----------------------------------------------------------------------------- */

/* a session with an M-TRAN */
static int8_t ready(void) {
  if (!ussr_session.open) return USSR_E_CLOSED;
  return ussr_session.family == USSR_FAMILY_MTRAN ? USSR_OK : USSR_E_FAMILY;
}

int8_t mtran_rotate_to_rad(uint8_t j, float rad) {
  int8_t s = ready();
  if (s != USSR_OK) return s;
  /* also rejects NaN; a hair of slack for a degree value converted to radians */
  if (j >= MTRAN_JOINTS || !(rad >= -HALF_PI_F * 1.000001f && rad <= HALF_PI_F * 1.000001f)) return USSR_E_ARG;
  return ussr_joint_rotate_to(j, rad, 0); /* the shortest way is the only way inside the range */
}

int8_t mtran_rotate_to_deg(uint8_t j, int16_t deg) {
  int8_t s = ready();
  if (s != USSR_OK) return s;
  if (deg < -MTRAN_LIMIT_DEG || deg > MTRAN_LIMIT_DEG) return USSR_E_ARG;
  /* the ends exactly, so the product's rounding cannot put them outside */
  return mtran_rotate_to_rad(j, deg == MTRAN_LIMIT_DEG    ? HALF_PI_F
                                : deg == -MTRAN_LIMIT_DEG ? -HALF_PI_F
                                                          : (float)deg * RAD_PER_DEG);
}

int8_t mtran_home(uint8_t j) { return mtran_rotate_to_rad(j, 0.0f); }

int8_t mtran_rotate_continuous(uint8_t j, float speed) {
  int8_t s = ready();
  if (s != USSR_OK) return s;
  return j < MTRAN_JOINTS ? ussr_joint_rotate_continuous(j, speed) : USSR_E_ARG;
}

int8_t mtran_stop(uint8_t j) {
  int8_t s = ready();
  if (s != USSR_OK) return s;
  return j < MTRAN_JOINTS ? ussr_joint_stop(j) : USSR_E_ARG;
}

/* CONNECT or DISCONNECT of a male connector */
static int8_t latch(UssrOpcode op, uint8_t c) {
  int8_t s = ready();
  return s != USSR_OK ? s : ussr_latch(op, c, mtran_is_male(c));
}

int8_t mtran_connect(uint8_t c) { return latch(USSR_OP_CONNECT, c); }
int8_t mtran_disconnect(uint8_t c) { return latch(USSR_OP_DISCONNECT, c); }

/* ---- state -------------------------------------------------------------------------------- */

float mtran_angle_rad(uint8_t j) { return j < MTRAN_JOINTS ? sensors()->angle[j] : 0.0f; }
float mtran_speed(uint8_t j) { return j < MTRAN_JOINTS ? sensors()->speed[j] : 0.0f; }

int16_t mtran_angle_deg(uint8_t j) {
  float d = mtran_angle_rad(j) * DEG_PER_RAD;
  return (int16_t)(d < 0.0f ? d - 0.5f : d + 0.5f);
}

uint8_t mtran_is_rotating(uint8_t j) {
  if (j >= MTRAN_JOINTS) return 0;
  return (sensors()->flags & (j == 0 ? USSR_MTRAN_ROTATING_0 : USSR_MTRAN_ROTATING_1)) ? 1 : 0;
}

/* a joint turns or a latch moves */
static uint8_t busy(void) {
  const UssrMtranSensors* m = sensors();
  return (uint8_t)((m->flags & (USSR_MTRAN_ROTATING_0 | USSR_MTRAN_ROTATING_1)) || m->connectors.latch);
}

int8_t mtran_wait_idle(uint32_t timeout) {
  int8_t s = ready();
  return s != USSR_OK ? s : ussr_wait_idle(timeout, busy);
}

/* ---- connectors and sensors --------------------------------------------------------------- */

uint8_t mtran_is_male(uint8_t c) { return (uint8_t)(c < MTRAN_CONNECTORS / 2); }
uint8_t mtran_is_connected(uint8_t c) { return ussr_sensors_bit(sensors()->connectors.connected, c, MTRAN_CONNECTORS); }
uint8_t mtran_is_latch_busy(uint8_t c) { return ussr_sensors_bit(sensors()->connectors.latch, c, MTRAN_CONNECTORS); }
uint8_t mtran_is_nearby(uint8_t c) {
  const UssrConnectorSensors* k = &sensors()->connectors;
  return ussr_sensors_bit((uint8_t)(k->nearby | k->connected), c, MTRAN_CONNECTORS);
}

int8_t mtran_tilt_x(void) { return sensors()->connectors.tilt[0]; }
int8_t mtran_tilt_y(void) { return sensors()->connectors.tilt[1]; }
int8_t mtran_tilt_z(void) { return sensors()->connectors.tilt[2]; }

uint8_t mtran_proximity(uint8_t c) {
  return ussr_sensors_proximity(&sensors()->connectors, c, MTRAN_CONNECTORS, ready());
}
