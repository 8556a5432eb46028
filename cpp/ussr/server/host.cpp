// SPDX-License-Identifier: MIT
// The lockstep controller host: hello, turns (TICK + PACKETs -> commands + SLEEP), wake rules,
// fault handling. Controllers answer in parallel; their commands are applied in module order, so
// a run is deterministic whatever the OS scheduler does.
#include "ussr/host.h"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "endpoint.h"
#include "process.h"
#include "protocol.h"
#include "ussr/error.h"

namespace ussr {

namespace {

// one decoded controller command, applied after every awake controller has answered
struct Command {
  UssrMessage msg{};                // the decoded frame (its byte strings point into the input: use bytes)
  std::vector<std::uint8_t> bytes;  // SEND payload or LOG text, copied out of the input buffer
};

struct Slot {
  bool expected = false;   // a controller was asked for
  bool connected = false;  // said hello
  bool alive = false;      // connected and not cut off
  bool in_turn = false;    // a tick was sent, no SLEEP yet
  int fd = -1;
  pid_t pid = -1;
  std::string args, program, token;
  std::uint32_t wake_ms = 0;
  std::uint8_t sleep_flags = 0, sense = 0;
  std::vector<std::uint8_t> in;
  std::vector<Command> commands;
  std::int64_t turns = 0, turn_frames = 0;
  double turn_started = 0;  // wall time [s]
  double turn_cpu = 0;      // the process's CPU time when its turn started [s]
};

// tokens compared in time independent of where they differ
bool same_token(const std::string& a, const std::uint8_t* b, size_t n) {
  if (a.size() != n) return false;
  unsigned diff = 0;
  for (size_t i = 0; i < n; ++i) diff |= static_cast<unsigned char>(a[i]) ^ b[i];
  return diff == 0;
}

struct Pending {
  int fd;
  std::vector<std::uint8_t> in;
};

std::uint32_t derive_seed(std::uint64_t seed, int m) {
  std::uint64_t z = seed * 0x9e3779b97f4a7c15ull + static_cast<std::uint64_t>(m) + 1;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return static_cast<std::uint32_t>(z ^ (z >> 31));
}

std::int8_t clamp_i8(double v) { return static_cast<std::int8_t>(std::clamp(std::lround(v), -127L, 127L)); }

// a controller's log line as printable text: valid UTF-8 is kept, except control characters; any
// other byte (invalid UTF-8, ESC, CR, a newline that would start a forged line) becomes \xNN, so a
// log line can neither break the decoding of the events nor write to the terminal
std::string printable_log(const std::vector<std::uint8_t>& b) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  auto escape = [&](std::uint8_t c) { out += "\\x", out += hex[c >> 4], out += hex[c & 15]; };
  for (size_t i = 0; i < b.size();) {
    const std::uint8_t c = b[i];
    if (c < 0x80) {
      if (c >= 0x20 && c != 0x7f) out += static_cast<char>(c);
      else if (c == '\t') out += ' ';
      else escape(c);
      ++i;
      continue;
    }
    // a multi-byte sequence: its length from the lead byte, continuation bytes 10xxxxxx, no
    // overlong or surrogate forms, no C1 controls (U+0080..U+009F)
    const size_t n = c >= 0xf0 && c <= 0xf4 ? 4 : c >= 0xe0 ? 3 : c >= 0xc2 && c <= 0xdf ? 2 : 0;
    bool ok = n > 0 && i + n <= b.size();
    std::uint32_t cp = n == 2 ? c & 0x1f : n == 3 ? c & 0x0f : c & 0x07;
    for (size_t k = 1; ok && k < n; ++k) {
      ok = (b[i + k] & 0xc0) == 0x80;
      cp = (cp << 6) | (b[i + k] & 0x3f);
    }
    ok = ok && !(n == 3 && (cp < 0x800 || (cp >= 0xd800 && cp <= 0xdfff))) && !(n == 4 && (cp < 0x10000 || cp > 0x10ffff)) &&
         !(cp >= 0x80 && cp <= 0x9f);
    if (!ok) {
      escape(c), ++i;
      continue;
    }
    out.append(reinterpret_cast<const char*>(&b[i]), n);
    i += n;
  }
  return out;
}

}  // namespace

struct ControllerHost::Impl {
  World& world;
  HostConfig cfg;
  std::uint64_t seed;
  Listener listener;
  Comm comm;
  std::vector<Slot> slots;
  std::vector<Pending> pending;
  std::vector<HostEvent> events;
  bool closed = false;
  HostTimings timings;
  std::int64_t steps = 0;  // physics steps run

  Impl(World& w, const HostConfig& c, std::uint64_t s)
      : world(w), cfg(c), seed(s), listener(c.endpoint), comm(w, s), slots(w.num_modules()) {}

  std::string who(int m) const { return cat("module '", world.module_name(m), "' (", m, ")"); }

  void event(int m, HostEventKind kind, const std::string& text) {
    events.push_back(HostEvent{world.time(), m, kind, text});
  }

  // cut a controller off: close its socket, kill it if it was ours, and let its module go limp
  void cut_off(int m, HostEventKind kind, const std::string& reason) {
    Slot& s = slots[m];
    if (!s.alive) return;
    s.alive = false, s.in_turn = false;
    if (s.fd >= 0) ::close(s.fd), s.fd = -1;
    std::string how;
    if (s.pid > 0) {
      // a controller that left is reaped to say how it ended; any other is killed
      if (kind == HostEventKind::exited) how = reap_process(s.pid, 0.5);
      if (how.empty()) {
        kill_process(s.pid);
        how = "was killed";
      }
      s.pid = -1;
    }
    world.power_off(m);
    comm.clear(m);
    std::string text = cat(who(m), ": controller ", reason);
    if (!how.empty()) text += cat(" (it ", how, ")");
    event(m, kind, text + "; the module goes limp");
  }

  void fault_check() {
    if (!cfg.strict) return;
    for (const HostEvent& e : events)
      if (e.fault()) throw ControllerError(e.text + " [strict mode]");
  }

  // ---- hello ------------------------------------------------------------------------------

  void refuse(int fd, const std::string& reason) {
    std::uint8_t buf[USSR_MAX_FRAME + 2];
    UssrCursor c = ussr_cursor(buf, sizeof buf);
    std::string r = reason.substr(0, 150);
    UssrString m{static_cast<std::uint8_t>(r.size()), reinterpret_cast<const std::uint8_t*>(r.data())};
    if (ussr_encode_refuse(&c, &m) == USSR_OK) write_all(fd, buf, c.pos, 0.2);
    ::close(fd);
    event(-1, HostEventKind::refused, "refused a controller: " + reason);
  }

  // handle a complete HELLO from a pending connection; true if it is done (welcomed or refused)
  bool try_hello(Pending& p) {
    std::uint16_t len = 0;
    int8_t st = ussr_frame_peek(p.in.data(), static_cast<std::uint16_t>(std::min<size_t>(p.in.size(), 65535)), &len);
    if (st == USSR_E_SHORT) return false;
    if (st != USSR_OK || p.in[2] != USSR_OP_HELLO) {
      refuse(p.fd, "expected a HELLO frame first");
      return true;
    }
    UssrHello hello{};
    st = ussr_decode_hello(p.in.data() + 3, static_cast<std::uint16_t>(len - 1), &hello);
    // the codec reads the version first: a controller of another version may lay out the rest differently
    if (st == USSR_E_OTHER_VERSION) {
      refuse(p.fd, cat("protocol version ", hello.version, " is not supported (this simulator speaks ", USSR_PROTOCOL_VERSION, ")"));
      return true;
    }
    if (st != USSR_OK) {
      refuse(p.fd, "malformed HELLO (expected version, module and a token of at most 32 bytes)");
      return true;
    }
    const std::uint16_t id = hello.module;
    const std::uint8_t token_len = hello.token_size;
    const std::uint8_t* token = hello.token;
    // a wrong token gets the same answer whether or not the module exists, so it tells nothing
    const char* wrong = "no module is waiting for a controller with this token (USSR_TOKEN)";
    int m = -1;
    if (id == USSR_ANY_MODULE) {
      for (size_t k = 0; k < slots.size() && m < 0; ++k)
        if (slots[k].expected && !slots[k].connected && slots[k].pid < 0 && same_token(slots[k].token, token, token_len))
          m = static_cast<int>(k);
      if (m < 0) {
        refuse(p.fd, wrong);
        return true;
      }
    } else {
      m = id;
      if (m >= static_cast<int>(slots.size()) || !slots[m].expected || !same_token(slots[m].token, token, token_len)) {
        refuse(p.fd, wrong);
        return true;
      }
      if (slots[m].connected) {
        refuse(p.fd, cat(who(m), " already has a controller"));
        return true;
      }
    }
    Slot& s = slots[m];
    s.fd = p.fd, s.connected = true, s.alive = true, s.wake_ms = 0;
    s.in.assign(p.in.begin() + 2 + len, p.in.end());
    // welcome: who the module is, its seed and arguments
    std::uint8_t buf[USSR_MAX_FRAME + 2];
    UssrCursor w = ussr_cursor(buf, sizeof buf);
    const std::string name = world.module_name(m).substr(0, USSR_MAX_NAME);
    const std::string args = s.args.substr(0, USSR_MAX_ARGS);
    UssrWelcome wm{};
    wm.version = USSR_PROTOCOL_VERSION;
    wm.module = static_cast<std::uint16_t>(m);
    wm.module_count = static_cast<std::uint16_t>(slots.size());
    wm.seed = derive_seed(seed, m);
    wm.time = now_ms();
    wm.family = world.module_kind(m) == ModuleKind::mtran ? USSR_FAMILY_MTRAN : USSR_FAMILY_ATRON;
    wm.connectors = static_cast<std::uint8_t>(world.num_connectors(m));
    wm.joints = static_cast<std::uint8_t>(world.num_joints(m));
    wm.name_size = static_cast<std::uint8_t>(name.size());
    wm.name = reinterpret_cast<const std::uint8_t*>(name.data());
    wm.args_size = static_cast<std::uint8_t>(args.size());
    wm.args = reinterpret_cast<const std::uint8_t*>(args.data());
    const int8_t enc = ussr_encode_welcome(&w, &wm);
    std::string err = enc == USSR_OK ? write_all(s.fd, buf, w.pos, cfg.blocked_timeout)
                                     : cat("WELCOME does not encode: ", ussr_status_text(enc));
    event(m, HostEventKind::connected, cat(who(m), ": controller connected"));
    if (!err.empty()) cut_off(m, HostEventKind::exited, "could not be welcomed: " + err);
    return true;
  }

  bool all_connected() const {
    for (const Slot& s : slots)
      if (s.expected && !s.connected) return false;
    return true;
  }

  bool wait_hellos(double timeout) {
    const double deadline = wall_now() + timeout;
    for (;;) {
      for (int fd; (fd = listener.accept_one()) >= 0;) pending.push_back(Pending{fd, {}});
      // read hellos
      for (size_t i = 0; i < pending.size();) {
        long r = read_some(pending[i].fd, pending[i].in);
        bool done = false;
        if (r == 0 || r == -2) ::close(pending[i].fd), done = true;
        else done = try_hello(pending[i]);
        if (done) pending.erase(pending.begin() + static_cast<long>(i));
        else ++i;
      }
      // a launched controller that died before its hello
      for (size_t m = 0; m < slots.size(); ++m) {
        Slot& s = slots[m];
        if (s.expected && !s.connected && s.pid > 0) {
          std::string how = reap_process(s.pid, 0);
          if (!how.empty()) {
            s.pid = -1, s.connected = true;  // settled: it will never connect
            world.power_off(static_cast<int>(m));
            event(static_cast<int>(m), HostEventKind::exited,
                  cat(who(static_cast<int>(m)), ": controller '", s.program, "' ", how,
                      " before saying hello; the module goes limp"));
          }
        }
      }
      fault_check();
      if (all_connected()) return true;
      double left = deadline - wall_now();
      if (left <= 0) return false;
      std::vector<pollfd> fds{{listener.fd(), POLLIN, 0}};
      for (const Pending& p : pending) fds.push_back({p.fd, POLLIN, 0});
      poll(fds.data(), fds.size(), static_cast<int>(std::min(left, 0.02) * 1000) + 1);
    }
  }

  // ---- turns ------------------------------------------------------------------------------

  std::uint32_t now_ms() const { return static_cast<std::uint32_t>(std::llround(world.time() * 1000.0)); }

  bool idle(int m) const {
    for (int j = 0; j < world.num_joints(m); ++j)
      if (world.is_rotating(m, j)) return false;
    for (int c = 0; c < world.num_connectors(m); ++c) {
      ConnectorState st = world.connector_state(m, c);
      if (st == ConnectorState::connecting || st == ConnectorState::disconnecting) return false;
    }
    return true;
  }

  bool due(int m) const {
    const Slot& s = slots[m];
    if (!s.alive) return false;
    if (s.wake_ms <= now_ms()) return true;
    if ((s.sleep_flags & USSR_SLEEP_WAKE_ON_PACKET) && comm.has_packets(m)) return true;
    return (s.sleep_flags & USSR_SLEEP_WAKE_ON_IDLE) && idle(m);
  }

  // the connector part of module m's sensor block, proximity only if the controller asked for it
  UssrConnectorSensors connector_sensors(int m, bool proximity) const {
    UssrConnectorSensors k{};
    const int nc = std::min(USSR_MAX_CONNECTORS, world.num_connectors(m));
    for (int c = 0; c < nc; ++c) {
      const ConnectorState st = world.connector_state(m, c);
      const auto bit = static_cast<std::uint8_t>(1u << c);
      if (world.is_connected(m, c)) k.connected |= bit;
      if (st == ConnectorState::connecting || st == ConnectorState::disconnecting) k.latch |= bit;
      if (world.is_other_connector_nearby(m, c)) k.nearby |= bit;
    }
    const Eigen::Vector3d tilt = world.tilt(m);
    for (int i = 0; i < 3; ++i) k.tilt[i] = clamp_i8(tilt[i]);
    if (proximity) {
      k.proximity_count = static_cast<std::uint8_t>(nc);
      for (int c = 0; c < nc; ++c) {
        const double d = world.proximity(m, c, cfg.proximity_range);
        const double v = d < 0 ? 0.0 : 1.0 - d / cfg.proximity_range;
        k.proximity[c] = static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
      }
    }
    return k;
  }

  // module m's sensor block (protocol.h) into c, with the family's codec
  int8_t put_sensors(UssrCursor& c, int m, bool proximity) const {
    if (world.module_kind(m) == ModuleKind::mtran) {
      UssrMtranSensors b{};
      for (int j = 0; j < USSR_MTRAN_JOINTS; ++j) {
        b.angle[j] = static_cast<float>(world.joint_angle(m, j));
        b.speed[j] = static_cast<float>(world.joint_speed(m, j));
      }
      b.flags = static_cast<std::uint8_t>((world.is_rotating(m, 0) ? USSR_MTRAN_ROTATING_0 : 0) |
                                          (world.is_rotating(m, 1) ? USSR_MTRAN_ROTATING_1 : 0));
      b.connectors = connector_sensors(m, proximity);
      return ussr_encode_mtran_sensors(&c, &b);
    }
    UssrAtronSensors b{};
    b.angle = static_cast<float>(world.joint_angle(m));
    b.speed = static_cast<float>(world.joint_speed(m));
    b.flags = world.is_rotating(m) ? USSR_ATRON_ROTATING : 0;
    b.connectors = connector_sensors(m, proximity);
    return ussr_encode_atron_sensors(&c, &b);
  }

  // send module m its tick and waiting packets
  void send_tick(int m) {
    Slot& s = slots[m];
    std::vector<Packet> packets = comm.take(m);
    if (packets.size() > 255) packets.resize(255);  // cannot happen with rx_packets <= 25
    std::vector<std::uint8_t> out((packets.size() + 1) * (USSR_MAX_FRAME + 2));
    UssrCursor c = ussr_cursor(out.data(), static_cast<std::uint16_t>(std::min<size_t>(out.size(), 65535)));
    std::uint8_t block[USSR_MAX_SENSOR_BYTES];
    UssrCursor b = ussr_cursor(block, sizeof block);
    int8_t st = put_sensors(b, m, (s.sense & USSR_SENSE_PROXIMITY) != 0);
    UssrTick tick{now_ms(), static_cast<std::uint8_t>(packets.size()), static_cast<std::uint8_t>(b.pos), block};
    if (st == USSR_OK) st = ussr_encode_tick(&c, &tick);
    for (size_t i = 0; i < packets.size() && st == USSR_OK; ++i) {
      const Packet& p = packets[i];
      UssrPacket pm{static_cast<std::uint8_t>(p.channel), static_cast<std::uint8_t>(p.data.size()), p.data.data()};
      st = ussr_encode_packet(&c, &pm);
    }
    // the world and comm only make what the protocol can carry, so this is a bug, not a fault
    USSR_THROW_UNLESS(st == USSR_OK, "the tick of ", who(m), " does not encode: ", ussr_status_text(st));
    s.in_turn = true;
    s.commands.clear();
    s.turn_frames = 0;
    s.turn_started = wall_now();
    s.turn_cpu = s.pid > 0 ? process_cpu_time(s.pid) : 0;
    std::string err = write_all(s.fd, out.data(), c.pos, cfg.blocked_timeout);
    if (!err.empty()) cut_off(m, HostEventKind::exited, "stopped listening: " + err);
  }

  // what is wrong with a frame of n payload bytes that the codec would not decode
  static std::string bad_frame(const UssrOpcodeInfo& info, size_t n, int8_t st) {
    if (!info.variable && (st == USSR_E_SHORT || st == USSR_E_LONG))
      return cat(info.name, " with ", n, " payload bytes (expected ", int(info.payload), ")");
    return cat(info.name, " with ", n, " payload bytes: ", ussr_status_text(st));
  }

  // decode one command frame of module m into cmd with the codec, and check it against the
  // module; empty string if fine, else what is wrong
  std::string decode(int m, const std::uint8_t* f, std::uint16_t len, Command& cmd) {
    const UssrOpcodeInfo* info = ussr_opcode_info(f[0]);
    if (!info || !(info->direction & USSR_TO_SIMULATOR) || f[0] == USSR_OP_HELLO)
      return cat("unknown or misdirected opcode 0x", std::hex, int(f[0]));
    UssrMessage& msg = cmd.msg;
    const int8_t st = ussr_decode_message(f, len, &msg);
    if (st != USSR_OK) return bad_frame(*info, len - 1u, st);
    switch (msg.op) {
      case USSR_OP_ROTATE_TO: {
        const UssrRotateTo& r = msg.u.rotate_to;
        if (r.joint >= world.num_joints(m)) return cat("ROTATE_TO joint ", int(r.joint), " does not exist");
        if (!std::isfinite(r.angle)) return "ROTATE_TO angle is not finite";
        if (r.dir < -1 || r.dir > 1) return cat("ROTATE_TO direction ", int(r.dir), " is not -1, 0 or 1");
        break;
      }
      case USSR_OP_ROTATE_CONTINUOUS: {
        const UssrRotateContinuous& r = msg.u.rotate_continuous;
        if (r.joint >= world.num_joints(m)) return cat("ROTATE_CONTINUOUS joint ", int(r.joint), " does not exist");
        if (!(std::abs(r.speed) <= 1.0f)) return cat("ROTATE_CONTINUOUS speed ", r.speed, " is outside [-1, 1]");
        break;
      }
      case USSR_OP_STOP:
        if (msg.u.value >= world.num_joints(m)) return cat("STOP joint ", int(msg.u.value), " does not exist");
        break;
      case USSR_OP_CONNECT:
      case USSR_OP_DISCONNECT:
        if (msg.u.value >= world.num_connectors(m)) return cat("connector ", int(msg.u.value), " does not exist");
        break;
      case USSR_OP_SEND:
        if (msg.u.packet.channel != USSR_CHANNEL_RADIO && msg.u.packet.channel >= world.num_connectors(m))
          return cat("SEND on channel ", int(msg.u.packet.channel), ", which does not exist");
        cmd.bytes.assign(msg.u.packet.data, msg.u.packet.data + msg.u.packet.size);
        break;
      case USSR_OP_LOG: cmd.bytes.assign(msg.u.text.text, msg.u.text.text + msg.u.text.size); break;
      default: break;  // SLEEP, SENSE and BYE act on the turn, not on the world
    }
    return "";
  }

  // parse complete frames of module m's turn; false if it was cut off. Bytes after the SLEEP stay
  // in the buffer: they are judged at the module's next tick (boundary_check), a fixed point of
  // simulated time, whenever they happen to arrive.
  bool parse_frames(int m) {
    Slot& s = slots[m];
    size_t pos = 0;
    while (s.alive && s.in_turn && pos < s.in.size()) {
      std::uint16_t len = 0;
      size_t avail = std::min<size_t>(s.in.size() - pos, 65535);
      int8_t st = ussr_frame_peek(s.in.data() + pos, static_cast<std::uint16_t>(avail), &len);
      if (st == USSR_E_SHORT) break;
      if (st != USSR_OK) {
        unsigned claimed = s.in[pos] | (avail > 1 ? s.in[pos + 1] << 8 : 0);
        cut_off(m, HostEventKind::protocol, cat("sent a frame of length ", claimed, " (allowed 1 to ", USSR_MAX_FRAME, ")"));
        return false;
      }
      if (++s.turn_frames > USSR_MAX_TURN_FRAMES) {
        cut_off(m, HostEventKind::protocol, cat("sent more than ", USSR_MAX_TURN_FRAMES, " frames in one turn"));
        return false;
      }
      Command cmd;
      std::string err = decode(m, s.in.data() + pos + 2, len, cmd);
      pos += 2u + len;
      if (!err.empty()) {
        cut_off(m, HostEventKind::protocol, "sent a bad frame: " + err);
        return false;
      }
      switch (cmd.msg.op) {
        case USSR_OP_BYE: cut_off(m, HostEventKind::exited, "said goodbye"); return false;
        case USSR_OP_SLEEP:
          s.wake_ms = cmd.msg.u.sleep.wake, s.sleep_flags = cmd.msg.u.sleep.flags;
          s.in_turn = false;
          ++s.turns;
          break;
        case USSR_OP_SENSE: s.sense = cmd.msg.u.value; break;
        default: s.commands.push_back(std::move(cmd));
      }
    }
    s.in.erase(s.in.begin(), s.in.begin() + static_cast<long>(pos));
    return s.alive;
  }

  // before module m's tick: what it sent since its SLEEP, or that it closed the link, is judged
  // now; false if it was cut off
  bool boundary_check(int m) {
    Slot& s = slots[m];
    long r = read_some(s.fd, s.in);
    if (!s.in.empty()) {
      cut_off(m, HostEventKind::protocol, "sent a frame outside its turn");
      return false;
    }
    if (r == 0 || r == -2) {
      cut_off(m, HostEventKind::exited, "closed its connection");
      return false;
    }
    return true;
  }

  // read from module m's socket; false if it was cut off
  bool pump(int m) {
    Slot& s = slots[m];
    long r = read_some(s.fd, s.in);
    if (r == 0 || r == -2) {
      bool partial = !s.in.empty();
      cut_off(m, HostEventKind::exited, partial ? "closed its connection inside a frame (truncated)"
                                                : (s.in_turn ? "closed its connection during its turn"
                                                             : "closed its connection"));
      return false;
    }
    if (r < 0) return true;
    return parse_frames(m);
  }

  // wait for every controller in a turn to end it with SLEEP
  void collect_turns(const std::vector<int>& awake) {
    std::vector<pollfd> fds;
    std::vector<int> who_fd;
    for (;;) {
      fds.clear(), who_fd.clear();
      double oldest = std::numeric_limits<double>::infinity();
      for (int m : awake)
        if (slots[m].alive && slots[m].in_turn) {
          fds.push_back({slots[m].fd, POLLIN, 0}), who_fd.push_back(m);
          oldest = std::min(oldest, slots[m].turn_started);
        }
      if (fds.empty()) return;
      if (poll(fds.data(), fds.size(), 50) > 0)
        for (size_t i = 0; i < fds.size(); ++i)
          if (fds[i].revents) pump(who_fd[i]);
      // a quick answer needs no clock; a turn older than 50 ms is judged at each wake-up
      if (wall_now() - oldest >= 0.05)
        for (int m : who_fd) judge_hung(m);
    }
  }

  // cut module m off if its turn took too long: a controller we started by the CPU time it used
  // (the same on a loaded machine) or, if it waits without using any, by blocked_timeout of wall
  // time; an external one, whose CPU time we cannot see, by turn_timeout of wall time
  void judge_hung(int m) {
    Slot& s = slots[m];
    if (!s.alive || !s.in_turn) return;
    const double wall = wall_now() - s.turn_started;
    const char* truncated = s.in.empty() ? "" : " after a truncated frame";
    if (s.pid > 0) {
      const double cpu = process_cpu_time(s.pid);
      if (cpu >= 0 && cpu - s.turn_cpu >= cfg.turn_timeout)
        cut_off(m, HostEventKind::hung, cat("used ", cfg.turn_timeout, " s of CPU time in one turn without answering", truncated, " (hung)"));
      else if (wall >= cfg.blocked_timeout)
        cut_off(m, HostEventKind::hung, cat("waited ", cfg.blocked_timeout, " s of wall time in one turn without answering", truncated, " (blocked)"));
    } else if (wall >= cfg.turn_timeout) {
      cut_off(m, HostEventKind::hung, cat("did not answer within ", cfg.turn_timeout, " s of wall time", truncated, " (hung)"));
    }
  }

  void apply(int m) {
    Slot& s = slots[m];
    for (const Command& cmd : s.commands) {
      const UssrMessage& c = cmd.msg;
      switch (c.op) {
        case USSR_OP_ROTATE_TO: {
          const int dir = c.u.rotate_to.dir;
          world.rotate_to(m, c.u.rotate_to.angle, dir > 0 ? Direction::positive : dir < 0 ? Direction::negative
                                                                                      : Direction::shortest,
                          c.u.rotate_to.joint);
          break;
        }
        case USSR_OP_ROTATE_CONTINUOUS: world.rotate_continuous(m, c.u.rotate_continuous.speed, c.u.rotate_continuous.joint); break;
        case USSR_OP_STOP: world.stop(m, c.u.value); break;
        case USSR_OP_CONNECT: world.connect(m, c.u.value); break;
        case USSR_OP_DISCONNECT: world.disconnect(m, c.u.value); break;
        case USSR_OP_SEND: {
          const int channel = c.u.packet.channel;
          comm.send(m, channel == USSR_CHANNEL_RADIO ? kRadioChannel : channel, cmd.bytes);
          break;
        }
        case USSR_OP_LOG: event(m, HostEventKind::log, printable_log(cmd.bytes)); break;
        default: break;
      }
    }
    s.commands.clear();
  }

  // one control point at the current time: wake who is due, collect, apply in module order
  void control_point() {
    std::vector<int> awake;
    for (int m = 0; m < static_cast<int>(slots.size()); ++m)
      if (due(m) && boundary_check(m)) awake.push_back(m);
    if (awake.empty()) return;
    for (int m : awake) send_tick(m);
    collect_turns(awake);
    for (int m : awake)
      if (slots[m].alive) apply(m);
  }

  // physics steps that can be taken at once: no controller can become due before them
  int quiet_steps(double t) const {
    const double dt = world.dt(), now = world.time();
    double until = t;
    for (const Slot& s : slots) {
      if (!s.alive) continue;
      if (s.sleep_flags & USSR_SLEEP_WAKE_ON_IDLE) return 1;  // idleness is checked every step
      until = std::min(until, (static_cast<double>(s.wake_ms) - 0.5) / 1000.0);
    }
    until = std::min(until, comm.next_delivery());  // a delivery may wake someone
    const double k = std::floor((until - now) / dt + 1e-6);
    return k < 1 ? 1 : static_cast<int>(std::min(k, 20.0));
  }

  void run_until(double t) {
    USSR_THROW_UNLESS(!closed, "the controller host has been shut down");
    const double eps = 0.25 * world.dt();
    while (world.time() < t - eps) {
      const double t0 = wall_now();
      control_point();
      fault_check();
      // a stretch where every controller sleeps costs one World::step call, not one per step
      const int n = quiet_steps(t - eps);
      const double t1 = wall_now();
      world.step(n);
      const double t2 = wall_now();
      comm.advance();
      steps += n;
      const double t3 = wall_now();
      timings.controllers += (t1 - t0) + (wall_now() - t3);
      timings.comm += t3 - t2;
    }
    fault_check();
  }

  void shutdown() {
    if (closed) return;
    closed = true;
    std::uint8_t bye[3];
    UssrCursor c = ussr_cursor(bye, sizeof bye);
    const bool encoded = ussr_encode_bye(&c) == USSR_OK;
    for (Slot& s : slots)
      if (encoded && s.fd >= 0) write_all(s.fd, bye, c.pos, 0.1);
    for (const Pending& p : pending) ::close(p.fd);
    pending.clear();
    // give the processes a moment to leave on their own, then kill the rest
    const double deadline = wall_now() + 1.0;
    for (Slot& s : slots) {
      if (s.pid > 0 && reap_process(s.pid, std::max(0.0, deadline - wall_now())).empty()) kill_process(s.pid);
      s.pid = -1;
      if (s.fd >= 0) ::close(s.fd), s.fd = -1;
      s.alive = false;
    }
    listener.close();
  }
};

ControllerHost::ControllerHost(World& world, const HostConfig& cfg, std::uint64_t seed) {
  USSR_THROW_UNLESS(cfg.turn_timeout > 0, "turn_timeout must be positive, got ", cfg.turn_timeout);
  USSR_THROW_UNLESS(cfg.blocked_timeout > 0, "blocked_timeout must be positive, got ", cfg.blocked_timeout);
  USSR_THROW_UNLESS(cfg.proximity_range > 0, "proximity_range must be positive, got ", cfg.proximity_range);
  impl_ = std::make_unique<Impl>(world, cfg, seed);
}

ControllerHost::~ControllerHost() {
  try {
    impl_->shutdown();
  } catch (...) {
  }
}

const std::string& ControllerHost::endpoint() const { return impl_->listener.endpoint(); }

void ControllerHost::launch(int m, const std::vector<std::string>& argv, const std::string& args) {
  USSR_CHECK_INDEX(m, static_cast<int>(impl_->slots.size()), "module");
  Slot& s = impl_->slots[m];
  USSR_THROW_UNLESS(!s.expected, "module ", m, " already has a controller");
  USSR_THROW_UNLESS(!argv.empty(), "launch needs an executable");
  s.expected = true, s.args = args, s.program = argv[0], s.token = random_token(16);
  s.pid = spawn_process(argv, {"USSR_SOCKET=" + endpoint(), cat("USSR_MODULE=", m), "USSR_TOKEN=" + s.token});
}

void ControllerHost::expect(int m, const std::string& args, const std::string& token) {
  USSR_CHECK_INDEX(m, static_cast<int>(impl_->slots.size()), "module");
  Slot& s = impl_->slots[m];
  USSR_THROW_UNLESS(!s.expected, "module ", m, " already has a controller");
  USSR_THROW_UNLESS(token.size() <= USSR_MAX_TOKEN, "a controller token has at most ", USSR_MAX_TOKEN, " bytes, got ", token.size());
  s.expected = true, s.args = args, s.token = token;
}

bool ControllerHost::wait_hellos(double timeout) { return impl_->wait_hellos(timeout); }

std::vector<int> ControllerHost::missing() const {
  std::vector<int> out;
  for (size_t m = 0; m < impl_->slots.size(); ++m)
    if (impl_->slots[m].expected && !impl_->slots[m].connected) out.push_back(static_cast<int>(m));
  return out;
}

void ControllerHost::run_until(double t) { impl_->run_until(t); }

const World& ControllerHost::world() const { return impl_->world; }

void ControllerHost::broadcast(const std::vector<std::uint8_t>& data) { impl_->comm.broadcast(data); }

void ControllerHost::send_to(int m, const std::vector<std::uint8_t>& data) { impl_->comm.send_to(m, data); }

std::vector<HostEvent> ControllerHost::take_events() {
  std::vector<HostEvent> out;
  out.swap(impl_->events);
  return out;
}

bool ControllerHost::alive(int m) const {
  USSR_CHECK_INDEX(m, static_cast<int>(impl_->slots.size()), "module");
  return impl_->slots[m].alive;
}

bool ControllerHost::has_controller(int m) const {
  USSR_CHECK_INDEX(m, static_cast<int>(impl_->slots.size()), "module");
  return impl_->slots[m].expected;
}

int ControllerHost::pid(int m) const {
  USSR_CHECK_INDEX(m, static_cast<int>(impl_->slots.size()), "module");
  return impl_->slots[m].pid;
}

std::int64_t ControllerHost::turns(int m) const {
  USSR_CHECK_INDEX(m, static_cast<int>(impl_->slots.size()), "module");
  return impl_->slots[m].turns;
}

HostTimings ControllerHost::timings() const {
  HostTimings t = impl_->timings;
  for (const auto& s : impl_->slots) t.turns += s.turns;
  return t;
}

Comm& ControllerHost::comm() { return impl_->comm; }

void ControllerHost::shutdown() { impl_->shutdown(); }

}  // namespace ussr
