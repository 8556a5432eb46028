/* SPDX-License-Identifier: MIT */
/* The SDK transport of a module that runs on its own: this file plays the simulator's part of
 * protocol v1 on the MCU. Frames the SDK writes are executed as they complete (commands go to
 * the drivers, LOG to the console); what the SDK reads is made here: WELCOME from the board's
 * identity, and after each SLEEP a TICK from the ms clock and the sensor drivers, followed by
 * the packets the drivers received. The controller source does not change. */
#include "board.h"
#include "protocol.h"
#include "ussr/ussr.h"

/* the frame the SDK is writing, executed when complete (length + opcode + payload) */
static uint8_t out[USSR_MAX_FRAME + 3];
static uint16_t out_len;
/* the frame the SDK is reading, and how many PACKET frames still follow the last TICK */
static uint8_t in[USSR_MAX_FRAME + 2];
static uint16_t in_pos, in_len;
static uint8_t packets_due;
/* the session: what comes next, the sleep the SDK asked for, and the module's facts */
enum { WAIT_HELLO, SEND_WELCOME, SLEEPING };
static uint8_t state;
static uint32_t wake;
static uint8_t wake_flags, sense;
static BoardIdentity id;

USSR_NORETURN static void misuse(void) {
  /* the SDK itself broke protocol: cannot happen with an unmodified SDK */
  ussr_transport_exit(USSR_EXIT_PROTOCOL, "board: the SDK sent a malformed or unexpected frame");
}

/* the local peer takes any HELLO */
uint8_t ussr_transport_token(uint8_t* buf, uint8_t max) {
  (void)buf, (void)max;
  return 0;
}

uint16_t ussr_transport_open(void) {
  board_init();
  board_clock_start();
  board_drivers_init();
  board_identity(&id);
  out_len = in_pos = in_len = packets_due = 0;
  state = WAIT_HELLO, sense = 0;
  return id.module_id;
}

/* ---- what the SDK reads ------------------------------------------------------------------- */

static UssrCursor begin(UssrOpcode op, uint16_t* start) {
  UssrCursor c = ussr_cursor(in, (uint16_t)sizeof in);
  *start = ussr_frame_begin(&c, op);
  return c;
}

static void finish(UssrCursor* c, uint16_t start) {
  if (ussr_frame_end(c, start) != USSR_OK) misuse();
  in_pos = 0, in_len = c->pos;
}

static void put_string(UssrCursor* c, const char* s, uint8_t max) {
  uint8_t n = 0;
  while (s && s[n] && n < max) ++n;
  ussr_put_u8(c, n);
  ussr_put_bytes(c, (const uint8_t*)s, n);
}

static void make_welcome(void) {
  uint16_t start;
  UssrCursor c = begin(USSR_OP_WELCOME, &start);
  ussr_put_u16(&c, USSR_PROTOCOL_VERSION);
  ussr_put_u16(&c, id.module_id);
  ussr_put_u16(&c, id.module_count);
  ussr_put_u32(&c, id.seed);
  ussr_put_u32(&c, board_millis());
  ussr_put_u8(&c, id.family);
  ussr_put_u8(&c, id.connectors);
  ussr_put_u8(&c, id.joints);
  put_string(&c, id.name, USSR_MAX_NAME);
  put_string(&c, id.args, USSR_MAX_ARGS);
  finish(&c, start);
}

/* the family's sensor block (protocol.h), without its length byte */
static uint8_t put_sensors(UssrCursor* c, const BoardSensors* s) {
  uint16_t from = c->pos;
  uint8_t k, joints = id.family == USSR_FAMILY_MTRAN ? 2 : 1;
  for (k = 0; k < joints; ++k) ussr_put_f32(c, s->angle[k]);
  for (k = 0; k < joints; ++k) ussr_put_f32(c, s->speed[k]);
  ussr_put_u8(c, s->rotating);
  ussr_put_u8(c, s->connected);
  ussr_put_u8(c, s->latch_moving);
  ussr_put_u8(c, s->nearby);
  for (k = 0; k < 3; ++k) ussr_put_i8(c, s->tilt[k]);
  if (sense & USSR_SENSE_PROXIMITY)
    for (k = 0; k < id.connectors && k < 8; ++k) ussr_put_u8(c, s->proximity[k]);
  return (uint8_t)(c->pos - from);
}

/* after SLEEP: idle until the wake time, a packet or idleness (as the SLEEP flags say) */
static void make_tick(void) {
  BoardSensors s;
  uint16_t start, length_at;
  UssrCursor c;
  for (;;) {
    board_sensors(&s);
    if (board_millis() >= wake) break; /* as the simulator compares: USSR_FOREVER never comes */
    if ((wake_flags & USSR_SLEEP_WAKE_ON_PACKET) && board_packets_waiting()) break;
    if ((wake_flags & USSR_SLEEP_WAKE_ON_IDLE) && !s.rotating && !s.latch_moving) break;
    board_idle();
  }
  c = begin(USSR_OP_TICK, &start);
  ussr_put_u32(&c, board_millis());
  packets_due = board_packets_waiting();
  ussr_put_u8(&c, packets_due);
  length_at = c.pos;
  ussr_put_u8(&c, 0);
  in[length_at] = put_sensors(&c, &s);
  finish(&c, start);
}

static void make_packet(void) {
  uint8_t data[USSR_MAX_PACKET], channel = 0, size = board_receive(&channel, data);
  uint16_t start;
  UssrCursor c = begin(USSR_OP_PACKET, &start);
  ussr_put_u8(&c, channel);
  ussr_put_u8(&c, size);
  ussr_put_bytes(&c, data, size);
  finish(&c, start);
  --packets_due;
}

void ussr_transport_read(uint8_t* data, uint16_t n) {
  while (n--) {
    if (in_pos == in_len) {
      if (packets_due) make_packet();
      else if (state == SEND_WELCOME) make_welcome(), state = SLEEPING, wake = 0, wake_flags = 0;
      else if (state == SLEEPING) make_tick();
      else misuse();
    }
    *data++ = in[in_pos++];
  }
}

/* ---- what the SDK writes ------------------------------------------------------------------ */

/* one complete frame from the SDK: op at out[2], payload after it */
static void execute(void) {
  UssrCursor c = ussr_cursor(out + 3, (uint16_t)(out_len - 3));
  uint8_t op = out[2], k, size;
  switch (op) {
    case USSR_OP_HELLO: state = SEND_WELCOME; break;
    case USSR_OP_SLEEP:
      wake = ussr_get_u32(&c), wake_flags = ussr_get_u8(&c);
      break;
    case USSR_OP_ROTATE_TO: {
      float angle;
      k = ussr_get_u8(&c), angle = ussr_get_f32(&c);
      board_joint_rotate_to(k, angle, ussr_get_i8(&c));
      break;
    }
    case USSR_OP_ROTATE_CONTINUOUS:
      k = ussr_get_u8(&c);
      board_joint_rotate_continuous(k, ussr_get_f32(&c));
      break;
    case USSR_OP_STOP: board_joint_stop(ussr_get_u8(&c)); break;
    case USSR_OP_CONNECT: board_latch(ussr_get_u8(&c), 1); break;
    case USSR_OP_DISCONNECT: board_latch(ussr_get_u8(&c), 0); break;
    case USSR_OP_SEND:
      k = ussr_get_u8(&c), size = ussr_get_u8(&c);
      board_send(k, out + 5, size);
      break;
    case USSR_OP_LOG:
      /* the text ends the frame; out has room for its NUL */
      size = ussr_get_u8(&c);
      out[4 + size] = 0;
      board_console_write((const char*)out + 4);
      board_console_write("\n");
      break;
    case USSR_OP_SENSE: sense = ussr_get_u8(&c); break;
    case USSR_OP_BYE: break; /* ussr_transport_exit follows */
    default: misuse();
  }
  if (c.status != USSR_OK) misuse();
}

void ussr_transport_write(const uint8_t* data, uint16_t n) {
  uint16_t length = 0;
  while (n--) {
    out[out_len++] = *data++;
    if (out_len < 2) continue;
    if (ussr_frame_peek(out, out_len, &length) == USSR_E_FRAME) misuse();
    if (out_len == length + 2u) execute(), out_len = 0;
  }
}

void ussr_transport_flush(void) {}

void ussr_transport_note(const char* text) {
  board_console_write(text);
  board_console_write("\n");
}

void ussr_transport_exit(uint8_t code, const char* reason) {
  if (reason && *reason) ussr_transport_note(reason);
  board_halt(code);
}
