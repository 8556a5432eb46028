/* SPDX-License-Identifier: MIT */
/* The SDK transport of a module that runs on its own: this file plays the simulator's part of
 * the protocol on the MCU, through the protocol's codec. Frames the SDK writes are executed as they complete (commands
 * go to the drivers, LOG to the console); what the SDK reads is made here: WELCOME from the board's identity, and after
 * each SLEEP a TICK from the ms clock and the sensor drivers, followed by the packets the drivers received. The
 * controller source does not change. */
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

/* a frame for the SDK to read, from the codec's encoder status */
static void finish(const UssrCursor* c, int8_t status) {
  if (status != USSR_OK) misuse();
  in_pos = 0, in_len = c->pos;
}

/* a string of the board's identity, at most max bytes of it */
static uint8_t length(const char* s, uint8_t max) {
  uint8_t n = 0;
  while (s && s[n] && n < max) ++n;
  return n;
}

static void make_welcome(void) {
  UssrCursor c = ussr_cursor(in, (uint16_t)sizeof in);
  UssrWelcome w;
  w.version = USSR_PROTOCOL_VERSION, w.module = id.module_id, w.module_count = id.module_count;
  w.seed = id.seed, w.time = board_millis(), w.family = id.family, w.connectors = id.connectors;
  w.joints = id.joints;
  w.name_size = length(id.name, USSR_MAX_NAME), w.name = (const uint8_t*)id.name;
  w.args_size = length(id.args, USSR_MAX_ARGS), w.args = (const uint8_t*)id.args;
  finish(&c, ussr_encode_welcome(&c, &w));
}

/* the connector part of the sensors, proximity once the SDK asked for it */
static void connectors(UssrConnectorSensors* k, const BoardSensors* s) {
  uint8_t i;
  k->connected = s->connected, k->latch = s->latch_moving, k->nearby = s->nearby;
  for (i = 0; i < 3; ++i) k->tilt[i] = s->tilt[i];
  k->proximity_count = (sense & USSR_SENSE_PROXIMITY) ? id.connectors : 0;
  for (i = 0; i < USSR_MAX_CONNECTORS; ++i) k->proximity[i] = s->proximity[i];
}

/* the family's sensor block into block; returns its length */
static uint8_t put_sensors(uint8_t* block, const BoardSensors* s) {
  UssrCursor c = ussr_cursor(block, USSR_MAX_SENSOR_BYTES);
  int8_t st;
  if (id.family == USSR_FAMILY_MTRAN) {
    UssrMtranSensors m;
    uint8_t j;
    for (j = 0; j < USSR_MTRAN_JOINTS; ++j) m.angle[j] = s->angle[j], m.speed[j] = s->speed[j];
    m.flags = s->rotating;
    connectors(&m.connectors, s);
    st = ussr_encode_mtran_sensors(&c, &m);
  } else {
    UssrAtronSensors a;
    a.angle = s->angle[0], a.speed = s->speed[0], a.flags = s->rotating;
    connectors(&a.connectors, s);
    st = ussr_encode_atron_sensors(&c, &a);
  }
  if (st != USSR_OK) misuse();
  return (uint8_t)c.pos;
}

/* after SLEEP: idle until the wake time, a packet or idleness (as the SLEEP flags say) */
static void make_tick(void) {
  BoardSensors s;
  uint8_t block[USSR_MAX_SENSOR_BYTES];
  UssrCursor c = ussr_cursor(in, (uint16_t)sizeof in);
  UssrTick t;
  for (;;) {
    board_sensors(&s);
    if (board_millis() >= wake) break; /* as the simulator compares: USSR_FOREVER never comes */
    if ((wake_flags & USSR_SLEEP_WAKE_ON_PACKET) && board_packets_waiting()) break;
    if ((wake_flags & USSR_SLEEP_WAKE_ON_IDLE) && !s.rotating && !s.latch_moving) break;
    board_idle();
  }
  packets_due = board_packets_waiting();
  t.time = board_millis(), t.packets = packets_due, t.sensors = block;
  t.sensor_size = put_sensors(block, &s);
  finish(&c, ussr_encode_tick(&c, &t));
}

static void make_packet(void) {
  uint8_t data[USSR_MAX_PACKET], channel = 0, size = board_receive(&channel, data);
  UssrCursor c = ussr_cursor(in, (uint16_t)sizeof in);
  UssrPacket p;
  p.channel = channel, p.size = size, p.data = data;
  finish(&c, ussr_encode_packet(&c, &p));
  --packets_due;
}

void ussr_transport_read(uint8_t* data, uint16_t n) {
  while (n--) {
    if (in_pos == in_len) {
      if (packets_due)
        make_packet();
      else if (state == SEND_WELCOME)
        make_welcome(), state = SLEEPING, wake = 0, wake_flags = 0;
      else if (state == SLEEPING)
        make_tick();
      else
        misuse();
    }
    *data++ = in[in_pos++];
  }
}

/* ---- what the SDK writes ------------------------------------------------------------------ */

/* one complete frame from the SDK (length + opcode + payload in out), decoded by the codec */
static void execute(void) {
  UssrMessage m;
  if (ussr_decode_message(out + 2, (uint16_t)(out_len - 2), &m) != USSR_OK) misuse();
  switch (m.op) {
    case USSR_OP_HELLO:
      state = SEND_WELCOME;
      break;
    case USSR_OP_SLEEP:
      wake = m.u.sleep.wake, wake_flags = m.u.sleep.flags;
      break;
    case USSR_OP_ROTATE_TO:
      board_joint_rotate_to(m.u.rotate_to.joint, m.u.rotate_to.angle, m.u.rotate_to.dir);
      break;
    case USSR_OP_ROTATE_CONTINUOUS:
      board_joint_rotate_continuous(m.u.rotate_continuous.joint, m.u.rotate_continuous.speed);
      break;
    case USSR_OP_STOP:
      board_joint_stop(m.u.value);
      break;
    case USSR_OP_CONNECT:
      board_latch(m.u.value, 1);
      break;
    case USSR_OP_DISCONNECT:
      board_latch(m.u.value, 0);
      break;
    case USSR_OP_SEND:
      board_send(m.u.packet.channel, m.u.packet.data, m.u.packet.size);
      break;
    case USSR_OP_LOG:
      /* the text ends the frame (at out + 4); out has room for its NUL */
      out[4 + m.u.text.size] = 0;
      board_console_write((const char*)out + 4);
      board_console_write("\n");
      break;
    case USSR_OP_SENSE:
      sense = m.u.value;
      break;
    case USSR_OP_BYE:
      break; /* ussr_transport_exit follows */
    default:
      misuse(); /* a frame the simulator sends */
  }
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
