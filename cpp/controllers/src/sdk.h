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

/// End the program with a protocol error unless a TICK sensor block of length bytes is base
/// bytes, or base plus one proximity byte per connector (family names the family for the message).
void ussr_check_sensor_length(uint8_t length, uint8_t base, const char* family);
/// Set n bytes at p to zero (no string.h needed on an MCU).
void ussr_zero(void* p, uint16_t n);

/// Seed the random generator (at WELCOME).
void ussr_random_seed(uint32_t seed);

#endif /* USSR_SDK_H */
