/* SPDX-License-Identifier: MIT */
/* Internals shared by the SDK core's files: the session state, outbound frames, turn ending,
 * and the family sensor parsers. Not installed. */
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

/** The state of the one session of this process (all of the SDK's RAM but the frame buffers). */
typedef struct {
  uint8_t open;                  /* 1 from WELCOME on */
  uint8_t in_handler;            /* 1 while the message handler runs */
  uint8_t motion;                /* a motion command went out this turn, so the sensors are stale */
  uint8_t woken;                 /* the handler asked the running wait to return (ussr_wake) */
  uint8_t family;                /* USSR_FAMILY_* (0 before WELCOME) */
  uint8_t connectors;            /* connector (IR channel) count */
  uint8_t joints;                /* joint count */
  uint8_t reach_known;           /* 1 if the family's sensors say which IR channels have a receiver */
  uint8_t reach;                 /* bit c: another connector nearby or connected on channel c */
  uint16_t module_id;            /* this module's index */
  uint16_t module_count;         /* modules in the simulation */
  uint32_t time;                 /* time of the last tick [ms] */
  uint32_t rng;                  /* random generator state, never 0 */
  UssrMessageHandler handler;    /* inbound packet handler, or NULL */
  char name[USSR_MAX_NAME + 1];  /* module name, NUL-terminated */
  char args[USSR_MAX_ARGS + 1];  /* controller arguments, NUL-terminated */
} UssrSession;

extern UssrSession ussr_session;

/* ---- outbound frames ---------------------------------------------------------------------- */

/// Start a command frame in the shared output buffer; returns the cursor to append the payload to.
UssrCursor* ussr_out_begin(UssrOpcode op);
/// Close the frame and queue it for the simulator; returns USSR_OK, USSR_E_SIZE or USSR_E_CLOSED.
int8_t ussr_out_end(void);
/* ussr_out_end for a motion command: the sensors are stale until the next tick */
int8_t ussr_out_end_motion(void);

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

/* ---- families ----------------------------------------------------------------------------- */

/// Start a protocol error message ("protocol error: " already in it); finish with ussr_fail_end.
UssrText* ussr_fail_begin(void);
/// End the program with USSR_EXIT_PROTOCOL and the message built since ussr_fail_begin.
USSR_NORETURN void ussr_fail_end(void);
/// Decode an ATRON sensor block of length bytes from c (checks the length; fatal if wrong).
void ussr_atron_sensors(UssrCursor* c, uint8_t length);
/// Forget the ATRON state of a previous session.
void ussr_atron_reset(void);
/// Decode an M-TRAN sensor block of length bytes from c (checks the length; fatal if wrong).
void ussr_mtran_sensors(UssrCursor* c, uint8_t length);
/// Forget the M-TRAN state of a previous session.
void ussr_mtran_reset(void);

/* The connector part of a family's sensor block, after its joint part: connected, latch and
 * nearby masks, tilt x, y, z, then (once asked for with SENSE) a proximity byte per connector. */
#define USSR_MAX_CONNECTORS 8
#define USSR_CONTACTS_BYTES 6
typedef struct {
  uint8_t connected;                      /* bit c: connector c connected */
  uint8_t latch;                          /* bit c: latch c connecting or disconnecting */
  uint8_t nearby;                         /* bit c: another connector within reach of c */
  int8_t tilt[3];                         /* tilt x, y, z [deg] */
  uint8_t sense;                          /* USSR_SENSE_* bits asked for with SENSE */
  uint8_t proximity[USSR_MAX_CONNECTORS]; /* per connector, 0 nothing .. 255 touching */
} UssrContacts;

/// Decode the connector part from c (a block of length bytes whose base size is base) and set
/// the session's reach from it.
void ussr_contacts_decode(UssrContacts* s, UssrCursor* c, uint8_t length, uint8_t base);
/// Bit c of a connector mask; 0 for a connector the module does not have (count: the family's).
uint8_t ussr_contacts_bit(uint8_t mask, uint8_t c, uint8_t count);
/// Connector c's proximity reading; the first call turns the sensor on if ready is USSR_OK.
uint8_t ussr_contacts_proximity(UssrContacts* s, uint8_t c, uint8_t count, int8_t ready);

/// End the program with a protocol error unless a TICK sensor block of length bytes is base
/// bytes, or base plus one proximity byte per connector (family names the family for the message).
void ussr_check_sensor_length(uint8_t length, uint8_t base, const char* family);
/// Set n bytes at p to zero (no string.h needed on an MCU).
void ussr_zero(void* p, uint16_t n);

/// Seed the random generator (at WELCOME).
void ussr_random_seed(uint32_t seed);

#endif /* USSR_SDK_H */
