/* SPDX-License-Identifier: MIT */
/* The connector part of every family's sensor block (protocol.h): connector masks, tilt and
 * proximity, decoded into the same small state and read the same way by each family's API. */
#include "sdk.h"

void ussr_contacts_decode(UssrContacts* s, UssrCursor* c, uint8_t length, uint8_t base) {
  uint8_t n = ussr_session.connectors, i;
  s->connected = ussr_get_u8(c);
  s->latch = ussr_get_u8(c);
  s->nearby = ussr_get_u8(c);
  for (i = 0; i < 3; ++i) s->tilt[i] = ussr_get_i8(c);
  /* WELCOME has checked n against the family's connector count */
  for (i = 0; i < n && i < USSR_MAX_CONNECTORS; ++i) s->proximity[i] = length > base ? ussr_get_u8(c) : 0;
  /* a connected partner counts as a receiver even if the simulator calls it not nearby */
  ussr_session.reach = (uint8_t)(s->nearby | s->connected);
  ussr_session.reach_known = 1;
}

uint8_t ussr_contacts_bit(uint8_t mask, uint8_t c, uint8_t count) {
  return (uint8_t)(c < ussr_session.connectors && c < count ? (mask >> c) & 1u : 0);
}

uint8_t ussr_contacts_proximity(UssrContacts* s, uint8_t c, uint8_t count, int8_t ready) {
  /* turn the sensor on once; readings come with the next tick */
  if (!(s->sense & USSR_SENSE_PROXIMITY) && ready == USSR_OK) {
    ussr_put_u8(ussr_out_begin(USSR_OP_SENSE), (uint8_t)(s->sense | USSR_SENSE_PROXIMITY));
    if (ussr_out_end() == USSR_OK) s->sense |= USSR_SENSE_PROXIMITY;
  }
  return c < ussr_session.connectors && c < count && c < USSR_MAX_CONNECTORS ? s->proximity[c] : 0;
}
