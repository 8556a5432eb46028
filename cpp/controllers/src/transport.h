/* SPDX-License-Identifier: MIT */
/* The byte link between the portable SDK core and the simulator, implemented once per backend
 * (backends/socket on the host; a UART backend on an MCU). Blocking, no framing, no errors
 * returned: a backend that loses its link ends the program itself. */
#ifndef USSR_TRANSPORT_H
#define USSR_TRANSPORT_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(__GNUC__)
#define USSR_NORETURN __attribute__((noreturn))
#else
#define USSR_NORETURN
#endif

/* exit codes of ussr_transport_exit (the host process status) */
#define USSR_EXIT_OK 0       /* the run ended (BYE, or the simulator closed the link) */
#define USSR_EXIT_SETUP 2    /* no session: bad environment, unreachable simulator, refused */
#define USSR_EXIT_PROTOCOL 3 /* the simulator sent a malformed frame */

/// Open the link to the simulator; returns the module id to ask for in HELLO (USSR_ANY_MODULE:
/// any).
uint16_t ussr_transport_open(void);
/// Copy the module's HELLO token (the secret the simulator gave this controller) into buf, at most
/// max bytes; returns its length (0: none, as on an MCU, whose bridge adds it).
uint8_t ussr_transport_token(uint8_t* buf, uint8_t max);
/// Queue n bytes for the simulator; they go out at the latest with ussr_transport_flush.
void ussr_transport_write(const uint8_t* data, uint16_t n);
/// Send every queued byte now (at the end of each turn).
void ussr_transport_flush(void);
/// Read exactly n bytes, blocking; ends the program (USSR_EXIT_OK) if the simulator closed the
/// link.
void ussr_transport_read(uint8_t* data, uint16_t n);
/// Report a diagnostic line (stderr on the host; may do nothing on an MCU).
void ussr_transport_note(const char* text);
/// Flush, then end the program with code (USSR_EXIT_*), first reporting reason unless it is NULL;
/// never returns.
USSR_NORETURN void ussr_transport_exit(uint8_t code, const char* reason);

#ifdef __cplusplus
}
#endif

#endif /* USSR_TRANSPORT_H */
