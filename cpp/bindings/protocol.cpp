// SPDX-License-Identifier: MIT
// ussr._core.protocol: the wire codec of cpp/controllers/protocol (the one the host, the SDK and the
// test fake use), for the Python wire tests and the fuzz harnesses. Names are the C names without
// their ussr_ prefix. Encoders return a whole frame (ValueError if the message cannot be encoded);
// decoders take a payload, or a frame's opcode and payload, and return (status, fields), fields
// None unless the status is OK. The opcodes (OP_*) and statuses come from the codec's own tables.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <string>
#include <vector>

#include "protocol.h"

namespace py = pybind11;

namespace {

using Bytes = std::vector<std::uint8_t>;

// a Python bytes-like value as bytes, at most max long (the u8 length fields of the wire)
Bytes raw(const py::bytes& b, const char* what, size_t max = 255) {
  std::string s = b;
  if (s.size() > max) throw py::value_error(std::string(what) + " of " + std::to_string(s.size()) + " bytes is too long");
  return Bytes(s.begin(), s.end());
}

py::bytes out(const UssrCursor& c, int8_t st, const char* what) {
  if (st != USSR_OK) throw py::value_error(std::string("cannot encode ") + what + ": " + ussr_status_text(st));
  return py::bytes(reinterpret_cast<const char*>(c.data), c.pos);
}

// encode one frame with enc(cursor)
template <class F>
py::bytes frame(const char* what, F enc) {
  std::uint8_t buf[USSR_MAX_FRAME + 2];
  UssrCursor c = ussr_cursor(buf, sizeof buf);
  const int8_t st = enc(&c);
  return out(c, st, what);
}

py::bytes str(const std::uint8_t* p, std::uint8_t n) { return py::bytes(reinterpret_cast<const char*>(p), n); }

py::object fields(const UssrHello& m) {
  return py::dict(py::arg("version") = m.version, py::arg("module") = m.module, py::arg("token") = str(m.token, m.token_size));
}

py::object fields(const UssrWelcome& m) {
  return py::dict(py::arg("version") = m.version, py::arg("module") = m.module, py::arg("module_count") = m.module_count,
                  py::arg("seed") = m.seed, py::arg("time") = m.time, py::arg("family") = m.family,
                  py::arg("connectors") = m.connectors, py::arg("joints") = m.joints,
                  py::arg("name") = str(m.name, m.name_size), py::arg("args") = str(m.args, m.args_size));
}

py::object fields(const UssrString& m) { return py::dict(py::arg("text") = str(m.text, m.size)); }

py::object fields(const UssrTick& m) {
  return py::dict(py::arg("time") = m.time, py::arg("packets") = m.packets, py::arg("sensors") = str(m.sensors, m.sensor_size));
}

py::object fields(const UssrPacket& m) { return py::dict(py::arg("channel") = m.channel, py::arg("data") = str(m.data, m.size)); }

py::object fields(const UssrSleep& m) { return py::dict(py::arg("wake") = m.wake, py::arg("flags") = m.flags); }

py::object fields(const UssrRotateTo& m) {
  return py::dict(py::arg("joint") = m.joint, py::arg("angle") = m.angle, py::arg("dir") = m.dir);
}

py::object fields(const UssrRotateContinuous& m) { return py::dict(py::arg("joint") = m.joint, py::arg("speed") = m.speed); }

py::object fields(const UssrConnectorSensors& k) {
  return py::dict(py::arg("connected") = k.connected, py::arg("latch") = k.latch, py::arg("nearby") = k.nearby,
                  py::arg("tilt") = py::make_tuple(k.tilt[0], k.tilt[1], k.tilt[2]),
                  py::arg("proximity") = str(k.proximity, k.proximity_count));
}

py::object fields(const UssrAtronSensors& s) {
  py::dict d(py::arg("angle") = s.angle, py::arg("speed") = s.speed, py::arg("flags") = s.flags);
  d.attr("update")(fields(s.connectors));
  return d;
}

py::object fields(const UssrMtranSensors& s) {
  py::dict d(py::arg("angle") = py::make_tuple(s.angle[0], s.angle[1]),
             py::arg("speed") = py::make_tuple(s.speed[0], s.speed[1]), py::arg("flags") = s.flags);
  d.attr("update")(fields(s.connectors));
  return d;
}

// (status, fields or None) of a decode into a fresh T
template <class T, class F>
py::tuple decoded(F dec) {
  T m{};
  const int8_t st = dec(&m);
  return py::make_tuple(st, st == USSR_OK ? fields(m) : py::object(py::none()));
}

// a payload as the decoders see it
struct Payload {
  Bytes b;
  explicit Payload(const py::bytes& p) : b(raw(p, "a payload", 65535)) {}
  const std::uint8_t* p() const { return b.data(); }
  std::uint16_t n() const { return static_cast<std::uint16_t>(b.size()); }
};

// the fields of a decoded message of any opcode
py::object message_fields(const UssrMessage& m) {
  switch (m.op) {
    case USSR_OP_HELLO: return fields(m.u.hello);
    case USSR_OP_WELCOME: return fields(m.u.welcome);
    case USSR_OP_REFUSE:
    case USSR_OP_LOG: return fields(m.u.text);
    case USSR_OP_TICK: return fields(m.u.tick);
    case USSR_OP_PACKET:
    case USSR_OP_SEND: return fields(m.u.packet);
    case USSR_OP_SLEEP: return fields(m.u.sleep);
    case USSR_OP_ROTATE_TO: return fields(m.u.rotate_to);
    case USSR_OP_ROTATE_CONTINUOUS: return fields(m.u.rotate_continuous);
    case USSR_OP_STOP:
    case USSR_OP_CONNECT:
    case USSR_OP_DISCONNECT:
    case USSR_OP_SENSE: return py::dict(py::arg("value") = m.u.value);
    default: return py::dict();  // BYE
  }
}

UssrConnectorSensors connector_part(std::uint8_t connected, std::uint8_t latch, std::uint8_t nearby,
                                    const std::vector<int>& tilt, const py::bytes& proximity) {
  UssrConnectorSensors k{};
  if (tilt.size() != 3) throw py::value_error("tilt has 3 values (x, y, z) [deg]");
  for (int i = 0; i < 3; ++i) {
    if (tilt[i] < -128 || tilt[i] > 127) throw py::value_error("a tilt is an i8 [deg]");
    k.tilt[i] = static_cast<std::int8_t>(tilt[i]);
  }
  const Bytes p = raw(proximity, "proximity", USSR_MAX_CONNECTORS);
  k.connected = connected, k.latch = latch, k.nearby = nearby;
  k.proximity_count = static_cast<std::uint8_t>(p.size());
  std::copy(p.begin(), p.end(), k.proximity);
  return k;
}

py::bytes block(const char* what, int8_t (*enc)(UssrCursor*, const void*), const void* s) {
  std::uint8_t buf[USSR_MAX_SENSOR_BYTES];
  UssrCursor c = ussr_cursor(buf, sizeof buf);
  const int8_t st = enc(&c, s);
  return out(c, st, what);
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
  m.attr("SLEEP_WAKE_ON_PACKET") = USSR_SLEEP_WAKE_ON_PACKET;
  m.attr("SLEEP_WAKE_ON_IDLE") = USSR_SLEEP_WAKE_ON_IDLE;
  m.attr("SENSE_PROXIMITY") = USSR_SENSE_PROXIMITY;
  m.attr("FAMILY_ATRON") = USSR_FAMILY_ATRON;
  m.attr("FAMILY_MTRAN") = USSR_FAMILY_MTRAN;
  m.attr("ATRON_SENSOR_BYTES") = USSR_ATRON_SENSOR_BYTES;
  m.attr("MTRAN_SENSOR_BYTES") = USSR_MTRAN_SENSOR_BYTES;
  m.attr("ATRON_ROTATING") = USSR_ATRON_ROTATING;
  m.attr("MTRAN_ROTATING_0") = USSR_MTRAN_ROTATING_0;
  m.attr("MTRAN_ROTATING_1") = USSR_MTRAN_ROTATING_1;
  m.attr("TO_SIMULATOR") = USSR_TO_SIMULATOR;
  m.attr("TO_CONTROLLER") = USSR_TO_CONTROLLER;
  const std::pair<const char*, int> statuses[] = {
      {"OK", USSR_OK}, {"E_SPACE", USSR_E_SPACE}, {"E_SHORT", USSR_E_SHORT}, {"E_FRAME", USSR_E_FRAME},
      {"E_LONG", USSR_E_LONG}, {"E_LIMIT", USSR_E_LIMIT}, {"E_OPCODE", USSR_E_OPCODE},
      {"E_OTHER_VERSION", USSR_E_OTHER_VERSION}};
  for (const auto& s : statuses) m.attr(s.first) = s.second;
  // the opcode table: OP_<NAME> for each entry, and opcodes() with what the table says
  py::list table;
  for (std::uint8_t i = 0; const UssrOpcodeInfo* e = ussr_opcode_at(i); ++i) {
    m.attr((std::string("OP_") + e->name).c_str()) = e->op;
    table.append(py::dict(py::arg("op") = e->op, py::arg("name") = e->name, py::arg("direction") = e->direction,
                          py::arg("payload") = e->payload, py::arg("variable") = bool(e->variable)));
  }
  m.attr("OPCODES") = py::tuple(table);
  m.def("status_text", &ussr_status_text, py::arg("status"), "A one-line description of a status code.");
  m.def("sensor_bytes", &ussr_sensor_bytes, py::arg("family"), "A family's sensor block bytes without proximity.");
  m.def("family_connectors", &ussr_family_connectors, py::arg("family"), "The most connectors of a family.");
  m.def("check_sensors", &ussr_check_sensors, py::arg("family"), py::arg("connectors"), py::arg("n"),
        "Whether a sensor block of n bytes fits the family with this many connectors (a status).");

  // ---- frames --------------------------------------------------------------------------------
  m.def("frame_peek", [](const py::bytes& data) {
    const Payload d(data);
    std::uint16_t length = 0;
    const int8_t st = ussr_frame_peek(d.p(), d.n(), &length);
    return py::make_tuple(st, length);
  }, py::arg("data"), "The frame at the start of data: (status, length of opcode + payload).");
  m.def("decode_message", [](const py::bytes& frame) {
    const Payload f(frame);
    UssrMessage msg{};
    const int8_t st = ussr_decode_message(f.p(), f.n(), &msg);
    return py::make_tuple(st, msg.op, st == USSR_OK ? message_fields(msg) : py::object(py::none()));
  }, py::arg("frame"), "Decode a frame's opcode and payload: (status, opcode, fields or None).");

  // ---- messages ------------------------------------------------------------------------------
  m.def("encode_hello", [](std::uint16_t module, const py::bytes& token, std::uint16_t version) {
    const Bytes t = raw(token, "token");
    UssrHello h{static_cast<std::uint16_t>(version), static_cast<std::uint16_t>(module),
                static_cast<std::uint8_t>(t.size()), t.data()};
    return frame("HELLO", [&](UssrCursor* c) { return ussr_encode_hello(c, &h); });
  }, py::arg("module"), py::arg("token"), py::arg("version") = USSR_PROTOCOL_VERSION);
  m.def("decode_hello", [](const py::bytes& p) {
    const Payload d(p);
    return decoded<UssrHello>([&](UssrHello* h) { return ussr_decode_hello(d.p(), d.n(), h); });
  }, py::arg("payload"));
  m.def("encode_welcome", [](std::uint16_t module, std::uint16_t module_count, std::uint32_t seed, std::uint32_t time, std::uint8_t family,
                             std::uint8_t connectors, std::uint8_t joints, const py::bytes& name, const py::bytes& args, std::uint16_t version) {
    const Bytes n = raw(name, "name"), a = raw(args, "args");
    UssrWelcome w{};
    w.version = static_cast<std::uint16_t>(version), w.module = static_cast<std::uint16_t>(module);
    w.module_count = static_cast<std::uint16_t>(module_count), w.seed = seed, w.time = time;
    w.family = static_cast<std::uint8_t>(family), w.connectors = static_cast<std::uint8_t>(connectors);
    w.joints = static_cast<std::uint8_t>(joints);
    w.name_size = static_cast<std::uint8_t>(n.size()), w.name = n.data();
    w.args_size = static_cast<std::uint8_t>(a.size()), w.args = a.data();
    return frame("WELCOME", [&](UssrCursor* c) { return ussr_encode_welcome(c, &w); });
  }, py::arg("module"), py::arg("module_count"), py::arg("seed"), py::arg("time"), py::arg("family"),
     py::arg("connectors"), py::arg("joints"), py::arg("name"), py::arg("args"), py::arg("version") = USSR_PROTOCOL_VERSION);
  m.def("decode_welcome", [](const py::bytes& p) {
    const Payload d(p);
    return decoded<UssrWelcome>([&](UssrWelcome* w) { return ussr_decode_welcome(d.p(), d.n(), w); });
  }, py::arg("payload"));
  m.def("encode_refuse", [](const py::bytes& text) {
    const Bytes t = raw(text, "reason");
    UssrString s{static_cast<std::uint8_t>(t.size()), t.data()};
    return frame("REFUSE", [&](UssrCursor* c) { return ussr_encode_refuse(c, &s); });
  }, py::arg("text"));
  m.def("decode_refuse", [](const py::bytes& p) {
    const Payload d(p);
    return decoded<UssrString>([&](UssrString* s) { return ussr_decode_refuse(d.p(), d.n(), s); });
  }, py::arg("payload"));
  m.def("encode_tick", [](std::uint32_t time, std::uint8_t packets, const py::bytes& sensors) {
    const Bytes b = raw(sensors, "sensor block");
    UssrTick t{time, static_cast<std::uint8_t>(packets), static_cast<std::uint8_t>(b.size()), b.data()};
    return frame("TICK", [&](UssrCursor* c) { return ussr_encode_tick(c, &t); });
  }, py::arg("time"), py::arg("packets"), py::arg("sensors"));
  m.def("decode_tick", [](const py::bytes& p) {
    const Payload d(p);
    return decoded<UssrTick>([&](UssrTick* t) { return ussr_decode_tick(d.p(), d.n(), t); });
  }, py::arg("payload"));
  m.def("encode_packet", [](std::uint8_t channel, const py::bytes& data) {
    const Bytes b = raw(data, "packet");
    UssrPacket k{static_cast<std::uint8_t>(channel), static_cast<std::uint8_t>(b.size()), b.data()};
    return frame("PACKET", [&](UssrCursor* c) { return ussr_encode_packet(c, &k); });
  }, py::arg("channel"), py::arg("data"));
  m.def("decode_packet", [](const py::bytes& p) {
    const Payload d(p);
    return decoded<UssrPacket>([&](UssrPacket* k) { return ussr_decode_packet(d.p(), d.n(), k); });
  }, py::arg("payload"));
  m.def("encode_sleep", [](std::uint32_t wake, std::uint8_t flags) {
    UssrSleep s{wake, static_cast<std::uint8_t>(flags)};
    return frame("SLEEP", [&](UssrCursor* c) { return ussr_encode_sleep(c, &s); });
  }, py::arg("wake"), py::arg("flags") = 0);
  m.def("decode_sleep", [](const py::bytes& p) {
    const Payload d(p);
    return decoded<UssrSleep>([&](UssrSleep* s) { return ussr_decode_sleep(d.p(), d.n(), s); });
  }, py::arg("payload"));
  m.def("encode_rotate_to", [](std::uint8_t joint, float angle, std::int8_t dir) {
    UssrRotateTo r{static_cast<std::uint8_t>(joint), angle, static_cast<std::int8_t>(dir)};
    return frame("ROTATE_TO", [&](UssrCursor* c) { return ussr_encode_rotate_to(c, &r); });
  }, py::arg("joint"), py::arg("angle"), py::arg("dir") = 0);
  m.def("decode_rotate_to", [](const py::bytes& p) {
    const Payload d(p);
    return decoded<UssrRotateTo>([&](UssrRotateTo* r) { return ussr_decode_rotate_to(d.p(), d.n(), r); });
  }, py::arg("payload"));
  m.def("encode_rotate_continuous", [](std::uint8_t joint, float speed) {
    UssrRotateContinuous r{static_cast<std::uint8_t>(joint), speed};
    return frame("ROTATE_CONTINUOUS", [&](UssrCursor* c) { return ussr_encode_rotate_continuous(c, &r); });
  }, py::arg("joint"), py::arg("speed"));
  m.def("decode_rotate_continuous", [](const py::bytes& p) {
    const Payload d(p);
    return decoded<UssrRotateContinuous>([&](UssrRotateContinuous* r) { return ussr_decode_rotate_continuous(d.p(), d.n(), r); });
  }, py::arg("payload"));
  m.def("encode_u8", [](std::uint8_t op, std::uint8_t value) {
    if (op != USSR_OP_STOP && op != USSR_OP_CONNECT && op != USSR_OP_DISCONNECT && op != USSR_OP_SENSE)
      throw py::value_error("encode_u8 takes STOP, CONNECT, DISCONNECT or SENSE");
    return frame("a u8 frame", [&](UssrCursor* c) {
      return ussr_encode_u8(c, static_cast<UssrOpcode>(op), static_cast<std::uint8_t>(value));
    });
  }, py::arg("op"), py::arg("value"), "STOP (joint), CONNECT, DISCONNECT (connector) or SENSE (bits).");
  m.def("decode_u8", [](const py::bytes& p) {
    const Payload d(p);
    std::uint8_t v = 0;
    const int8_t st = ussr_decode_u8(d.p(), d.n(), &v);
    return py::make_tuple(st, st == USSR_OK ? py::object(py::dict(py::arg("value") = v)) : py::object(py::none()));
  }, py::arg("payload"));
  m.def("encode_send", [](std::uint8_t channel, const py::bytes& data) {
    const Bytes b = raw(data, "packet");
    UssrPacket k{static_cast<std::uint8_t>(channel), static_cast<std::uint8_t>(b.size()), b.data()};
    return frame("SEND", [&](UssrCursor* c) { return ussr_encode_send(c, &k); });
  }, py::arg("channel"), py::arg("data"));
  m.def("decode_send", [](const py::bytes& p) {
    const Payload d(p);
    return decoded<UssrPacket>([&](UssrPacket* k) { return ussr_decode_send(d.p(), d.n(), k); });
  }, py::arg("payload"));
  m.def("encode_log", [](const py::bytes& text) {
    const Bytes t = raw(text, "log text");
    UssrString s{static_cast<std::uint8_t>(t.size()), t.data()};
    return frame("LOG", [&](UssrCursor* c) { return ussr_encode_log(c, &s); });
  }, py::arg("text"));
  m.def("decode_log", [](const py::bytes& p) {
    const Payload d(p);
    return decoded<UssrString>([&](UssrString* s) { return ussr_decode_log(d.p(), d.n(), s); });
  }, py::arg("payload"));
  m.def("encode_bye", [] { return frame("BYE", [](UssrCursor* c) { return ussr_encode_bye(c); }); });
  m.def("decode_bye", [](const py::bytes& p) {
    const Payload d(p);
    const int8_t st = ussr_decode_bye(d.p(), d.n());
    return py::make_tuple(st, st == USSR_OK ? py::object(py::dict()) : py::object(py::none()));
  }, py::arg("payload"));

  // ---- sensor blocks -------------------------------------------------------------------------
  m.def("encode_atron_sensors", [](float angle, float speed, std::uint8_t flags, std::uint8_t connected, std::uint8_t latch, std::uint8_t nearby,
                                   const std::vector<int>& tilt, const py::bytes& proximity) {
    UssrAtronSensors s{angle, speed, static_cast<std::uint8_t>(flags),
                       connector_part(static_cast<std::uint8_t>(connected), static_cast<std::uint8_t>(latch),
                                      static_cast<std::uint8_t>(nearby), tilt, proximity)};
    return block("an ATRON sensor block", [](UssrCursor* c, const void* v) {
      return ussr_encode_atron_sensors(c, static_cast<const UssrAtronSensors*>(v));
    }, &s);
  }, py::arg("angle"), py::arg("speed"), py::arg("flags") = 0, py::arg("connected") = 0, py::arg("latch") = 0,
     py::arg("nearby") = 0, py::arg("tilt") = std::vector<int>{0, 0, 0}, py::arg("proximity") = py::bytes());
  m.def("decode_atron_sensors", [](const py::bytes& p, std::uint8_t connectors) {
    const Bytes b = raw(p, "a sensor block");
    return decoded<UssrAtronSensors>([&](UssrAtronSensors* s) {
      return ussr_decode_atron_sensors(b.data(), static_cast<std::uint8_t>(b.size()), static_cast<std::uint8_t>(connectors), s);
    });
  }, py::arg("block"), py::arg("connectors"));
  m.def("encode_mtran_sensors", [](const std::vector<float>& angle, const std::vector<float>& speed, std::uint8_t flags,
                                   std::uint8_t connected, std::uint8_t latch, std::uint8_t nearby, const std::vector<int>& tilt,
                                   const py::bytes& proximity) {
    if (angle.size() != 2 || speed.size() != 2) throw py::value_error("an M-TRAN has 2 joint angles and speeds");
    UssrMtranSensors s{{angle[0], angle[1]}, {speed[0], speed[1]}, static_cast<std::uint8_t>(flags),
                       connector_part(static_cast<std::uint8_t>(connected), static_cast<std::uint8_t>(latch),
                                      static_cast<std::uint8_t>(nearby), tilt, proximity)};
    return block("an M-TRAN sensor block", [](UssrCursor* c, const void* v) {
      return ussr_encode_mtran_sensors(c, static_cast<const UssrMtranSensors*>(v));
    }, &s);
  }, py::arg("angle"), py::arg("speed"), py::arg("flags") = 0, py::arg("connected") = 0, py::arg("latch") = 0,
     py::arg("nearby") = 0, py::arg("tilt") = std::vector<int>{0, 0, 0}, py::arg("proximity") = py::bytes());
  m.def("decode_mtran_sensors", [](const py::bytes& p, std::uint8_t connectors) {
    const Bytes b = raw(p, "a sensor block");
    return decoded<UssrMtranSensors>([&](UssrMtranSensors* s) {
      return ussr_decode_mtran_sensors(b.data(), static_cast<std::uint8_t>(b.size()), static_cast<std::uint8_t>(connectors), s);
    });
  }, py::arg("block"), py::arg("connectors"));
  m.def("decode_connector_sensors", [](const py::bytes& p, std::uint8_t family, std::uint8_t connectors) {
    const Bytes b = raw(p, "a sensor block");
    return decoded<UssrConnectorSensors>([&](UssrConnectorSensors* s) {
      return ussr_decode_connector_sensors(b.data(), static_cast<std::uint8_t>(b.size()), static_cast<std::uint8_t>(family),
                                           static_cast<std::uint8_t>(connectors), s);
    });
  }, py::arg("block"), py::arg("family"), py::arg("connectors"));
}
