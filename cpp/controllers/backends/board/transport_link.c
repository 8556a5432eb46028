/* SPDX-License-Identifier: MIT */
/* The SDK transport of a microcontroller whose link UART goes to a simulator: protocol v1 byte
 * for byte, exactly as over the host socket. Under simavr the FIL bridge (cpp/fil) is the other
 * end; on a tethered module it would be a PC relay. The module id is the peer's business: HELLO
 * asks for any module, and the bridge fills in its own USSR_MODULE. Diagnostics go to the
 * console UART. */
#include "board.h"
#include "protocol.h"

/* no token on the MCU: the firmware-in-the-loop bridge adds the one it was given */
uint8_t ussr_transport_token(uint8_t* buf, uint8_t max) {
  (void)buf, (void)max;
  return 0;
}

uint16_t ussr_transport_open(void) {
  board_init();
  return USSR_ANY_MODULE;
}

void ussr_transport_write(const uint8_t* data, uint16_t n) {
  while (n--) board_link_put(*data++);
}

void ussr_transport_flush(void) { board_link_drain(); }

void ussr_transport_read(uint8_t* data, uint16_t n) {
  while (n--) *data++ = board_link_get();
}

void ussr_transport_note(const char* text) {
  board_console_write(text);
  board_console_write("\n");
}

void ussr_transport_exit(uint8_t code, const char* reason) {
  board_link_drain();
  if (reason && *reason) ussr_transport_note(reason);
  board_halt(code);
}
