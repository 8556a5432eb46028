// SPDX-License-Identifier: MIT
// ussr._core.protocol: the wire codec of cpp/controllers/protocol (the one the host, the SDK and the
// test fake use), for the Python controllers (ussr.controller), the wire tests and the fuzz
// harnesses. Everything per message is expanded from protocol.h's tables, nothing is written here
// per message: for each row of USSR_MESSAGES, OP_<NAME>, encode_<name>(...) (a whole frame;
// ValueError if the message cannot be encoded) and decode_<name>(payload, partial=False) ->
// (status, fields); for each family of USSR_FAMILIES, encode_<name>_sensors(...) and
// decode_<name>_sensors(block, connectors). An encoder's arguments are the message's fields in wire
// order, a byte string without its size, the version last; each may be given by position or by
// name and is 0 (b"", a version: ours) if left out, as in a zeroed C struct. fields is a dict of
// the same names (a byte string as bytes, an array as a tuple), None unless the status is OK; with
// partial=True it is the fields as the C decoder left them after an error too (those read before
// it; a byte string cut at the payload's end, and its declared size under the C size member's name).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "protocol.h"

namespace py = pybind11;

namespace {

using Bytes = std::vector<std::uint8_t>;

// the kinds of protocol.h's field lists, and the proximity bytes of a sensor block (a count and a
// fixed array)
enum class Kind { U8, I8, U16, U32, F32, VERSION, BYTES, PROXIMITY };

// one field of a field list, at an offset in its struct
struct Field {
  const char* name;
  Kind kind;
  std::size_t offset;       // the member (a byte string's pointer, proximity's array)
  int count;                // numbers in it (an array's length; 1 for one)
  std::size_t size_offset;  // a byte string's size member (proximity's count)
  int max;                  // a byte string's limit
  const char* size_name;    // a byte string's size member
  const char* doc;
};

using Fields = std::vector<Field>;

#define FIELD_F(T, kind, name, doc) Field{#name, Kind::kind, offsetof(T, name), 1, 0, 0, nullptr, doc},
#define FIELD_A(T, kind, name, count, doc) Field{#name, Kind::kind, offsetof(T, name), count, 0, 0, nullptr, doc},
#define FIELD_B(T, size, name, max, doc) \
  Field{#name, Kind::BYTES, offsetof(T, name), 1, offsetof(T, size), max, #size, doc},
#define FIELD_V(T, kind, name, doc) Field{#name, Kind::kind, 0, 1, 0, 0, nullptr, doc},  // the number itself

// every payload's fields, as fields_<member>
#define PAYLOAD_P(Type, member, FIELDS, doc) const Fields fields_##member = {FIELDS(FIELD_F, FIELD_A, FIELD_B, Type)};
#define PAYLOAD_V(ctype, member, FIELDS, doc) const Fields fields_##member = {FIELDS(FIELD_V, FIELD_A, FIELD_B, 0)};
USSR_PAYLOADS(PAYLOAD_P, PAYLOAD_V)
const Fields fields_none;

// the fields of list f moved by base bytes (the connector part inside a family's block)
Fields at(Fields f, std::size_t base) {
  for (Field& x : f) x.offset += base, x.size_offset += base;
  return f;
}

// the connector part of a sensor block at offset base: its fields, then proximity
Fields connector_fields(std::size_t base) {
  Fields f = at({USSR_FIELDS_CONNECTORS(FIELD_F, FIELD_A, FIELD_B, UssrConnectorSensors)}, base);
  f.push_back(Field{"proximity", Kind::PROXIMITY, base + offsetof(UssrConnectorSensors, proximity), 1,
                    base + offsetof(UssrConnectorSensors, proximity_count), USSR_MAX_CONNECTORS, "proximity_count",
                    "one byte per connector, 0 nothing .. 255 touching (only if SENSE asked for it)"});
  return f;
}

// a message of USSR_MESSAGES: its row and its C encoder and decoder over a payload at void*
struct Message {
  const char* NAME;
  const char* name;
  std::uint8_t op, direction;
  const char* doc;
  const Fields* fields;
  int8_t (*encode)(UssrCursor*, const void*);
  int8_t (*decode)(const std::uint8_t*, std::uint16_t, void*);
};

#define MESSAGE_M(NAME, name, op, direction, Type, member, check, doc)                                     \
  Message{#NAME,                                                                                           \
          #name,                                                                                           \
          op,                                                                                              \
          direction,                                                                                       \
          doc,                                                                                             \
          &fields_##member,                                                                                \
          [](UssrCursor* c, const void* m) { return ussr_encode_##name(c, static_cast<const Type*>(m)); }, \
          [](const std::uint8_t* p, std::uint16_t n, void* m) {                                            \
            return ussr_decode_##name(p, n, static_cast<Type*>(m));                                        \
          }},
#define MESSAGE_E(NAME, name, op, direction, doc)                           \
  Message{#NAME,                                                            \
          #name,                                                            \
          op,                                                               \
          direction,                                                        \
          doc,                                                              \
          &fields_none,                                                     \
          [](UssrCursor* c, const void*) { return ussr_encode_##name(c); }, \
          [](const std::uint8_t* p, std::uint16_t n, void*) { return ussr_decode_##name(p, n); }},
const std::vector<Message> messages = {USSR_MESSAGES(MESSAGE_M, MESSAGE_E)};

// a family of USSR_FAMILIES: its block's fields (its own, then the connector part) and codec
struct Family {
  const char* NAME;
  const char* name;
  std::uint8_t family;
  const char* label;
  const char* doc;
  Fields fields;
  int8_t (*encode)(UssrCursor*, const void*);
  int8_t (*decode)(const std::uint8_t*, std::uint8_t, std::uint8_t, void*);
};

Fields block_fields(Fields own, std::size_t connectors) {
  for (const Field& f : connector_fields(connectors)) own.push_back(f);
  return own;
}

#define FAMILY(NAME, name, Type, FIELDS, label, doc)                                                                \
  Family{#NAME,                                                                                                     \
         #name,                                                                                                     \
         USSR_FAMILY_##NAME,                                                                                        \
         label,                                                                                                     \
         doc,                                                                                                       \
         block_fields({FIELDS(FIELD_F, FIELD_A, FIELD_B, Type)}, offsetof(Type, connectors)),                       \
         [](UssrCursor* c, const void* s) { return ussr_encode_##name##_sensors(c, static_cast<const Type*>(s)); }, \
         [](const std::uint8_t* p, std::uint8_t n, std::uint8_t k, void* s) {                                       \
           return ussr_decode_##name##_sensors(p, n, k, static_cast<Type*>(s));                                     \
         }},

// storage for any payload or block, zeroed (every union member starts at its beginning)
union Storage {
  UssrMessage message;
#define STORAGE(NAME, name, Type, FIELDS, label, doc) Type name;
  USSR_FAMILIES(STORAGE)
#undef STORAGE
};

// ---- Python values to fields ------------------------------------------------------------------

// the encoder's parameters: the fields in wire order, the version last
std::vector<const Field*> parameters(const Fields& f) {
  std::vector<const Field*> out;
  for (const Field& x : f)
    if (x.kind != Kind::VERSION) out.push_back(&x);
  for (const Field& x : f)
    if (x.kind == Kind::VERSION) out.push_back(&x);
  return out;
}

std::string type_name(const py::handle& v) { return py::str(py::type::handle_of(v).attr("__name__")); }

const char* type_of(Kind k) {
  switch (k) {
    case Kind::U8:
      return "a u8";
    case Kind::I8:
      return "an i8";
    case Kind::U16:
      return "a u16";
    case Kind::U32:
      return "a u32";
    case Kind::F32:
      return "an f32";
    case Kind::VERSION:
      return "a u16 version";
    default:
      return "bytes";
  }
}

// one number of kind k from v into the member at p
void put_number(const char* name, Kind k, const py::handle& v, std::uint8_t* p) {
  if (k == Kind::F32) {
    if (!PyFloat_Check(v.ptr()) && !PyLong_Check(v.ptr()))
      throw py::type_error(std::string(name) + " is a number, not " + type_name(v));
    const float x = static_cast<float>(v.cast<double>());
    std::memcpy(p, &x, sizeof x);
    return;
  }
  if (!PyLong_Check(v.ptr())) throw py::type_error(std::string(name) + " is an integer, not " + type_name(v));
  long long lo = 0, hi = 0;
  switch (k) {
    case Kind::U8:
      hi = 0xff;
      break;
    case Kind::I8:
      lo = -128, hi = 127;
      break;
    case Kind::U16:
    case Kind::VERSION:
      hi = 0xffff;
      break;
    default:
      hi = 0xffffffffLL;
      break;
  }
  int overflow = 0;
  const long long x = PyLong_AsLongLongAndOverflow(v.ptr(), &overflow);
  if (overflow || x < lo || x > hi)
    throw py::value_error(std::string(name) + " is " + type_of(k) + " (" + std::to_string(lo) + ".." +
                          std::to_string(hi) + "), not " + std::string(py::str(v)));
  if (k == Kind::U8 || k == Kind::I8) {
    const auto b = static_cast<std::uint8_t>(x);
    std::memcpy(p, &b, 1);
  } else if (k == Kind::U16 || k == Kind::VERSION) {
    const auto w = static_cast<std::uint16_t>(x);
    std::memcpy(p, &w, 2);
  } else {
    const auto w = static_cast<std::uint32_t>(x);
    std::memcpy(p, &w, 4);
  }
}

std::size_t width(Kind k) { return k == Kind::U8 || k == Kind::I8 ? 1 : k == Kind::U16 || k == Kind::VERSION ? 2 : 4; }

// bytes-like v as bytes, at most max long (the u8 size fields of the wire)
std::string raw(const char* name, const py::handle& v, std::size_t max) {
  if (!PyBytes_Check(v.ptr()) && !PyByteArray_Check(v.ptr()))
    throw py::type_error(std::string(name) + " is bytes, not " + type_name(v));
  std::string s = PyBytes_Check(v.ptr()) ? std::string(py::reinterpret_borrow<py::bytes>(v))
                                         : std::string(PyByteArray_AsString(v.ptr()), PyByteArray_Size(v.ptr()));
  if (s.size() > max)
    throw py::value_error(std::string(name) + " of " + std::to_string(s.size()) + " bytes is too long");
  return s;
}

// field f from v (None: its default) into the struct at base; a byte string's bytes are kept in keep
void put_field(const Field& f, const py::handle& v, std::uint8_t* base, std::vector<std::string>& keep) {
  static const std::uint8_t empty[1] = {0};
  std::uint8_t* p = base + f.offset;
  if (f.kind == Kind::BYTES || f.kind == Kind::PROXIMITY) {
    const std::string s =
        v.is_none() ? std::string() : raw(f.name, v, f.kind == Kind::BYTES ? 255 : USSR_MAX_CONNECTORS);
    const auto n = static_cast<std::uint8_t>(s.size());
    std::memcpy(base + f.size_offset, &n, 1);
    if (f.kind == Kind::PROXIMITY) {
      std::memcpy(p, s.data(), s.size());
      return;
    }
    keep.push_back(s);
    const std::uint8_t* data = keep.back().empty() ? empty : reinterpret_cast<const std::uint8_t*>(keep.back().data());
    std::memcpy(p, &data, sizeof data);
    return;
  }
  if (v.is_none()) {
    if (f.kind == Kind::VERSION) {
      const std::uint16_t ours = USSR_PROTOCOL_VERSION;
      std::memcpy(p, &ours, 2);
    }
    return;  // zero
  }
  if (f.count == 1) return put_number(f.name, f.kind, v, p);
  if (!PySequence_Check(v.ptr()) || PyBytes_Check(v.ptr()) || PyUnicode_Check(v.ptr()))
    throw py::type_error(std::string(f.name) + " is a sequence of " + std::to_string(f.count) + " numbers");
  const py::sequence seq = py::reinterpret_borrow<py::sequence>(v);
  if (static_cast<int>(seq.size()) != f.count)
    throw py::value_error(std::string(f.name) + " has " + std::to_string(f.count) + " values, not " +
                          std::to_string(seq.size()));
  for (int i = 0; i < f.count; ++i) put_number(f.name, f.kind, seq[i], p + i * width(f.kind));
}

// the parameters of an encoder from (args, kwargs) into the struct at base
void put_arguments(const char* function, const std::vector<const Field*>& params, const py::args& args,
                   const py::kwargs& kwargs, std::uint8_t* base, std::vector<std::string>& keep) {
  if (args.size() > params.size())
    throw py::type_error(std::string(function) + "() takes at most " + std::to_string(params.size()) + " arguments (" +
                         std::to_string(args.size()) + " given)");
  for (const auto& kv : kwargs) {
    const std::string key = py::str(kv.first);
    bool known = false;
    for (std::size_t i = 0; i < params.size(); ++i)
      if (key == params[i]->name) {
        if (i < args.size())
          throw py::type_error(std::string(function) + "() got multiple values for argument '" + key + "'");
        known = true;
      }
    if (!known) throw py::type_error(std::string(function) + "() got an unexpected keyword argument '" + key + "'");
  }
  keep.reserve(params.size());  // (the kept strings must not move)
  for (std::size_t i = 0; i < params.size(); ++i) {
    const char* name = params[i]->name;
    py::object v = i < args.size()         ? py::reinterpret_borrow<py::object>(args[i])
                   : kwargs.contains(name) ? py::reinterpret_borrow<py::object>(kwargs[name])
                                           : py::object(py::none());
    put_field(*params[i], v, base, keep);
  }
}

// ---- fields to Python values ------------------------------------------------------------------

py::object number(Kind k, const std::uint8_t* p) {
  switch (k) {
    case Kind::U8:
      return py::int_(p[0]);
    case Kind::I8:
      return py::int_(static_cast<std::int8_t>(p[0]));
    case Kind::U16:
    case Kind::VERSION: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return py::int_(v);
    }
    case Kind::U32: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return py::int_(v);
    }
    default: {
      float v;
      std::memcpy(&v, p, 4);
      return py::float_(v);
    }
  }
}

// the fields of the struct at base as a dict; byte strings point into [begin, end)
py::dict as_dict(const Fields& fields, const std::uint8_t* base, const std::uint8_t* begin, const std::uint8_t* end,
                 bool partial) {
  py::dict d;
  for (const Field& f : fields) {
    const std::uint8_t* p = base + f.offset;
    if (f.kind == Kind::BYTES || f.kind == Kind::PROXIMITY) {
      const std::uint8_t n = base[f.size_offset];
      const std::uint8_t* data = p;
      if (f.kind == Kind::BYTES) std::memcpy(&data, p, sizeof data);
      std::size_t have = n;
      if (f.kind == Kind::BYTES) {  // (after an error, a size may count bytes past the payload's end)
        const bool inside = data && begin && data >= begin && data <= end;
        have = inside ? std::min<std::size_t>(n, static_cast<std::size_t>(end - data)) : 0;
      }
      d[f.name] = py::bytes(reinterpret_cast<const char*>(data), have);
      if (partial) d[f.size_name] = n;
    } else if (f.count == 1) {
      d[f.name] = number(f.kind, p);
    } else {
      py::tuple t(f.count);
      for (int i = 0; i < f.count; ++i) t[i] = number(f.kind, p + i * width(f.kind));
      d[f.name] = t;
    }
  }
  return d;
}

// a Python bytes-like payload, copied (the decoders' byte strings point into it)
Bytes payload_of(const py::handle& v, const char* what, std::size_t max) {
  const std::string s = raw(what, v, max);
  return Bytes(s.begin(), s.end());
}

py::bytes encoded(const UssrCursor& c, int8_t st, const std::string& what) {
  if (st != USSR_OK) throw py::value_error("cannot encode " + what + ": " + ussr_status_text(st));
  return py::bytes(reinterpret_cast<const char*>(c.data), c.pos);
}

std::string signature(const char* function, const std::vector<const Field*>& params) {
  std::string s = std::string(function) + "(";
  for (std::size_t i = 0; i < params.size(); ++i) {
    const Field& f = *params[i];
    s += (i ? ", " : "") + std::string(f.name) + "=";
    if (f.kind == Kind::VERSION)
      s += "VERSION";
    else if (f.kind == Kind::BYTES || f.kind == Kind::PROXIMITY)
      s += "b''";
    else if (f.count == 1)
      s += "0";
    else
      for (int k = 0; k < f.count; ++k) s += k ? ", 0" : "(0";
    if (f.count > 1) s += ")";
  }
  return s + ") -> bytes";
}

std::string field_docs(const Fields& fields) {
  std::string s;
  for (const Field& f : fields)
    s += std::string("\n  ") + f.name + " (" + (f.count > 1 ? std::to_string(f.count) + " x " : "") + type_of(f.kind) +
         "): " + f.doc;
  return s;
}

std::string lower(std::string s) {
  for (char& ch : s) ch = static_cast<char>(ch >= 'A' && ch <= 'Z' ? ch - 'A' + 'a' : ch);
  return s;
}

py::tuple names(const Fields& fields) {
  py::list l;
  for (const Field& f : fields) l.append(f.name);
  return py::tuple(l);
}

}  // namespace

void bind_protocol(py::module_& parent) {
  py::module_ m = parent.def_submodule("protocol", "The wire codec of cpp/controllers/protocol/protocol.h.");

  // ---- constants and tables ----------------------------------------------------------------
  m.attr("VERSION") = USSR_PROTOCOL_VERSION;
  m.attr("MAX_FRAME") = USSR_MAX_FRAME;
  m.attr("MAX_PACKET") = USSR_MAX_PACKET;
  m.attr("MAX_NAME") = USSR_MAX_NAME;
  m.attr("MAX_ARGS") = USSR_MAX_ARGS;
  m.attr("MAX_LOG") = USSR_MAX_LOG;
  m.attr("MAX_TOKEN") = USSR_MAX_TOKEN;
  m.attr("MAX_TURN_FRAMES") = USSR_MAX_TURN_FRAMES;
  m.attr("ANY_MODULE") = USSR_ANY_MODULE;
  m.attr("CHANNEL_RADIO") = USSR_CHANNEL_RADIO;
  m.attr("MAX_CONNECTORS") = USSR_MAX_CONNECTORS;
  m.attr("MAX_SENSOR_BYTES") = USSR_MAX_SENSOR_BYTES;
  m.attr("CONNECTOR_SENSOR_BYTES") = USSR_CONNECTOR_SENSOR_BYTES;
  m.attr("SLEEP_WAKE_ON_PACKET") = USSR_SLEEP_WAKE_ON_PACKET;
  m.attr("SLEEP_WAKE_ON_IDLE") = USSR_SLEEP_WAKE_ON_IDLE;
  m.attr("SENSE_PROXIMITY") = USSR_SENSE_PROXIMITY;
  m.attr("ATRON_ROTATING") = USSR_ATRON_ROTATING;
  m.attr("MTRAN_ROTATING_0") = USSR_MTRAN_ROTATING_0;
  m.attr("MTRAN_ROTATING_1") = USSR_MTRAN_ROTATING_1;
  m.attr("MTRAN_JOINTS") = USSR_MTRAN_JOINTS;
  m.attr("TO_SIMULATOR") = USSR_TO_SIMULATOR;
  m.attr("TO_CONTROLLER") = USSR_TO_CONTROLLER;
  const std::pair<const char*, int> statuses[] = {{"OK", USSR_OK},
                                                  {"E_SPACE", USSR_E_SPACE},
                                                  {"E_SHORT", USSR_E_SHORT},
                                                  {"E_FRAME", USSR_E_FRAME},
                                                  {"E_LONG", USSR_E_LONG},
                                                  {"E_LIMIT", USSR_E_LIMIT},
                                                  {"E_OPCODE", USSR_E_OPCODE},
                                                  {"E_OTHER_VERSION", USSR_E_OTHER_VERSION}};
  for (const auto& s : statuses) m.attr(s.first) = s.second;
  m.def("status_text", &ussr_status_text, py::arg("status"), "A one-line description of a status code.");
  m.def("sensor_bytes", &ussr_sensor_bytes, py::arg("family"), "A family's sensor block bytes without proximity.");
  m.def("family_connectors", &ussr_family_connectors, py::arg("family"), "The most connectors of a family.");
  m.def("family_name", &ussr_family_name, py::arg("family"),
        "A family's name (\"ATRON\", \"M-TRAN\", \"unknown family\").");
  m.def("check_sensors", &ussr_check_sensors, py::arg("family"), py::arg("connectors"), py::arg("n"),
        "Whether a sensor block of n bytes fits the family with this many connectors (a status).");

  // ---- frames --------------------------------------------------------------------------------
  m.def(
      "frame_peek",
      [](const py::bytes& data) {
        const Bytes d = payload_of(data, "data", 65535);
        std::uint16_t length = 0;
        const int8_t st = ussr_frame_peek(d.data(), static_cast<std::uint16_t>(d.size()), &length);
        return py::make_tuple(st, length);
      },
      py::arg("data"), "The frame at the start of data: (status, length of opcode + payload).");

  // ---- messages: every row of USSR_MESSAGES ----------------------------------------------------
  py::list table;
  for (const Message& msg : messages) {
    const Message* d = &msg;
    const std::string encoder = std::string("encode_") + d->name, decoder = std::string("decode_") + d->name;
    const std::vector<const Field*> params = parameters(*d->fields);
    const std::string where = std::string(d->NAME) + " (0x" + "0123456789abcdef"[d->op >> 4] +
                              "0123456789abcdef"[d->op & 15] + ", " +
                              (d->direction == USSR_TO_SIMULATOR    ? "controller to simulator"
                               : d->direction == USSR_TO_CONTROLLER ? "simulator to controller"
                                                                    : "both ways") +
                              "): " + d->doc + "." + field_docs(*d->fields);
    m.attr((std::string("OP_") + d->NAME).c_str()) = d->op;
    m.def(
        encoder.c_str(),
        [d, params, encoder](const py::args& args, const py::kwargs& kwargs) {
          Storage s;
          std::memset(&s, 0, sizeof s);
          std::vector<std::string> keep;
          put_arguments(encoder.c_str(), params, args, kwargs, reinterpret_cast<std::uint8_t*>(&s.message.u), keep);
          std::uint8_t buf[USSR_MAX_FRAME + 2];
          UssrCursor c = ussr_cursor(buf, sizeof buf);
          const int8_t st = d->encode(&c, &s.message.u);
          return encoded(c, st, d->NAME);
        },
        (signature(encoder.c_str(), params) + "\n\nThe frame of " + where).c_str());
    m.def(
        decoder.c_str(),
        [d](const py::bytes& payload, bool partial) -> py::tuple {
          const Bytes b = payload_of(payload, "a payload", 65535);
          Storage s;
          std::memset(&s, 0, sizeof s);
          const int8_t st = d->decode(b.data(), static_cast<std::uint16_t>(b.size()), &s.message.u);
          if (st != USSR_OK && !partial) return py::make_tuple(st, py::object(py::none()));
          return py::make_tuple(st, py::object(as_dict(*d->fields, reinterpret_cast<const std::uint8_t*>(&s.message.u),
                                                       b.data(), b.data() + b.size(), partial)));
        },
        py::arg("payload"), py::arg("partial") = false,
        ("Decode the payload of " + where + "\n\n(status, fields or None).").c_str());
    table.append(py::dict(py::arg("op") = d->op, py::arg("name") = d->NAME, py::arg("direction") = d->direction,
                          py::arg("payload") = ussr_opcode_info(d->op)->payload,
                          py::arg("variable") = bool(ussr_opcode_info(d->op)->variable),
                          py::arg("fields") = names(*d->fields), py::arg("doc") = d->doc));
  }
  // (the C table has these rows and no other)
  int rows = 0;
  while (ussr_opcode_at(static_cast<std::uint8_t>(rows))) ++rows;
  if (rows != static_cast<int>(messages.size())) throw std::logic_error("protocol.h's tables disagree");
  m.attr("OPCODES") = py::tuple(table);
  m.def(
      "decode_message",
      [](const py::bytes& frame, bool partial) -> py::tuple {
        const Bytes f = payload_of(frame, "a frame", 65535);
        UssrMessage msg;
        std::memset(&msg, 0, sizeof msg);
        const int8_t st = ussr_decode_message(f.data(), static_cast<std::uint16_t>(f.size()), &msg);
        for (const Message& d : messages)
          if (d.op == msg.op && !f.empty() && (st == USSR_OK || partial))
            return py::make_tuple(st, msg.op,
                                  py::object(as_dict(*d.fields, reinterpret_cast<const std::uint8_t*>(&msg.u),
                                                     f.data() + 1, f.data() + f.size(), partial)));
        return py::make_tuple(st, msg.op, py::object(py::none()));
      },
      py::arg("frame"), py::arg("partial") = false,
      "Decode a frame's opcode and payload: (status, opcode, fields or None), fields as decode_<name> gives them.");

  // ---- sensor blocks: every family of USSR_FAMILIES --------------------------------------------
  static const std::vector<Family> families = {USSR_FAMILIES(FAMILY)};
  py::list fams;
  for (const Family& fam : families) {
    const Family* d = &fam;
    const std::string encoder = std::string("encode_") + d->name + "_sensors";
    const std::vector<const Field*> params = parameters(d->fields);
    const std::string what = std::string(d->doc) + " (family " + std::to_string(d->family) + ", " + d->label + ")";
    m.attr((std::string("FAMILY_") + d->NAME).c_str()) = d->family;
    m.attr((std::string(d->NAME) + "_SENSOR_BYTES").c_str()) = ussr_sensor_bytes(d->family);
    m.attr((std::string(d->NAME) + "_CONNECTORS").c_str()) = ussr_family_connectors(d->family);
    m.def(
        encoder.c_str(),
        [d, params, encoder](const py::args& args, const py::kwargs& kwargs) {
          Storage s;
          std::memset(&s, 0, sizeof s);
          std::vector<std::string> keep;
          put_arguments(encoder.c_str(), params, args, kwargs, reinterpret_cast<std::uint8_t*>(&s), keep);
          std::uint8_t buf[USSR_MAX_SENSOR_BYTES];
          UssrCursor c = ussr_cursor(buf, sizeof buf);
          const int8_t st = d->encode(&c, &s);
          return encoded(c, st, std::string("the ") + d->label + " sensor block");
        },
        (signature(encoder.c_str(), params) + "\n\nThe bytes of " + what + "." + field_docs(d->fields)).c_str());
    m.def((std::string("decode_") + d->name + "_sensors").c_str(),
          [d](const py::bytes& block, std::uint8_t connectors) -> py::tuple {
            const Bytes b = payload_of(block, "a sensor block", 255);
            Storage s;
            std::memset(&s, 0, sizeof s);
            const int8_t st = d->decode(b.data(), static_cast<std::uint8_t>(b.size()), connectors, &s);
            if (st != USSR_OK) return py::make_tuple(st, py::object(py::none()));
            return py::make_tuple(
                st, py::object(as_dict(d->fields, reinterpret_cast<const std::uint8_t*>(&s), nullptr, nullptr, false)));
          },
          py::arg("block"), py::arg("connectors"),
          ("Decode " + what + " of a module with this many connectors: (status, fields or None).").c_str());
    fams.append(py::dict(py::arg("family") = d->family, py::arg("name") = d->NAME, py::arg("label") = d->label,
                         py::arg("connectors") = ussr_family_connectors(d->family),
                         py::arg("sensor_bytes") = ussr_sensor_bytes(d->family), py::arg("fields") = names(d->fields)));
  }
  m.attr("FAMILIES") = py::tuple(fams);
  m.def(
      "decode_connector_sensors",
      [](const py::bytes& block, std::uint8_t family, std::uint8_t connectors) -> py::tuple {
        static const Fields fields = connector_fields(0);
        const Bytes b = payload_of(block, "a sensor block", 255);
        UssrConnectorSensors k;
        std::memset(&k, 0, sizeof k);
        const int8_t st =
            ussr_decode_connector_sensors(b.data(), static_cast<std::uint8_t>(b.size()), family, connectors, &k);
        if (st != USSR_OK) return py::make_tuple(st, py::object(py::none()));
        return py::make_tuple(
            st, py::object(as_dict(fields, reinterpret_cast<const std::uint8_t*>(&k), nullptr, nullptr, false)));
      },
      py::arg("block"), py::arg("family"), py::arg("connectors"),
      "Decode only the connector part of a family's sensor block: (status, fields or None).");
}
