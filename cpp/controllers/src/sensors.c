/* SPDX-License-Identifier: MIT */
/* The connector part of every family's sensor block (protocol.h): connector masks, tilt and
 * proximity, read the same way by each family's API. */
#include "sdk.h"

uint8_t ussr_sensors_bit(uint8_t mask, uint8_t c, uint8_t count) {
  return (uint8_t)(c < ussr_session.connectors && c < count ? (mask >> c) & 1u : 0);
}

uint8_t ussr_sensors_proximity(const UssrConnectorSensors* s, uint8_t c, uint8_t count, int8_t ready) {
  UssrSession* ss = &ussr_session;
  /* turn the sensor on once; readings come with the next tick */
  if (!(ss->sense & USSR_SENSE_PROXIMITY) && ready == USSR_OK &&
      ussr_out_end(ussr_encode_u8(ussr_out(), USSR_OP_SENSE, (uint8_t)(ss->sense | USSR_SENSE_PROXIMITY))) == USSR_OK)
    ss->sense |= USSR_SENSE_PROXIMITY;
  return c < ss->connectors && c < count && c < USSR_MAX_CONNECTORS ? s->proximity[c] : 0;
}
