/* SPDX-License-Identifier: MIT */
/* a do-nothing transport, so the portable SDK and a bundled controller link for an ATmega128
 * (compile-and-link check only; a real UART backend belongs in cpp/controllers/backends/) */
#include "transport.h"

static volatile uint8_t port;

uint16_t ussr_transport_open(void) { return 0xFFFF; }
void ussr_transport_write(const uint8_t* data, uint16_t n) {
  while (n--) port = *data++;
}
void ussr_transport_flush(void) {}
void ussr_transport_read(uint8_t* data, uint16_t n) {
  while (n--) *data++ = port;
}
void ussr_transport_note(const char* text) { (void)text; }
void ussr_transport_exit(uint8_t code, const char* reason) {
  (void)code, (void)reason;
  for (;;) {}
}
