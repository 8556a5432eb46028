/* SPDX-License-Identifier: MIT */
/* The common controller API: session, module facts, arguments, time, random numbers, logging and
 * messages. One controller process drives one module; the calls are not thread-safe.
 * A controller is always inside its turn except while blocked in ussr_delay/ussr_yield: setters
 * and sends are queued and take effect at the next physics step, getters return the values of
 * the last tick. */
#ifndef USSR_USSR_H
#define USSR_USSR_H

#include <stdint.h>

#include "protocol.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- status codes ------------------------------------------------------------------------ */

/* USSR_OK (0) and the codec's errors (-1..-7) come from protocol.h */
typedef enum {
  USSR_E_ARG = -10,          /* an argument is out of range (connector, speed, pointer) */
  USSR_E_SIZE = -11,         /* a packet or text is too long */
  USSR_E_NO_NEIGHBOUR = -12, /* no other connector is within reach of that IR channel */
  USSR_E_CLOSED = -13,       /* there is no session with the simulator */
  USSR_E_REFUSED = -14,      /* the simulator refused the session (REFUSE) */
  USSR_E_VERSION = -15,      /* the simulator speaks another protocol version */
  USSR_E_BUSY = -16,         /* not allowed inside the message handler */
  USSR_E_TIMEOUT = -17,      /* the deadline passed before the awaited condition */
  USSR_E_FAMILY = -18        /* the call does not fit this module's family */
} UssrError;

#define USSR_FOREVER 0xFFFFFFFFu /* a time [ms] that never comes: no deadline */
#define USSR_WOKEN 1             /* a wait returned early because the handler called ussr_wake */

/* ---- session ----------------------------------------------------------------------------- */

/// Open the link, say HELLO and wait for WELCOME and the first tick; returns USSR_OK,
/// USSR_E_REFUSED or USSR_E_VERSION.
int8_t ussr_init(void);
/// Leave the simulation now (sends BYE; the module goes limp); does not return on the host.
void ussr_bye(void);

/* ---- module facts (from WELCOME) ---------------------------------------------------------- */

/// The index of this module in the simulation.
uint16_t ussr_module_id(void);
/// The number of modules in the simulation.
uint16_t ussr_module_count(void);
/// The module's name, NUL-terminated (empty before ussr_init).
const char* ussr_module_name(void);
/// The module family (USSR_FAMILY_*; 0 before ussr_init).
uint8_t ussr_family(void);
/// The number of connectors, which are also the IR channels 0..n-1.
uint8_t ussr_connector_count(void);
/// The number of joints.
uint8_t ussr_joint_count(void);

/* ---- controller arguments ("key=value key2=value2", from WELCOME) ------------------------- */

/// The whole argument string, NUL-terminated (empty if none).
const char* ussr_args(void);
/// Whether the argument key is present (as "key" or "key=value"); returns 1 or 0.
uint8_t ussr_arg_has(const char* key);
/// Whether the argument key has exactly this value; returns 1 or 0.
uint8_t ussr_arg_is(const char* key, const char* value);
/// The argument key as a decimal integer, or fallback if it is absent or not an integer.
int32_t ussr_arg_int(const char* key, int32_t fallback);
/// The argument key as a decimal float (e.g. -1.5, 2e-3), or fallback if absent or malformed.
float ussr_arg_float(const char* key, float fallback);
/// Parse the value of key as comma-separated floats (e.g. q0=0.1,0,0) into out (at most max);
/// returns how many were read (0 if absent; the first malformed value ends the list).
uint8_t ussr_arg_floats(const char* key, float* out, uint8_t max);
/// Copy the value of key into out (NUL-terminated, size bytes); returns its length or USSR_E_ARG if
/// absent, USSR_E_SIZE if it does not fit.
int8_t ussr_arg_copy(const char* key, char* out, uint8_t size);

/* ---- time -------------------------------------------------------------------------------- */

/// The simulated time of the last tick [ms].
uint32_t ussr_time_ms(void);
/// End the turn and sleep until now + ms, running the message handler for packets meanwhile;
/// returns USSR_OK, USSR_WOKEN (early, by ussr_wake) or USSR_E_BUSY inside the handler.
int8_t ussr_delay(uint32_t ms);
/// End the turn and sleep until time t [ms] (t <= now: the next step), running the message handler
/// meanwhile; returns USSR_OK, USSR_WOKEN or USSR_E_BUSY.
int8_t ussr_delay_until(uint32_t t);
/// End the turn and wake at the next physics step; returns USSR_OK or USSR_E_BUSY inside the
/// handler.
int8_t ussr_yield(void);

/* ---- random numbers (seeded from WELCOME, so runs repeat) ---------------------------------- */

/// The next 32 random bits.
uint32_t ussr_random_u32(void);
/// A random float in [0, 1).
float ussr_random_float(void);
/// A random integer in [0, n), unbiased; 0 if n is 0.
uint32_t ussr_random_below(uint32_t n);

/* ---- logging ----------------------------------------------------------------------------- */

/// Send one line of text to the simulator's log (cut at USSR_MAX_LOG bytes); returns USSR_OK or
/// USSR_E_CLOSED.
int8_t ussr_log(const char* text);
/// Log label immediately followed by value in decimal (e.g. "hop=" and 3 give "hop=3", cut at 71
/// characters); returns as ussr_log.
int8_t ussr_log_int(const char* label, int32_t value);

/** A text under construction in a caller-owned buffer, always NUL-terminated; cut when full. */
typedef struct {
  char* buf;    /* buffer start */
  uint8_t size; /* capacity including the NUL [bytes] */
  uint8_t len;  /* characters written so far */
} UssrText;

/// Start an empty text in size bytes at buf (size >= 1).
UssrText ussr_text(char* buf, uint8_t size);
/// Append a NUL-terminated string.
void ussr_text_str(UssrText* t, const char* s);
/// Append a signed decimal integer.
void ussr_text_int(UssrText* t, int32_t v);
/// Append an unsigned hexadecimal integer with at least digits digits (lowercase, no prefix).
void ussr_text_hex(UssrText* t, uint32_t v, uint8_t digits);
/// Append a float in fixed point with decimals digits after the point (at most 6; rounded; "inf"
/// from 2^32 up, "nan").
void ussr_text_float(UssrText* t, float v, uint8_t decimals);

/* ---- messages ---------------------------------------------------------------------------- */

/** Called for each inbound packet: channel (connector, or USSR_CHANNEL_RADIO), size bytes at data. */
typedef void (*UssrMessageHandler)(uint8_t channel, const uint8_t* data, uint8_t size);

/// Send size bytes (1..USSR_MAX_PACKET) on an IR channel (a connector) or USSR_CHANNEL_RADIO;
/// returns USSR_OK, USSR_E_ARG, USSR_E_SIZE, USSR_E_NO_NEIGHBOUR or USSR_E_CLOSED.
int8_t ussr_send(uint8_t channel, const uint8_t* data, uint8_t size);
/// From the message handler: end the wait that is running (ussr_delay, ussr_delay_until,
/// atron_wait_idle, mtran_wait_idle) after this tick, so it returns USSR_WOKEN and the main loop
/// can react at once.
void ussr_wake(void);
/// Set the handler called for inbound packets while the controller waits (ussr_delay, ussr_yield,
/// atron_wait_idle, mtran_wait_idle; NULL: drop them); set it before ussr_init to also get the
/// first tick's packets.
void ussr_set_message_handler(UssrMessageHandler handler);

#ifdef __cplusplus
}
#endif

#endif /* USSR_USSR_H */
