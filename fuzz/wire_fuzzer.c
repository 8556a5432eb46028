/* SPDX-License-Identifier: MIT */
/* The libFuzzer harness of the wire codec's decoders (cpp/controllers/protocol), in C against the
 * codec itself, built by fuzz/native.sh with clang's coverage, AddressSanitizer and UBSan:
 *   build/fuzz-clang/wire_fuzzer [libFuzzer options] [CORPUS_DIR ...]
 * The input is what fuzz/harness.py's "wire" harness reads: a byte whose value modulo 10 is a
 * connector count, then a stream of frames, each found with ussr_frame_peek and decoded with
 * ussr_decode_message as the simulator and the SDK read them (each frame copied to a buffer of its
 * own size, so a read past its end is an ASan finding); then the rest of the input once more as one
 * frame's opcode and payload, so a mutation need not keep a length field consistent. Every TICK's
 * sensor block, and the rest of the input, are decoded as each family's block. A message or block that decodes must
 * encode back to exactly its bytes; anything else (a crash, a sanitizer report, a failed round trip) aborts. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "protocol.h"

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

/* a decoded message or block that does not encode back to its bytes */
static void differs(const char* what, const uint8_t* in, size_t n) {
  size_t i;
  fprintf(stderr, "wire_fuzzer: %s does not encode back to its %zu bytes:", what, n);
  for (i = 0; i < n; ++i) fprintf(stderr, " %02x", in[i]);
  fprintf(stderr, "\n");
  abort();
}

/* one sensor block of n bytes at p, as each family's, in a buffer of exactly its size */
static void sensors(const uint8_t* p, uint8_t n, uint8_t connectors) {
  uint8_t *b = (uint8_t*)malloc(n ? n : 1), out[USSR_MAX_SENSOR_BYTES];
  UssrAtronSensors a;
  UssrMtranSensors m;
  UssrConnectorSensors k;
  UssrCursor c;
  memcpy(b, p, n);
  if (ussr_decode_atron_sensors(b, n, connectors, &a) == USSR_OK) {
    c = ussr_cursor(out, sizeof out);
    if (ussr_encode_atron_sensors(&c, &a) != USSR_OK || c.pos != n || memcmp(out, b, n) != 0)
      differs("an ATRON sensor block", b, n);
  }
  if (ussr_decode_mtran_sensors(b, n, connectors, &m) == USSR_OK) {
    c = ussr_cursor(out, sizeof out);
    if (ussr_encode_mtran_sensors(&c, &m) != USSR_OK || c.pos != n || memcmp(out, b, n) != 0)
      differs("an M-TRAN sensor block", b, n);
  }
  (void)ussr_decode_connector_sensors(b, n, USSR_FAMILY_ATRON, connectors, &k);
  (void)ussr_decode_connector_sensors(b, n, (uint8_t)(connectors & 3), connectors, &k);
  free(b);
}

/* one frame's opcode and payload (length bytes at body), in a buffer of exactly its size */
static void decode_one(const uint8_t* body, uint16_t length, uint8_t connectors) {
  uint8_t* frame = (uint8_t*)malloc(length ? length : 1);
  uint8_t out[USSR_MAX_FRAME + 2];
  UssrMessage m;
  UssrCursor c;
  memcpy(frame, body, length);
  if (ussr_decode_message(frame, length, &m) == USSR_OK) {
    c = ussr_cursor(out, sizeof out);
    if (ussr_encode_message(&c, &m) != USSR_OK || c.pos != length + 2u || memcmp(out + 2, frame, length) != 0)
      differs("a frame", frame, length);
    if (m.op == USSR_OP_TICK) sensors(m.u.tick.sensors, m.u.tick.sensor_size, connectors);
  }
  free(frame);
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  size_t pos = 1;
  uint8_t connectors;
  if (size < 1 || size > 65535) return 0;
  connectors = (uint8_t)(data[0] % 10);
  /* a stream of frames, as a reader of the socket finds them */
  while (pos < size) {
    uint16_t length = 0;
    if (ussr_frame_peek(data + pos, (uint16_t)(size - pos > 65535 ? 65535 : size - pos), &length) != USSR_OK) break;
    decode_one(data + pos + 2, length, connectors);
    pos += 2u + length;
  }
  /* the rest of the input as one frame's opcode and payload (no length field to keep consistent),
   * and as one sensor block */
  if (size - 1 <= USSR_MAX_FRAME) decode_one(data + 1, (uint16_t)(size - 1), connectors);
  if (size - 1 <= 255) sensors(data + 1, (uint8_t)(size - 1), connectors);
  return 0;
}
