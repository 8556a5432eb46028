/* SPDX-License-Identifier: MIT */
/* The controller wire protocol: every opcode, the direction it travels, and portable C99
 * encode/decode. Shared by the controller SDK and the simulator; nothing else is shared.
 * Frames are [u16 length][u8 opcode][payload], little-endian, length counting opcode + payload. */
#ifndef USSR_PROTOCOL_H
#define USSR_PROTOCOL_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- version and limits ------------------------------------------------------------------ */

#define USSR_PROTOCOL_VERSION 2    /* bumped on any incompatible change (2: HELLO carries a token) */
#define USSR_MAX_FRAME 192         /* largest frame, opcode and payload [bytes] */
#define USSR_MAX_PACKET 128        /* largest IR or radio packet payload [bytes] */
#define USSR_MAX_NAME 31           /* longest module name in WELCOME [bytes] */
#define USSR_MAX_ARGS 127          /* longest controller argument string in WELCOME [bytes] */
#define USSR_MAX_LOG 160           /* longest LOG text [bytes] */
#define USSR_ANY_MODULE 0xFFFF     /* HELLO module id: take the first module nobody has claimed */
#define USSR_MAX_TOKEN 32          /* longest HELLO token [bytes] */
#define USSR_MAX_TURN_FRAMES 1024  /* most command frames in one turn (a bound on a flood) */
#define USSR_CHANNEL_RADIO 0xFF    /* channel number of the radio broadcast (IR channels = connectors) */

/* ---- opcodes (C = controller, S = simulator) -----------------------------------------------
 * Session: C connects and sends HELLO; S answers WELCOME (or REFUSE and closes). Then turns:
 * S sends TICK followed by the TICK's count of PACKET frames; C answers with up to
 * USSR_MAX_TURN_FRAMES command frames ended by exactly one SLEEP, and sends nothing more until
 * its next TICK (the simulator judges stray bytes at that TICK, a fixed point of simulated time). Commands take effect at the next physics step;
 * the TICK's sensors are those of the last step. S sends BYE when the run ends; C may send BYE
 * instead of SLEEP to leave (its module goes limp). */

typedef enum {
  USSR_OP_HELLO = 0x01,            /* C->S: u16 version, u16 module id (or USSR_ANY_MODULE), u8 token
                                      length (0..USSR_MAX_TOKEN), token: the secret the simulator gave
                                      the module's controller (USSR_TOKEN), so no other process can
                                      claim the module */
  USSR_OP_WELCOME = 0x02,          /* S->C: u16 version, u16 module id, u16 module count, u32 seed,
                                      u32 time [ms], u8 family, u8 connectors, u8 joints,
                                      u8 name length, name, u8 args length, args */
  USSR_OP_REFUSE = 0x03,           /* S->C: u8 reason length, reason text; the simulator then closes */
  USSR_OP_TICK = 0x10,             /* S->C: u32 time [ms], u8 packets that follow, u8 sensor length,
                                      sensor block of the family (below) */
  USSR_OP_PACKET = 0x11,           /* S->C: u8 channel, u8 size, size bytes (an inbound message) */
  USSR_OP_SLEEP = 0x20,            /* C->S: u32 wake time [ms] (<= now: next step), u8 flags
                                      (USSR_SLEEP_*); ends the controller's turn */
  USSR_OP_ROTATE_TO = 0x21,        /* C->S: u8 joint, f32 angle [rad, any finite value, wrapped],
                                      i8 direction (0 shortest, 1 +, -1 -) */
  USSR_OP_ROTATE_CONTINUOUS = 0x22,/* C->S: u8 joint, f32 speed [fraction of max, -1..1] */
  USSR_OP_STOP = 0x23,             /* C->S: u8 joint; stop and hold */
  USSR_OP_CONNECT = 0x24,          /* C->S: u8 connector */
  USSR_OP_DISCONNECT = 0x25,       /* C->S: u8 connector */
  USSR_OP_SEND = 0x26,             /* C->S: u8 channel (connector, or USSR_CHANNEL_RADIO), u8 size
                                      (1..USSR_MAX_PACKET), bytes */
  USSR_OP_LOG = 0x27,              /* C->S: u8 length, text */
  USSR_OP_SENSE = 0x28,            /* C->S: u8 optional sensors to include in TICK (USSR_SENSE_*) */
  USSR_OP_BYE = 0x30               /* both: the sender is leaving; no payload */
} UssrOpcode;

/* SLEEP flags */
#define USSR_SLEEP_WAKE_ON_PACKET 0x01  /* wake before the deadline when a packet arrives */
#define USSR_SLEEP_WAKE_ON_IDLE 0x02    /* wake before the deadline once no joint turns and no latch moves */

/* SENSE bits */
#define USSR_SENSE_PROXIMITY 0x01       /* append one proximity byte per connector to the sensor block */

/* module families (WELCOME) */
#define USSR_FAMILY_ATRON 1
#define USSR_FAMILY_MTRAN 2

/* ATRON sensor block of TICK, in this order:
 *   f32 angle [rad, (-pi, pi]], f32 speed [rad/s], u8 flags (USSR_ATRON_ROTATING),
 *   u8 connected mask, u8 latch-moving mask (connecting or disconnecting),
 *   u8 nearby mask (connected, or a compatible connector within reach), i8 tilt x, i8 tilt y,
 *   i8 tilt z [deg],
 *   then, if USSR_SENSE_PROXIMITY is on, u8 proximity per connector (0 nothing .. 255 touching). */
#define USSR_ATRON_SENSOR_BYTES 15      /* the block without proximity [bytes] */
#define USSR_ATRON_ROTATING 0x01

/* M-TRAN sensor block of TICK, in this order:
 *   f32 angle of joint 0, f32 angle of joint 1 [rad, -pi/2..pi/2], f32 speed of joint 0,
 *   f32 speed of joint 1 [rad/s], u8 flags (USSR_MTRAN_ROTATING_0, USSR_MTRAN_ROTATING_1),
 *   u8 connected mask, u8 latch-moving mask (connecting or disconnecting), u8 nearby mask
 *   (connected, or a compatible connector within reach), i8 tilt x, i8 tilt y, i8 tilt z of the
 *   link [deg],
 *   then, if USSR_SENSE_PROXIMITY is on, u8 proximity per connector (0 nothing .. 255 touching). */
#define USSR_MTRAN_SENSOR_BYTES 23      /* the block without proximity [bytes] */
#define USSR_MTRAN_ROTATING_0 0x01      /* joint 0 (north block) is moving under a command */
#define USSR_MTRAN_ROTATING_1 0x02      /* joint 1 (south block) is moving under a command */

/* ---- status codes ------------------------------------------------------------------------ */

typedef enum {
  USSR_OK = 0,          /* success */
  USSR_E_SPACE = -1,    /* the buffer is too small for the value or frame */
  USSR_E_SHORT = -2,    /* the input ended inside a value or frame */
  USSR_E_FRAME = -3     /* a frame length is zero or above USSR_MAX_FRAME */
} UssrStatus;

/* ---- cursors over byte buffers ------------------------------------------------------------ */

/** A write or read position in a caller-owned buffer; status sticks at the first error. */
typedef struct {
  uint8_t* data;   /* buffer start */
  uint16_t size;   /* buffer capacity [bytes] */
  uint16_t pos;    /* next byte to write or read */
  int8_t status;   /* USSR_OK or the first UssrStatus error */
} UssrCursor;

/** Make a cursor over size bytes at data, positioned at 0. */
UssrCursor ussr_cursor(uint8_t* data, uint16_t size);

/** Append an unsigned 8-bit value. */
void ussr_put_u8(UssrCursor* c, uint8_t v);
/** Append an unsigned 16-bit value, little-endian. */
void ussr_put_u16(UssrCursor* c, uint16_t v);
/** Append an unsigned 32-bit value, little-endian. */
void ussr_put_u32(UssrCursor* c, uint32_t v);
/** Append a signed 8-bit value. */
void ussr_put_i8(UssrCursor* c, int8_t v);
/** Append a 32-bit IEEE-754 float, little-endian. */
void ussr_put_f32(UssrCursor* c, float v);
/** Append n raw bytes. */
void ussr_put_bytes(UssrCursor* c, const uint8_t* p, uint16_t n);

/** Read an unsigned 8-bit value (0 after an error). */
uint8_t ussr_get_u8(UssrCursor* c);
/** Read an unsigned 16-bit little-endian value (0 after an error). */
uint16_t ussr_get_u16(UssrCursor* c);
/** Read an unsigned 32-bit little-endian value (0 after an error). */
uint32_t ussr_get_u32(UssrCursor* c);
/** Read a signed 8-bit value (0 after an error). */
int8_t ussr_get_i8(UssrCursor* c);
/** Read a 32-bit little-endian IEEE-754 float (0 after an error). */
float ussr_get_f32(UssrCursor* c);
/** Copy n raw bytes into p. */
void ussr_get_bytes(UssrCursor* c, uint8_t* p, uint16_t n);

/* ---- frames ------------------------------------------------------------------------------ */

/** Start a frame with this opcode; returns the position of its length field for ussr_frame_end. */
uint16_t ussr_frame_begin(UssrCursor* c, UssrOpcode op);
/** Close the frame begun at start by filling in its length; returns the cursor status. */
int8_t ussr_frame_end(UssrCursor* c, uint16_t start);
/** Find the frame at the start of n received bytes: sets *length (opcode + payload) and returns
 *  USSR_OK if it is complete, USSR_E_SHORT if more bytes are needed, USSR_E_FRAME if invalid. */
int8_t ussr_frame_peek(const uint8_t* data, uint16_t n, uint16_t* length);

#ifdef __cplusplus
}
#endif

#endif /* USSR_PROTOCOL_H */
