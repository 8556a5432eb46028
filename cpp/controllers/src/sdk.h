/* SPDX-License-Identifier: MIT */
/* Internals shared by the SDK core's files: the session state, outbound frames, turn ending and
 * the joint and latch commands every family shares. The session knows no family: it keeps each
 * tick's sensor block raw, and the family decodes it. Not installed. */
#ifndef USSR_SDK_H
#define USSR_SDK_H

#include <stdint.h>

#include "protocol.h"
#include "transport.h"
#include "ussr/ussr.h"

/* diagnostic texts (protocol errors, notes) are on by default; an MCU build may define
 * USSR_DIAGNOSTICS=0 to keep their strings out of its RAM (avr-gcc copies them there) */
#ifndef USSR_DIAGNOSTICS
#define USSR_DIAGNOSTICS 1
#endif
#if USSR_DIAGNOSTICS
#define USSR_DIAG(text) text
#else
#define USSR_DIAG(text) ""
#endif

/** The state of the one session of this process (all of the SDK's RAM but the frame buffers and
 *  the family's decoded sensors). */
typedef struct {
  uint8_t open;                           /* 1 from WELCOME on */
  uint8_t in_handler;                     /* 1 while the message handler runs */
  uint8_t motion;                         /* a motion command went out this turn, so the sensors are stale */
  uint8_t woken;                          /* the handler asked the running wait to return (ussr_wake) */
  uint8_t family;                         /* USSR_FAMILY_* (0 before WELCOME) */
  uint8_t connectors;                     /* connector (IR channel) count */
  uint8_t joints;                         /* joint count */
  uint8_t reach_known;                    /* 1 if the sensors have said which IR channels have a receiver */
  uint8_t reach;                          /* bit c: another connector nearby or connected on channel c */
  uint8_t sense;                          /* USSR_SENSE_* bits asked for with SENSE */
  uint8_t fresh;                          /* 1 from a tick until the family has decoded its sensor block */
  uint8_t sensor_size;                    /* bytes in sensors */
  uint16_t module_id;                     /* this module's index */
  uint16_t module_count;                  /* modules in the simulation */
  uint32_t time;                          /* time of the last tick [ms] */
  uint32_t rng;                           /* random generator state, never 0 */
  UssrMessageHandler handler;             /* inbound packet handler, or NULL */
  char name[USSR_MAX_NAME + 1];           /* module name, NUL-terminated */
  char args[USSR_MAX_ARGS + 1];           /* controller arguments, NUL-terminated */
  uint8_t sensors[USSR_MAX_SENSOR_BYTES]; /* the last tick's sensor block, raw, for the family */
} UssrSession;

extern UssrSession ussr_session;

/* ---- outbound frames ---------------------------------------------------------------------- */

/// The shared output cursor, emptied: encode one frame into it (protocol.h), then call ussr_out_end.
UssrCursor* ussr_out(void);
/// Queue the frame encoded into ussr_out() for the simulator if status (the encoder's) is USSR_OK;
/// returns USSR_OK, USSR_E_SIZE or USSR_E_CLOSED.
int8_t ussr_out_end(int8_t status);
/// ussr_out_end for a motion command: the sensors are stale until the next tick.
int8_t ussr_out_end_motion(int8_t status);

/* ---- turns -------------------------------------------------------------------------------- */

/// USSR_OK if the turn may end here, USSR_E_BUSY inside the handler; ends the program without a
/// session.
int8_t ussr_turn_check(void);
/// The SLEEP flags every wait adds: USSR_SLEEP_WAKE_ON_PACKET iff a handler is set.
uint8_t ussr_wake_flags(void);
/// Send SLEEP(wake [ms], flags), then block until the next tick has been read and its packets
/// handled.
void ussr_turn_end(uint32_t wake, uint8_t flags);
/// USSR_WOKEN (and clear it) if the handler called ussr_wake during the wait, else USSR_OK.
int8_t ussr_take_woken(void);
/// t0 + dt [ms], saturated at USSR_FOREVER.
uint32_t ussr_time_add(uint32_t t0, uint32_t dt);

/* ---- errors ------------------------------------------------------------------------------- */

/// Start a protocol error message ("protocol error: " already in it); finish with ussr_fail_end.
UssrText* ussr_fail_begin(void);
/// End the program with USSR_EXIT_PROTOCOL and the message built since ussr_fail_begin.
USSR_NORETURN void ussr_fail_end(void);

/* ---- joints and latches of any family (motion.c), under each family's checks --------------- */

/// Queue ROTATE_TO(joint, rad, dir) as a motion command; returns as ussr_out_end.
int8_t ussr_joint_rotate_to(uint8_t joint, float rad, int8_t dir);
/// Queue ROTATE_CONTINUOUS(joint, speed) (speed in -1..1, else USSR_E_ARG) as a motion command.
int8_t ussr_joint_rotate_continuous(uint8_t joint, float speed);
/// Queue STOP(joint) as a motion command.
int8_t ussr_joint_stop(uint8_t joint);
/// Queue CONNECT or DISCONNECT (op) of connector c as a motion command; USSR_E_ARG unless c is one
/// of the module's connectors and male is 1.
int8_t ussr_latch(UssrOpcode op, uint8_t c, uint8_t male);
/// Sleep until busy() is 0 (at least one step after a motion command), running the message handler
/// meanwhile; returns USSR_OK, USSR_WOKEN, USSR_E_TIMEOUT after timeout [ms] or USSR_E_BUSY.
int8_t ussr_wait_idle(uint32_t timeout, uint8_t (*busy)(void));

/* ---- the connector part of the sensors (sensors.c): masks, tilt, proximity ---------------- */

/// Bit c of a connector mask; 0 for a connector the module does not have (count: the family's).
uint8_t ussr_sensors_bit(uint8_t mask, uint8_t c, uint8_t count);
/// Connector c's proximity reading from s; the first call turns the sensor on if ready is USSR_OK.
uint8_t ussr_sensors_proximity(const UssrConnectorSensors* s, uint8_t c, uint8_t count, int8_t ready);

/// Set n bytes at p to zero (no string.h needed on an MCU).
void ussr_zero(void* p, uint16_t n);

/// Seed the random generator (at WELCOME).
void ussr_random_seed(uint32_t seed);

#endif /* USSR_SDK_H */
