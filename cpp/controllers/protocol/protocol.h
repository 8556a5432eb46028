/* SPDX-License-Identifier: MIT */
/* The controller wire protocol: every message, the direction it travels, and its portable C99 codec.
 * Shared by the controller SDK, the simulator, the board layers and the tests; nothing else is
 * shared, and nothing else encodes a frame. Frames are [u16 length][u8 opcode][payload],
 * little-endian, length counting opcode + payload.
 *
 * Every message is one row of the message table (USSR_MESSAGES below) and its payload one field
 * list (USSR_PAYLOADS); the sensor blocks of TICK are the field lists of USSR_FAMILIES. The opcode
 * enum, the opcode table, the structs, the encode and decode functions (protocol.c), the Python
 * module ussr._core.protocol (cpp/bindings/protocol.cpp) and the tests of every row
 * (tests/controllers/test_protocol.c) are all expanded from these tables. */
#ifndef USSR_PROTOCOL_H
#define USSR_PROTOCOL_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- version and limits ------------------------------------------------------------------ */

#define USSR_PROTOCOL_VERSION 2   /* bumped on any incompatible change (2: HELLO carries a token) */
#define USSR_MAX_FRAME 192        /* largest frame, opcode and payload [bytes] */
#define USSR_MAX_PACKET 128       /* largest IR or radio packet payload [bytes] */
#define USSR_MAX_NAME 31          /* longest module name in WELCOME [bytes] */
#define USSR_MAX_ARGS 127         /* longest controller argument string in WELCOME [bytes] */
#define USSR_MAX_LOG 160          /* longest LOG text the SDK sends [bytes] */
#define USSR_ANY_MODULE 0xFFFF    /* HELLO module id: take the first module nobody has claimed */
#define USSR_MAX_TOKEN 32         /* longest HELLO token [bytes] */
#define USSR_MAX_TURN_FRAMES 1024 /* most command frames in one turn (a bound on a flood) */
#define USSR_CHANNEL_RADIO 0xFF   /* channel number of the radio broadcast (IR channels = connectors) */
#define USSR_MAX_CONNECTORS 8     /* most connectors of any family (one bit each in the masks) */

/* SLEEP flags */
#define USSR_SLEEP_WAKE_ON_PACKET 0x01 /* wake before the deadline when a packet arrives */
#define USSR_SLEEP_WAKE_ON_IDLE 0x02   /* wake before the deadline once no joint turns and no latch moves */

/* SENSE bits */
#define USSR_SENSE_PROXIMITY 0x01 /* append one proximity byte per connector to the sensor block */

/* module families (WELCOME), their connectors and joints */
#define USSR_FAMILY_ATRON 1
#define USSR_FAMILY_MTRAN 2
#define USSR_ATRON_CONNECTORS 8    /* an ATRON's connectors */
#define USSR_ATRON_ROTATING 0x01   /* the joint is moving under a command */
#define USSR_MTRAN_CONNECTORS 6    /* an M-TRAN's connectors */
#define USSR_MTRAN_JOINTS 2        /* an M-TRAN's joints */
#define USSR_MTRAN_ROTATING_0 0x01 /* joint 0 (north block) is moving under a command */
#define USSR_MTRAN_ROTATING_1 0x02 /* joint 1 (south block) is moving under a command */

/* ---- the message table ------------------------------------------------------------------------
 * Session: C (the controller) connects and sends HELLO; S (the simulator) answers WELCOME (or
 * REFUSE and closes). Then turns: S sends TICK followed by the TICK's count of PACKET frames; C
 * answers with up to USSR_MAX_TURN_FRAMES command frames ended by exactly one SLEEP, and sends
 * nothing more until its next TICK (the simulator judges stray bytes at that TICK, a fixed point of
 * simulated time). Commands take effect at the next physics step; the TICK's sensors are those of
 * the last step. S sends BYE when the run ends; C may send BYE instead of SLEEP to leave (its
 * module goes limp).
 *
 * A field list FIELDS(F, A, B, T) names a payload's fields in wire order, each one of
 *   F(T, kind, name, doc)          a number of a kind: U8, I8, U16, U32, F32 (IEEE-754), or VERSION
 *                                  (a u16, the sender's USSR_PROTOCOL_VERSION: a decoder reads
 *                                  nothing after another version, USSR_E_OTHER_VERSION, since the
 *                                  rest of another version's payload may be laid out differently)
 *   A(T, kind, name, count, doc)   count numbers of a kind (a member name[count])
 *   B(T, size, name, max, doc)     a u8 size (0..max, else USSR_E_LIMIT), then that many bytes
 *                                  (members uint8_t size and const uint8_t* name, not NUL-terminated;
 *                                  decoded, name points into the payload)
 * T is whatever an expansion needs (the struct, a prefix); doc is for people and the bindings. */

#define USSR_FIELDS_HELLO(F, A, B, T)                          \
  F(T, VERSION, version, "the sender's USSR_PROTOCOL_VERSION") \
  F(T, U16, module, "module id asked for, or USSR_ANY_MODULE") \
  B(T, token_size, token, USSR_MAX_TOKEN, "the module's secret (USSR_TOKEN): no other process can claim it")

#define USSR_FIELDS_WELCOME(F, A, B, T)                                             \
  F(T, VERSION, version, "the sender's USSR_PROTOCOL_VERSION")                      \
  F(T, U16, module, "this module's index")                                          \
  F(T, U16, module_count, "modules in the simulation")                              \
  F(T, U32, seed, "the controller's random seed")                                   \
  F(T, U32, time, "simulated time [ms]")                                            \
  F(T, U8, family, "USSR_FAMILY_*")                                                 \
  F(T, U8, connectors, "connector count (<= the family's, <= USSR_MAX_CONNECTORS)") \
  F(T, U8, joints, "joint count")                                                   \
  B(T, name_size, name, USSR_MAX_NAME, "module name")                               \
  B(T, args_size, args, USSR_MAX_ARGS, "controller arguments")

#define USSR_FIELDS_STRING(F, A, B, T) B(T, size, text, 0xff, "the text")

#define USSR_FIELDS_TICK(F, A, B, T)             \
  F(T, U32, time, "simulated time [ms]")         \
  F(T, U8, packets, "PACKET frames that follow") \
  B(T, sensor_size, sensors, 0xff, "the family's sensor block (USSR_FAMILIES)")

#define USSR_FIELDS_PACKET(F, A, B, T)                              \
  F(T, U8, channel, "IR channel (connector) or USSR_CHANNEL_RADIO") \
  B(T, size, data, USSR_MAX_PACKET, "the packet's bytes")

#define USSR_FIELDS_SLEEP(F, A, B, T)                       \
  F(T, U32, wake, "wake time [ms] (<= now: the next step)") \
  F(T, U8, flags, "USSR_SLEEP_*")

#define USSR_FIELDS_ROTATE_TO(F, A, B, T)                     \
  F(T, U8, joint, "joint index")                              \
  F(T, F32, angle, "target [rad, any finite value, wrapped]") \
  F(T, I8, dir, "0 shortest, 1 positive, -1 negative")

#define USSR_FIELDS_ROTATE_CONTINUOUS(F, A, B, T) \
  F(T, U8, joint, "joint index")                  \
  F(T, F32, speed, "[fraction of the maximum, -1..1]")

#define USSR_FIELDS_VALUE(F, A, B, T) \
  F(T, U8, value, "a joint (STOP), a connector (CONNECT, DISCONNECT) or USSR_SENSE_* bits (SENSE)")

/* The payloads: P(Type, member, FIELDS, doc) is the struct Type of the fields FIELDS, called
 * member in UssrMessage's union; V(ctype, member, FIELDS, doc) a payload of one number, a ctype
 * member of the union (FIELDS has one F of that type). */
#define USSR_PAYLOADS(P, V)                                                                         \
  P(UssrHello, hello, USSR_FIELDS_HELLO, "HELLO: the controller's first frame")                     \
  P(UssrWelcome, welcome, USSR_FIELDS_WELCOME, "WELCOME: the module's facts")                       \
  P(UssrString, text, USSR_FIELDS_STRING, "REFUSE (why the session was refused), LOG (a log line)") \
  P(UssrTick, tick, USSR_FIELDS_TICK, "TICK: the start of a controller's turn")                     \
  P(UssrPacket, packet, USSR_FIELDS_PACKET, "PACKET (inbound) and SEND (outbound)")                 \
  P(UssrSleep, sleep, USSR_FIELDS_SLEEP, "SLEEP: the end of a controller's turn")                   \
  P(UssrRotateTo, rotate_to, USSR_FIELDS_ROTATE_TO, "ROTATE_TO: move a joint to an angle")          \
  P(UssrRotateContinuous, rotate_continuous, USSR_FIELDS_ROTATE_CONTINUOUS,                         \
    "ROTATE_CONTINUOUS: turn a joint at a speed")                                                   \
  V(uint8_t, value, USSR_FIELDS_VALUE, "STOP, CONNECT, DISCONNECT, SENSE: one u8")

/* The messages, in opcode order: M(NAME, name, op, direction, Type, member, check, doc) is
 * USSR_OP_NAME = op, sent to direction (USSR_TO_SIMULATOR: by the controller, USSR_TO_CONTROLLER:
 * by the simulator), with the payload Type (member of UssrMessage's union), encoded by
 * ussr_encode_<name>(cursor, const Type*) and decoded by ussr_decode_<name>(payload, n, Type*);
 * check is none, or the rule check_<check> of protocol.c beyond the field list (the message's
 * status from the message and the status of its fields). E(NAME, name, op, direction, doc) is a message without
 * payload, ussr_encode_<name>(cursor) and ussr_decode_<name>(payload, n). */
#define USSR_MESSAGES(M, E)                                                                                          \
  M(HELLO, hello, 0x01, USSR_TO_SIMULATOR, UssrHello, hello, none, "the controller's first frame")                   \
  M(WELCOME, welcome, 0x02, USSR_TO_CONTROLLER, UssrWelcome, welcome, welcome, "the module's facts")                 \
  M(REFUSE, refuse, 0x03, USSR_TO_CONTROLLER, UssrString, text, none,                                                \
    "why the session was refused; the simulator then closes")                                                        \
  M(TICK, tick, 0x10, USSR_TO_CONTROLLER, UssrTick, tick, none,                                                      \
    "the start of a turn: time, the PACKETs that follow, the sensors")                                               \
  M(PACKET, packet, 0x11, USSR_TO_CONTROLLER, UssrPacket, packet, none,                                              \
    "an inbound message (0..USSR_MAX_PACKET bytes)")                                                                 \
  M(SLEEP, sleep, 0x20, USSR_TO_SIMULATOR, UssrSleep, sleep, none, "ends the controller's turn")                     \
  M(ROTATE_TO, rotate_to, 0x21, USSR_TO_SIMULATOR, UssrRotateTo, rotate_to, none, "move a joint to an angle")        \
  M(ROTATE_CONTINUOUS, rotate_continuous, 0x22, USSR_TO_SIMULATOR, UssrRotateContinuous, rotate_continuous, none,    \
    "turn a joint at a speed")                                                                                       \
  M(STOP, stop, 0x23, USSR_TO_SIMULATOR, uint8_t, value, none, "stop a joint and hold it")                           \
  M(CONNECT, connect, 0x24, USSR_TO_SIMULATOR, uint8_t, value, none, "start latching a connector")                   \
  M(DISCONNECT, disconnect, 0x25, USSR_TO_SIMULATOR, uint8_t, value, none, "start unlatching a connector")           \
  M(SEND, send, 0x26, USSR_TO_SIMULATOR, UssrPacket, packet, send, "an outbound message (1..USSR_MAX_PACKET bytes)") \
  M(LOG, log, 0x27, USSR_TO_SIMULATOR, UssrString, text, none, "a line of the controller's log")                     \
  M(SENSE, sense, 0x28, USSR_TO_SIMULATOR, uint8_t, value, none, "the optional sensors to include in TICK")          \
  E(BYE, bye, 0x30, USSR_TO_SIMULATOR | USSR_TO_CONTROLLER, "the sender is leaving")

/* The sensor block of TICK: the family's fields, then the connector part every family shares, then,
 * if USSR_SENSE_PROXIMITY is on, one proximity byte per connector (0 nothing .. 255 touching).
 * X(NAME, name, Type, FIELDS, label, doc): the family USSR_FAMILY_NAME (USSR_NAME_CONNECTORS
 * connectors), its block Type (with the connector part as its member connectors), encoded by
 * ussr_encode_<name>_sensors and decoded by ussr_decode_<name>_sensors. */
#define USSR_FIELDS_CONNECTORS(F, A, B, T)                                          \
  F(T, U8, connected, "bit c: connector c connected")                               \
  F(T, U8, latch, "bit c: latch c connecting or disconnecting")                     \
  F(T, U8, nearby, "bit c: connected, or a compatible connector within reach of c") \
  A(T, I8, tilt, 3, "tilt x, y, z [deg] (an M-TRAN's: its link's)")

#define USSR_FIELDS_ATRON(F, A, B, T)              \
  F(T, F32, angle, "joint angle [rad, (-pi, pi]]") \
  F(T, F32, speed, "joint speed [rad/s]")          \
  F(T, U8, flags, "USSR_ATRON_ROTATING")

#define USSR_FIELDS_MTRAN(F, A, B, T)                                    \
  A(T, F32, angle, USSR_MTRAN_JOINTS, "joint angles [rad, -pi/2..pi/2]") \
  A(T, F32, speed, USSR_MTRAN_JOINTS, "joint speeds [rad/s]")            \
  F(T, U8, flags, "USSR_MTRAN_ROTATING_0, USSR_MTRAN_ROTATING_1")

#define USSR_FAMILIES(X)                                                                   \
  X(ATRON, atron, UssrAtronSensors, USSR_FIELDS_ATRON, "ATRON", "an ATRON's sensor block") \
  X(MTRAN, mtran, UssrMtranSensors, USSR_FIELDS_MTRAN, "M-TRAN", "an M-TRAN's sensor block")

/* ---- what the tables expand to (the USSR_X_* helpers are the table's, not an API) ---------------- */

/* the C type and the wire bytes of each kind */
#define USSR_X_CTYPE_U8 uint8_t
#define USSR_X_CTYPE_I8 int8_t
#define USSR_X_CTYPE_U16 uint16_t
#define USSR_X_CTYPE_U32 uint32_t
#define USSR_X_CTYPE_F32 float
#define USSR_X_CTYPE_VERSION uint16_t
#define USSR_X_BYTES_U8 1
#define USSR_X_BYTES_I8 1
#define USSR_X_BYTES_U16 2
#define USSR_X_BYTES_U32 4
#define USSR_X_BYTES_F32 4
#define USSR_X_BYTES_VERSION 2
/* FIELDS(USSR_X_SIZE_F, USSR_X_SIZE_A, USSR_X_SIZE_B, 0): "+ n" for each field's fixed bytes */
#define USSR_X_SIZE_F(T, kind, name, doc) +USSR_X_BYTES_##kind
#define USSR_X_SIZE_A(T, kind, name, count, doc) +USSR_X_BYTES_##kind*(count)
#define USSR_X_SIZE_B(T, size, name, max, doc) +1
#define USSR_X_FIXED(FIELDS) (0 FIELDS(USSR_X_SIZE_F, USSR_X_SIZE_A, USSR_X_SIZE_B, 0))
#define USSR_X_MAX(a, b) ((a) > (b) ? (a) : (b))
/* a field as a struct member */
#define USSR_X_MEMBER_F(T, kind, name, doc) USSR_X_CTYPE_##kind name;
#define USSR_X_MEMBER_A(T, kind, name, count, doc) USSR_X_CTYPE_##kind name[count];
#define USSR_X_MEMBER_B(T, size, name, max, doc) \
  uint8_t size;                                  \
  const uint8_t* name;
#define USSR_X_MEMBERS(FIELDS) FIELDS(USSR_X_MEMBER_F, USSR_X_MEMBER_A, USSR_X_MEMBER_B, 0)

/* the sensor block sizes, without proximity [bytes]: 6, 15 and 23; the largest with it: 29 */
#define USSR_CONNECTOR_SENSOR_BYTES USSR_X_FIXED(USSR_FIELDS_CONNECTORS)
#define USSR_ATRON_SENSOR_BYTES (USSR_X_FIXED(USSR_FIELDS_ATRON) + USSR_CONNECTOR_SENSOR_BYTES)
#define USSR_MTRAN_SENSOR_BYTES (USSR_X_FIXED(USSR_FIELDS_MTRAN) + USSR_CONNECTOR_SENSOR_BYTES)
#define USSR_MAX_SENSOR_BYTES \
  USSR_X_MAX(USSR_ATRON_SENSOR_BYTES + USSR_ATRON_CONNECTORS, USSR_MTRAN_SENSOR_BYTES + USSR_MTRAN_CONNECTORS)

/** The opcodes: USSR_OP_<NAME> of each row of USSR_MESSAGES. */
#define USSR_X_ENUM_M(NAME, name, op, direction, Type, member, check, doc) USSR_OP_##NAME = op,
#define USSR_X_ENUM_E(NAME, name, op, direction, doc) USSR_OP_##NAME = op,
typedef enum { USSR_MESSAGES(USSR_X_ENUM_M, USSR_X_ENUM_E) } UssrOpcode;
#undef USSR_X_ENUM_M
#undef USSR_X_ENUM_E

/* ---- status codes ------------------------------------------------------------------------ */

typedef enum {
  USSR_OK = 0,              /* success */
  USSR_E_SPACE = -1,        /* the buffer is too small for the value or frame */
  USSR_E_SHORT = -2,        /* the input ended inside a value or frame */
  USSR_E_FRAME = -3,        /* a frame length is zero or above USSR_MAX_FRAME */
  USSR_E_LONG = -4,         /* bytes are left after the message's last field */
  USSR_E_LIMIT = -5,        /* a length or count field is above its limit (or a required one is 0) */
  USSR_E_OPCODE = -6,       /* the opcode is unknown, or not the message this decoder reads */
  USSR_E_OTHER_VERSION = -7 /* the message is of another protocol version: only its version was read */
} UssrStatus;

/** A one-line English description of a status code (host diagnostics; "unknown status" if none). */
const char* ussr_status_text(int8_t status);

/* ---- cursors over byte buffers ------------------------------------------------------------ */

/** A write or read position in a caller-owned buffer; status sticks at the first error. */
typedef struct {
  uint8_t* data; /* buffer start */
  uint16_t size; /* buffer capacity [bytes] */
  uint16_t pos;  /* next byte to write or read */
  int8_t status; /* USSR_OK or the first UssrStatus error */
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

#define USSR_TO_SIMULATOR 0x01  /* direction bit: the controller sends it */
#define USSR_TO_CONTROLLER 0x02 /* direction bit: the simulator sends it */

/** What the protocol says about one opcode (a row of USSR_MESSAGES). */
typedef struct {
  uint8_t op;        /* USSR_OP_* */
  uint8_t direction; /* USSR_TO_SIMULATOR and/or USSR_TO_CONTROLLER */
  uint8_t payload;   /* payload bytes of its fixed fields (all of it unless variable) */
  uint8_t variable;  /* 1 if length-prefixed bytes follow the fixed fields */
  const char* name;  /* "HELLO", "TICK", ... */
} UssrOpcodeInfo;

/** The table entry of opcode op, or NULL if the protocol has no such opcode. */
const UssrOpcodeInfo* ussr_opcode_info(uint8_t op);
/** The i-th entry of the opcode table (0 .. count - 1, in opcode order), or NULL past its end. */
const UssrOpcodeInfo* ussr_opcode_at(uint8_t i);

/* ---- messages ------------------------------------------------------------------------------
 * Each row of USSR_MESSAGES has ussr_encode_<name>(cursor, message), which appends the whole frame
 * (length, opcode, payload) at the cursor and returns USSR_OK, USSR_E_SPACE, USSR_E_LIMIT (a length
 * field over its limit, or the message's check: nothing malformed is ever written) or
 * USSR_E_FRAME; and ussr_decode_<name>(payload, n, message), which reads a frame's payload (the n
 * bytes after the opcode) and returns USSR_OK, USSR_E_SHORT, USSR_E_LONG, USSR_E_LIMIT or
 * USSR_E_OTHER_VERSION. Decoded byte strings point into the payload (no copy, no malloc); fields
 * read before an error keep their values. The checks beyond the field lists: WELCOME's connectors
 * at most its family's (any family's: USSR_MAX_CONNECTORS), a SEND of at least one byte. */

/* the payload structs: typedef struct { <FIELDS as members> } Type; for each P row */
#define USSR_X_STRUCT_P(Type, member, FIELDS, doc) \
  typedef struct {                                 \
    USSR_X_MEMBERS(FIELDS)                         \
  } Type;
#define USSR_X_STRUCT_V(ctype, member, FIELDS, doc)
USSR_PAYLOADS(USSR_X_STRUCT_P, USSR_X_STRUCT_V)
#undef USSR_X_STRUCT_P
#undef USSR_X_STRUCT_V

/* the encoders and decoders of every row */
#define USSR_X_PROTO_M(NAME, name, op, direction, Type, member, check, doc) \
  int8_t ussr_encode_##name(UssrCursor* c, const Type* m);                  \
  int8_t ussr_decode_##name(const uint8_t* p, uint16_t n, Type* m);
#define USSR_X_PROTO_E(NAME, name, op, direction, doc) \
  int8_t ussr_encode_##name(UssrCursor* c);            \
  int8_t ussr_decode_##name(const uint8_t* p, uint16_t n);
USSR_MESSAGES(USSR_X_PROTO_M, USSR_X_PROTO_E)
#undef USSR_X_PROTO_M
#undef USSR_X_PROTO_E

/** Append a frame whose payload is one u8: op is STOP (joint), CONNECT, DISCONNECT (connector) or
 *  SENSE (USSR_SENSE_* bits); the same as ussr_encode_stop, ..., with the opcode as an argument. */
int8_t ussr_encode_u8(UssrCursor* c, UssrOpcode op, uint8_t v);
/** Decode a payload of one u8 (STOP, CONNECT, DISCONNECT, SENSE). */
int8_t ussr_decode_u8(const uint8_t* p, uint16_t n, uint8_t* v);

/** Any message, tagged with its opcode (what a reader of any frame gets). */
typedef struct {
  uint8_t op; /* USSR_OP_*: which member is set (the member column of USSR_MESSAGES; none for BYE) */
#define USSR_X_UNION_P(Type, member, FIELDS, doc) Type member;
#define USSR_X_UNION_V(ctype, member, FIELDS, doc) ctype member;
  union {
    USSR_PAYLOADS(USSR_X_UNION_P, USSR_X_UNION_V)
  } u;
#undef USSR_X_UNION_P
#undef USSR_X_UNION_V
} UssrMessage;

/** Decode one frame's opcode and payload (length bytes, as ussr_frame_peek gives) into m; as the
 *  message's decoder returns, or USSR_E_OPCODE for an opcode the protocol does not have. */
int8_t ussr_decode_message(const uint8_t* frame, uint16_t length, UssrMessage* m);
/** Append the frame of m with its message's encoder; USSR_E_OPCODE for an unknown opcode. */
int8_t ussr_encode_message(UssrCursor* c, const UssrMessage* m);

/* ---- sensor blocks (the bytes of TICK's sensor block, no frame) ----------------------------- */

/** The connector part of every family's sensor block (USSR_FIELDS_CONNECTORS), and its proximity. */
typedef struct {
  USSR_X_MEMBERS(USSR_FIELDS_CONNECTORS)
  uint8_t proximity_count;                /* proximity bytes: 0 (not sensed) or the connectors */
  uint8_t proximity[USSR_MAX_CONNECTORS]; /* per connector, 0 nothing .. 255 touching */
} UssrConnectorSensors;

/* each family's block: its fields, then connectors; and its encoder and decoder */
#define USSR_X_BLOCK(NAME, name, Type, FIELDS, label, doc)           \
  typedef struct {                                                   \
    USSR_X_MEMBERS(FIELDS)                                           \
    UssrConnectorSensors connectors;                                 \
  } Type;                                                            \
  int8_t ussr_encode_##name##_sensors(UssrCursor* c, const Type* s); \
  int8_t ussr_decode_##name##_sensors(const uint8_t* p, uint8_t n, uint8_t connectors, Type* s);
USSR_FAMILIES(USSR_X_BLOCK)
#undef USSR_X_BLOCK
/* ussr_encode_<name>_sensors appends the block (proximity_count bytes of proximity after the
 * connector part; more than the family's connectors is USSR_E_LIMIT); ussr_decode_<name>_sensors
 * decodes a block of n bytes for a module with this many connectors (checked as by
 * ussr_check_sensors). */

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

#ifdef __cplusplus
}
#endif

#endif /* USSR_PROTOCOL_H */
