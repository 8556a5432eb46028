/* SPDX-License-Identifier: MIT */
/* The controller wire protocol: every opcode, the direction it travels, and its portable C99 codec
 * (one encode and one decode function per message). Shared by the controller SDK, the simulator,
 * the board layers and the tests; nothing else is shared, and nothing else encodes a frame.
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
#define USSR_MAX_LOG 160           /* longest LOG text the SDK sends [bytes] */
#define USSR_ANY_MODULE 0xFFFF     /* HELLO module id: take the first module nobody has claimed */
#define USSR_MAX_TOKEN 32          /* longest HELLO token [bytes] */
#define USSR_MAX_TURN_FRAMES 1024  /* most command frames in one turn (a bound on a flood) */
#define USSR_CHANNEL_RADIO 0xFF    /* channel number of the radio broadcast (IR channels = connectors) */
#define USSR_MAX_CONNECTORS 8      /* most connectors of any family (one bit each in the masks) */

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
  USSR_OP_PACKET = 0x11,           /* S->C: u8 channel, u8 size (0..USSR_MAX_PACKET), size bytes (an
                                      inbound message) */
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
 *   then the connector part (below). */
#define USSR_ATRON_SENSOR_BYTES 15      /* the block without proximity [bytes] */
#define USSR_ATRON_CONNECTORS 8         /* an ATRON's connectors */
#define USSR_ATRON_ROTATING 0x01

/* M-TRAN sensor block of TICK, in this order:
 *   f32 angle of joint 0, f32 angle of joint 1 [rad, -pi/2..pi/2], f32 speed of joint 0,
 *   f32 speed of joint 1 [rad/s], u8 flags (USSR_MTRAN_ROTATING_0, USSR_MTRAN_ROTATING_1),
 *   then the connector part (below), whose tilt is the link's. */
#define USSR_MTRAN_SENSOR_BYTES 23      /* the block without proximity [bytes] */
#define USSR_MTRAN_CONNECTORS 6         /* an M-TRAN's connectors */
#define USSR_MTRAN_JOINTS 2             /* an M-TRAN's joints */
#define USSR_MTRAN_ROTATING_0 0x01      /* joint 0 (north block) is moving under a command */
#define USSR_MTRAN_ROTATING_1 0x02      /* joint 1 (south block) is moving under a command */

/* The connector part that ends every family's sensor block: u8 connected mask, u8 latch-moving
 * mask (connecting or disconnecting), u8 nearby mask (connected, or a compatible connector within
 * reach), i8 tilt x, i8 tilt y, i8 tilt z [deg], then, if USSR_SENSE_PROXIMITY is on, u8
 * proximity per connector (0 nothing .. 255 touching). */
#define USSR_CONNECTOR_SENSOR_BYTES 6   /* the connector part without proximity [bytes] */
#define USSR_MAX_SENSOR_BYTES 29        /* the largest block of any family, with proximity [bytes] */

/* ---- status codes ------------------------------------------------------------------------ */

typedef enum {
  USSR_OK = 0,            /* success */
  USSR_E_SPACE = -1,      /* the buffer is too small for the value or frame */
  USSR_E_SHORT = -2,      /* the input ended inside a value or frame */
  USSR_E_FRAME = -3,      /* a frame length is zero or above USSR_MAX_FRAME */
  USSR_E_LONG = -4,       /* bytes are left after the message's last field */
  USSR_E_LIMIT = -5,      /* a length or count field is above its limit (or a required one is 0) */
  USSR_E_OPCODE = -6,     /* the opcode is unknown, or not the message this decoder reads */
  USSR_E_OTHER_VERSION = -7 /* the message is of another protocol version: only its version was read */
} UssrStatus;

/** A one-line English description of a status code (host diagnostics; "unknown status" if none). */
const char* ussr_status_text(int8_t status);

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

/* ---- the opcode table --------------------------------------------------------------------- */

#define USSR_TO_SIMULATOR 0x01   /* direction bit: the controller sends it */
#define USSR_TO_CONTROLLER 0x02  /* direction bit: the simulator sends it */

/** What the protocol says about one opcode. */
typedef struct {
  uint8_t op;         /* USSR_OP_* */
  uint8_t direction;  /* USSR_TO_SIMULATOR and/or USSR_TO_CONTROLLER */
  uint8_t payload;    /* payload bytes of its fixed fields (all of it unless variable) */
  uint8_t variable;   /* 1 if length-prefixed bytes follow the fixed fields */
  const char* name;   /* "HELLO", "TICK", ... */
} UssrOpcodeInfo;

/** The table entry of opcode op, or NULL if the protocol has no such opcode. */
const UssrOpcodeInfo* ussr_opcode_info(uint8_t op);
/** The i-th entry of the opcode table (0 .. count - 1), or NULL past its end. */
const UssrOpcodeInfo* ussr_opcode_at(uint8_t i);

/* ---- messages ------------------------------------------------------------------------------
 * Each message has ussr_encode_<name>(cursor, message), which appends the whole frame (length,
 * opcode, payload) at the cursor and returns USSR_OK, USSR_E_SPACE, USSR_E_LIMIT (a length field
 * over its limit: nothing malformed is ever written) or USSR_E_FRAME; and ussr_decode_<name>(payload,
 * n, message), which reads a frame's payload (the n bytes after the opcode) and returns USSR_OK,
 * USSR_E_SHORT, USSR_E_LONG, USSR_E_LIMIT or USSR_E_OTHER_VERSION. Decoded byte strings point into
 * the payload (no copy, no malloc); fields read before an error keep their values. */

/** HELLO: the controller's first frame. */
typedef struct {
  uint16_t version;       /* the sender's USSR_PROTOCOL_VERSION */
  uint16_t module;        /* module id asked for, or USSR_ANY_MODULE */
  uint8_t token_size;     /* token bytes (0..USSR_MAX_TOKEN) */
  const uint8_t* token;   /* the module's secret (USSR_TOKEN) */
} UssrHello;

/** WELCOME: the module's facts. */
typedef struct {
  uint16_t version;       /* the sender's USSR_PROTOCOL_VERSION */
  uint16_t module;        /* this module's index */
  uint16_t module_count;  /* modules in the simulation */
  uint32_t seed;          /* the controller's random seed */
  uint32_t time;          /* simulated time [ms] */
  uint8_t family;         /* USSR_FAMILY_* */
  uint8_t connectors;     /* connector count (<= the family's, <= USSR_MAX_CONNECTORS) */
  uint8_t joints;         /* joint count */
  uint8_t name_size;      /* module name bytes (0..USSR_MAX_NAME) */
  const uint8_t* name;    /* module name, not NUL-terminated */
  uint8_t args_size;      /* argument bytes (0..USSR_MAX_ARGS) */
  const uint8_t* args;    /* controller arguments, not NUL-terminated */
} UssrWelcome;

/** REFUSE (why the session was refused) and LOG (a line of the controller's log): a text. */
typedef struct {
  uint8_t size;           /* text bytes */
  const uint8_t* text;    /* not NUL-terminated */
} UssrString;

/** TICK: the start of a controller's turn. */
typedef struct {
  uint32_t time;          /* simulated time [ms] */
  uint8_t packets;        /* PACKET frames that follow */
  uint8_t sensor_size;    /* sensor block bytes */
  const uint8_t* sensors; /* the family's sensor block (ussr_decode_atron_sensors, ...) */
} UssrTick;

/** PACKET (inbound, 0..USSR_MAX_PACKET bytes) and SEND (outbound, 1..USSR_MAX_PACKET bytes). */
typedef struct {
  uint8_t channel;        /* IR channel (connector) or USSR_CHANNEL_RADIO */
  uint8_t size;           /* payload bytes */
  const uint8_t* data;    /* the payload */
} UssrPacket;

/** SLEEP: the end of a controller's turn. */
typedef struct {
  uint32_t wake;          /* wake time [ms] (<= now: the next step) */
  uint8_t flags;          /* USSR_SLEEP_* */
} UssrSleep;

/** ROTATE_TO: move a joint to an angle. */
typedef struct {
  uint8_t joint;          /* joint index */
  float angle;            /* target [rad] */
  int8_t dir;             /* 0 shortest, 1 positive, -1 negative */
} UssrRotateTo;

/** ROTATE_CONTINUOUS: turn a joint at a speed. */
typedef struct {
  uint8_t joint;          /* joint index */
  float speed;            /* [fraction of the maximum, -1..1] */
} UssrRotateContinuous;

/** Append a HELLO frame. */
int8_t ussr_encode_hello(UssrCursor* c, const UssrHello* m);
/** Decode a HELLO payload (the version first: another one is USSR_E_OTHER_VERSION). */
int8_t ussr_decode_hello(const uint8_t* p, uint16_t n, UssrHello* m);
/** Append a WELCOME frame. */
int8_t ussr_encode_welcome(UssrCursor* c, const UssrWelcome* m);
/** Decode a WELCOME payload (the version first: another one is USSR_E_OTHER_VERSION). */
int8_t ussr_decode_welcome(const uint8_t* p, uint16_t n, UssrWelcome* m);
/** Append a REFUSE frame. */
int8_t ussr_encode_refuse(UssrCursor* c, const UssrString* m);
/** Decode a REFUSE payload. */
int8_t ussr_decode_refuse(const uint8_t* p, uint16_t n, UssrString* m);
/** Append a TICK frame (its sensor block already encoded). */
int8_t ussr_encode_tick(UssrCursor* c, const UssrTick* m);
/** Decode a TICK payload (the sensor block stays raw: its family decodes it). */
int8_t ussr_decode_tick(const uint8_t* p, uint16_t n, UssrTick* m);
/** Append a PACKET frame. */
int8_t ussr_encode_packet(UssrCursor* c, const UssrPacket* m);
/** Decode a PACKET payload. */
int8_t ussr_decode_packet(const uint8_t* p, uint16_t n, UssrPacket* m);
/** Append a SLEEP frame. */
int8_t ussr_encode_sleep(UssrCursor* c, const UssrSleep* m);
/** Decode a SLEEP payload. */
int8_t ussr_decode_sleep(const uint8_t* p, uint16_t n, UssrSleep* m);
/** Append a ROTATE_TO frame. */
int8_t ussr_encode_rotate_to(UssrCursor* c, const UssrRotateTo* m);
/** Decode a ROTATE_TO payload. */
int8_t ussr_decode_rotate_to(const uint8_t* p, uint16_t n, UssrRotateTo* m);
/** Append a ROTATE_CONTINUOUS frame. */
int8_t ussr_encode_rotate_continuous(UssrCursor* c, const UssrRotateContinuous* m);
/** Decode a ROTATE_CONTINUOUS payload. */
int8_t ussr_decode_rotate_continuous(const uint8_t* p, uint16_t n, UssrRotateContinuous* m);
/** Append a frame whose payload is one u8: op is STOP (joint), CONNECT, DISCONNECT (connector) or
 *  SENSE (USSR_SENSE_* bits). */
int8_t ussr_encode_u8(UssrCursor* c, UssrOpcode op, uint8_t v);
/** Decode a payload of one u8 (STOP, CONNECT, DISCONNECT, SENSE). */
int8_t ussr_decode_u8(const uint8_t* p, uint16_t n, uint8_t* v);
/** Append a SEND frame. */
int8_t ussr_encode_send(UssrCursor* c, const UssrPacket* m);
/** Decode a SEND payload. */
int8_t ussr_decode_send(const uint8_t* p, uint16_t n, UssrPacket* m);
/** Append a LOG frame. */
int8_t ussr_encode_log(UssrCursor* c, const UssrString* m);
/** Decode a LOG payload. */
int8_t ussr_decode_log(const uint8_t* p, uint16_t n, UssrString* m);
/** Append a BYE frame. */
int8_t ussr_encode_bye(UssrCursor* c);
/** Decode a BYE payload (it has none). */
int8_t ussr_decode_bye(const uint8_t* p, uint16_t n);

/** Any message, tagged with its opcode (what a reader of any frame gets). */
typedef struct {
  uint8_t op;                                 /* USSR_OP_*: which member is set */
  union {
    UssrHello hello;                          /* HELLO */
    UssrWelcome welcome;                      /* WELCOME */
    UssrString text;                          /* REFUSE, LOG */
    UssrTick tick;                            /* TICK */
    UssrPacket packet;                        /* PACKET, SEND */
    UssrSleep sleep;                          /* SLEEP */
    UssrRotateTo rotate_to;                   /* ROTATE_TO */
    UssrRotateContinuous rotate_continuous;   /* ROTATE_CONTINUOUS */
    uint8_t value;                            /* STOP, CONNECT, DISCONNECT (index), SENSE (bits) */
  } u;                                        /* nothing for BYE */
} UssrMessage;

/** Decode one frame's opcode and payload (length bytes, as ussr_frame_peek gives) into m; as the
 *  message's decoder returns, or USSR_E_OPCODE for an opcode the protocol does not have. */
int8_t ussr_decode_message(const uint8_t* frame, uint16_t length, UssrMessage* m);
/** Append the frame of m with its message's encoder; USSR_E_OPCODE for an unknown opcode. */
int8_t ussr_encode_message(UssrCursor* c, const UssrMessage* m);

/* ---- sensor blocks (the bytes of TICK's sensor block, no frame) ----------------------------- */

/** The connector part of every family's sensor block. */
typedef struct {
  uint8_t connected;                        /* bit c: connector c connected */
  uint8_t latch;                            /* bit c: latch c connecting or disconnecting */
  uint8_t nearby;                           /* bit c: a compatible connector within reach of c */
  int8_t tilt[3];                           /* tilt x, y, z [deg] */
  uint8_t proximity_count;                  /* proximity bytes: 0 (not sensed) or the connectors */
  uint8_t proximity[USSR_MAX_CONNECTORS];   /* per connector, 0 nothing .. 255 touching */
} UssrConnectorSensors;

/** An ATRON's sensor block. */
typedef struct {
  float angle;                              /* joint angle [rad, (-pi, pi]] */
  float speed;                              /* joint speed [rad/s] */
  uint8_t flags;                            /* USSR_ATRON_ROTATING */
  UssrConnectorSensors connectors;          /* connector masks, tilt, proximity */
} UssrAtronSensors;

/** An M-TRAN's sensor block. */
typedef struct {
  float angle[USSR_MTRAN_JOINTS];           /* joint angles [rad, -pi/2..pi/2] */
  float speed[USSR_MTRAN_JOINTS];           /* joint speeds [rad/s] */
  uint8_t flags;                            /* USSR_MTRAN_ROTATING_0, USSR_MTRAN_ROTATING_1 */
  UssrConnectorSensors connectors;          /* connector masks, tilt of the link, proximity */
} UssrMtranSensors;

/** The sensor block bytes of a family without proximity (0 for an unknown family). */
uint8_t ussr_sensor_bytes(uint8_t family);
/** The most connectors a module of the family has (0 for an unknown family). */
uint8_t ussr_family_connectors(uint8_t family);
/** The family's name for diagnostics ("ATRON", "M-TRAN"; "unknown family" otherwise). */
const char* ussr_family_name(uint8_t family);
/** Decode only the connector part of a family's sensor block of n bytes (checked as by
 *  ussr_check_sensors): what a reader that knows no family's joints needs. */
int8_t ussr_decode_connector_sensors(const uint8_t* p, uint8_t n, uint8_t family, uint8_t connectors,
                                     UssrConnectorSensors* s);
/** Whether a sensor block of n bytes fits the family with this many connectors (the base size, or
 *  the base plus one proximity byte per connector); returns USSR_OK, USSR_E_SHORT, USSR_E_LONG or
 *  USSR_E_LIMIT (an unknown family, or more connectors than it has). */
int8_t ussr_check_sensors(uint8_t family, uint8_t connectors, uint8_t n);
/** Append an ATRON sensor block (proximity_count bytes of proximity after the connector part). */
int8_t ussr_encode_atron_sensors(UssrCursor* c, const UssrAtronSensors* s);
/** Decode an ATRON sensor block of n bytes for a module with this many connectors. */
int8_t ussr_decode_atron_sensors(const uint8_t* p, uint8_t n, uint8_t connectors, UssrAtronSensors* s);
/** Append an M-TRAN sensor block. */
int8_t ussr_encode_mtran_sensors(UssrCursor* c, const UssrMtranSensors* s);
/** Decode an M-TRAN sensor block of n bytes for a module with this many connectors. */
int8_t ussr_decode_mtran_sensors(const uint8_t* p, uint8_t n, uint8_t connectors, UssrMtranSensors* s);

#ifdef __cplusplus
}
#endif

#endif /* USSR_PROTOCOL_H */
