// SPDX-License-Identifier: MIT
// The lockstep controller host: it composes the handshake (handshake.h: who may connect), the
// links (controller_link.h: frames in and out) and the wake rules (scheduler.h: who is awake), and
// adds what needs the world or the processes: ticks with sensors, commands applied, hung turns.
// Controllers answer in parallel; their commands are applied in module order, so a run is
// deterministic whatever the OS scheduler does.
#include "ussr/host.h"

#include <poll.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "controller_link.h"
#include "endpoint.h"
#include "handshake.h"
#include "process.h"
#include "protocol.h"
#include "scheduler.h"
#include "ussr/error.h"

namespace ussr {

namespace {

// what the host keeps of a module's controller beyond the handshake and the wake rules
struct Slot {
  ControllerLink link;
  pid_t pid = -1;
  std::string program;      // a launched controller's executable
  double turn_started = 0;  // wall time [s]
  double turn_cpu = 0;      // the process's CPU time when its turn started [s]
};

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
      if (c >= 0x20 && c != 0x7f)
        out += static_cast<char>(c);
      else if (c == '\t')
        out += ' ';
      else
        escape(c);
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
    ok = ok && !(n == 3 && (cp < 0x800 || (cp >= 0xd800 && cp <= 0xdfff))) &&
         !(n == 4 && (cp < 0x10000 || cp > 0x10ffff)) && !(cp >= 0x80 && cp <= 0x9f);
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
  Handshake handshake;
  TurnScheduler scheduler;
  WakeProbes probes;
  std::vector<ControllerLink> pending;  // connected, no HELLO answered yet
  std::vector<HostEvent> events;
  bool closed = false;
  HostTimings timings;

  Impl(World& w, const HostConfig& c, std::uint64_t s)
      : world(w),
        cfg(c),
        seed(s),
        listener(c.endpoint),
        comm(w, s),
        slots(w.num_modules()),
        handshake(labels()),
        scheduler(w.num_modules()) {
    probes.has_packets = [this](int m) { return comm.has_packets(m); };
    probes.idle = [this](int m) { return idle(m); };
    probes.admit = [this](int m) { return boundary_check(m); };
  }

  std::string who(int m) const { return cat("module '", world.module_name(m), "' (", m, ")"); }

  std::vector<std::string> labels() const {
    std::vector<std::string> out;
    for (int m = 0; m < world.num_modules(); ++m) out.push_back(who(m));
    return out;
  }

  void event(int m, HostEventKind kind, const std::string& text) {
    events.push_back(HostEvent{world.time(), m, kind, text});
  }

  // cut a controller off: close its socket, kill it if it was ours, and let its module go limp
  void cut_off(int m, HostEventKind kind, const std::string& reason) {
    if (!scheduler.alive(m)) return;
    scheduler.stop(m);
    Slot& s = slots[m];
    s.link.close();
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

  // cut module m off if what its link read is a fault; false if it was
  bool judge(int m, const Reading& r) {
    if (r.kind != Reading::fault) return true;
    cut_off(m, r.cut, r.reason);
    return false;
  }

  void fault_check() {
    if (!cfg.strict) return;
    for (const HostEvent& e : events)
      if (e.fault()) throw ControllerError(e.text + " [strict mode]");
  }

  // ---- hello ------------------------------------------------------------------------------

  void refuse(ControllerLink& p, const std::string& reason) {
    const std::vector<std::uint8_t> frame = refuse_frame(reason);
    if (!frame.empty()) p.write(frame.data(), frame.size(), 0.2);
    p.close();
    event(-1, HostEventKind::refused, "refused a controller: " + reason);
  }

  // answer a pending connection's HELLO; true if it is done (welcomed or refused)
  bool try_hello(ControllerLink& p) {
    const HelloVerdict v = handshake.hello(p.input());
    if (v.kind == HelloVerdict::more) return false;
    if (v.kind == HelloVerdict::refuse) {
      refuse(p, v.reason);
      return true;
    }
    const int m = v.module;
    Slot& s = slots[m];
    s.link = std::move(p);
    s.link.consume(v.size);
    scheduler.connect(m);
    // welcome: who the module is, its seed and arguments
    std::uint8_t buf[USSR_MAX_FRAME + 2];
    UssrCursor w = ussr_cursor(buf, sizeof buf);
    const std::string name = world.module_name(m).substr(0, USSR_MAX_NAME);
    const std::string args = handshake.args(m).substr(0, USSR_MAX_ARGS);
    UssrWelcome wm{};
    wm.version = USSR_PROTOCOL_VERSION;
    wm.module = static_cast<std::uint16_t>(m);
    wm.module_count = static_cast<std::uint16_t>(slots.size());
    wm.seed = module_seed(seed, m);
    wm.time = now_ms();
    wm.family = world.module_kind(m) == ModuleKind::mtran ? USSR_FAMILY_MTRAN : USSR_FAMILY_ATRON;
    wm.connectors = static_cast<std::uint8_t>(world.num_connectors(m));
    wm.joints = static_cast<std::uint8_t>(world.num_joints(m));
    wm.name_size = static_cast<std::uint8_t>(name.size());
    wm.name = reinterpret_cast<const std::uint8_t*>(name.data());
    wm.args_size = static_cast<std::uint8_t>(args.size());
    wm.args = reinterpret_cast<const std::uint8_t*>(args.data());
    const int8_t enc = ussr_encode_welcome(&w, &wm);
    std::string err = enc == USSR_OK ? s.link.write(buf, w.pos, cfg.blocked_timeout)
                                     : cat("WELCOME does not encode: ", ussr_status_text(enc));
    event(m, HostEventKind::connected, cat(who(m), ": controller connected"));
    if (!err.empty()) cut_off(m, HostEventKind::exited, "could not be welcomed: " + err);
    return true;
  }

  bool wait_hellos(double timeout) {
    const double deadline = wall_now() + timeout;
    for (;;) {
      for (int fd; (fd = listener.accept_one()) >= 0;) pending.emplace_back(fd);
      // read hellos
      for (size_t i = 0; i < pending.size();) {
        const long r = pending[i].read();
        const bool done = r == 0 || r == -2 || try_hello(pending[i]);  // a closed one is dropped
        if (done)
          pending.erase(pending.begin() + static_cast<long>(i));
        else
          ++i;
      }
      // a launched controller that died before its hello
      for (int m = 0; m < static_cast<int>(slots.size()); ++m) {
        Slot& s = slots[m];
        if (handshake.expected(m) && !handshake.settled(m) && s.pid > 0) {
          std::string how = reap_process(s.pid, 0);
          if (!how.empty()) {
            s.pid = -1;
            handshake.settle(m);  // it will never connect
            world.power_off(m);
            event(m, HostEventKind::exited,
                  cat(who(m), ": controller '", s.program, "' ", how, " before saying hello; the module goes limp"));
          }
        }
      }
      fault_check();
      if (handshake.missing().empty()) return true;
      double left = deadline - wall_now();
      if (left <= 0) return false;
      std::vector<pollfd> fds{{listener.fd(), POLLIN, 0}};
      for (const ControllerLink& p : pending) fds.push_back({p.fd(), POLLIN, 0});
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
    int8_t st = put_sensors(b, m, (s.link.sense() & USSR_SENSE_PROXIMITY) != 0);
    UssrTick tick{now_ms(), static_cast<std::uint8_t>(packets.size()), static_cast<std::uint8_t>(b.pos), block};
    if (st == USSR_OK) st = ussr_encode_tick(&c, &tick);
    for (size_t i = 0; i < packets.size() && st == USSR_OK; ++i) {
      const Packet& p = packets[i];
      UssrPacket pm{static_cast<std::uint8_t>(p.channel), static_cast<std::uint8_t>(p.data.size()), p.data.data()};
      st = ussr_encode_packet(&c, &pm);
    }
    // the world and comm only make what the protocol can carry, so this is a bug, not a fault
    USSR_THROW_UNLESS(st == USSR_OK, "the tick of ", who(m), " does not encode: ", ussr_status_text(st));
    scheduler.start_turn(m);
    s.link.start_turn();
    s.turn_started = wall_now();
    s.turn_cpu = s.pid > 0 ? process_cpu_time(s.pid) : 0;
    std::string err = s.link.write(out.data(), c.pos, cfg.blocked_timeout);
    if (!err.empty()) cut_off(m, HostEventKind::exited, "stopped listening: " + err);
  }

  // before module m's tick: what it sent since its SLEEP, or that it closed the link, is judged
  // now; false if it was cut off
  bool boundary_check(int m) { return judge(m, slots[m].link.boundary()); }

  // read module m's turn from its socket
  void pump(int m) {
    const Reading r = slots[m].link.pump(world.num_joints(m), world.num_connectors(m));
    if (r.kind == Reading::slept) scheduler.sleep(m, r.wake_ms, r.flags);
    judge(m, r);
  }

  // wait for every controller in a turn to end it with SLEEP
  void collect_turns(const std::vector<int>& awake) {
    std::vector<pollfd> fds;
    std::vector<int> who_fd;
    for (;;) {
      fds.clear(), who_fd.clear();
      double oldest = std::numeric_limits<double>::infinity();
      for (int m : awake)
        if (scheduler.in_turn(m)) {
          fds.push_back({slots[m].link.fd(), POLLIN, 0}), who_fd.push_back(m);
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
    const Slot& s = slots[m];
    if (!scheduler.in_turn(m)) return;
    const double wall = wall_now() - s.turn_started;
    const char* truncated = s.link.partial() ? " after a truncated frame" : "";
    if (s.pid > 0) {
      const double cpu = process_cpu_time(s.pid);
      if (cpu >= 0 && cpu - s.turn_cpu >= cfg.turn_timeout)
        cut_off(m, HostEventKind::hung,
                cat("used ", cfg.turn_timeout, " s of CPU time in one turn without answering", truncated, " (hung)"));
      else if (wall >= cfg.blocked_timeout)
        cut_off(m, HostEventKind::hung,
                cat("waited ", cfg.blocked_timeout, " s of wall time in one turn without answering", truncated,
                    " (blocked)"));
    } else if (wall >= cfg.turn_timeout) {
      cut_off(m, HostEventKind::hung,
              cat("did not answer within ", cfg.turn_timeout, " s of wall time", truncated, " (hung)"));
    }
  }

  void apply(int m) {
    for (const Command& cmd : slots[m].link.take_commands()) {
      const UssrMessage& c = cmd.msg;
      switch (c.op) {
        case USSR_OP_ROTATE_TO: {
          const int dir = c.u.rotate_to.dir;
          world.rotate_to(m, c.u.rotate_to.angle,
                          dir > 0   ? Direction::positive
                          : dir < 0 ? Direction::negative
                                    : Direction::shortest,
                          c.u.rotate_to.joint);
          break;
        }
        case USSR_OP_ROTATE_CONTINUOUS:
          world.rotate_continuous(m, c.u.rotate_continuous.speed, c.u.rotate_continuous.joint);
          break;
        case USSR_OP_STOP:
          world.stop(m, c.u.value);
          break;
        case USSR_OP_CONNECT:
          world.connect(m, c.u.value);
          break;
        case USSR_OP_DISCONNECT:
          world.disconnect(m, c.u.value);
          break;
        case USSR_OP_SEND: {
          const int channel = c.u.packet.channel;
          comm.send(m, channel == USSR_CHANNEL_RADIO ? kRadioChannel : channel, cmd.bytes);
          break;
        }
        case USSR_OP_LOG:
          event(m, HostEventKind::log, printable_log(cmd.bytes));
          break;
        default:
          break;
      }
    }
  }

  // one control point at the current time: wake who is due, collect, apply in module order
  void control_point() {
    const std::vector<int> awake = scheduler.awake(now_ms(), probes);
    if (awake.empty()) return;
    for (int m : awake) send_tick(m);
    collect_turns(awake);
    for (int m : awake)
      if (scheduler.alive(m)) apply(m);
  }

  void run_until(double t) {
    USSR_THROW_UNLESS(!closed, "the controller host has been shut down");
    const double eps = 0.25 * world.dt();
    while (world.time() < t - eps) {
      const double t0 = wall_now();
      control_point();
      fault_check();
      // a stretch where every controller sleeps costs one World::step call, not one per step
      const int n = scheduler.quiet_steps(world.time(), world.dt(), t - eps, comm.next_delivery());
      const double t1 = wall_now();
      world.step(n);
      const double t2 = wall_now();
      comm.advance();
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
    for (const Slot& s : slots)
      if (encoded && s.link.fd() >= 0) s.link.write(bye, c.pos, 0.1);
    pending.clear();
    // give the processes a moment to leave on their own, then kill the rest
    const double deadline = wall_now() + 1.0;
    for (int m = 0; m < static_cast<int>(slots.size()); ++m) {
      Slot& s = slots[m];
      if (s.pid > 0 && reap_process(s.pid, std::max(0.0, deadline - wall_now())).empty()) kill_process(s.pid);
      s.pid = -1;
      s.link.close();
      scheduler.stop(m);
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
  } catch (...) {}
}

const std::string& ControllerHost::endpoint() const { return impl_->listener.endpoint(); }

void ControllerHost::launch(int m, const std::vector<std::string>& argv, const std::string& args) {
  USSR_CHECK_INDEX(m, static_cast<int>(impl_->slots.size()), "module");
  USSR_THROW_UNLESS(!impl_->handshake.expected(m), "module ", m, " already has a controller");
  USSR_THROW_UNLESS(!argv.empty(), "launch needs an executable");
  Slot& s = impl_->slots[m];
  const std::string token = random_token(16);
  impl_->handshake.expect(m, token, args);
  s.program = argv[0];
  s.pid = spawn_process(argv, {"USSR_SOCKET=" + endpoint(), cat("USSR_MODULE=", m), "USSR_TOKEN=" + token});
  impl_->handshake.launched(m);
}

void ControllerHost::expect(int m, const std::string& args, const std::string& token) {
  USSR_CHECK_INDEX(m, static_cast<int>(impl_->slots.size()), "module");
  USSR_THROW_UNLESS(!impl_->handshake.expected(m), "module ", m, " already has a controller");
  USSR_THROW_UNLESS(token.size() <= USSR_MAX_TOKEN, "a controller token has at most ", USSR_MAX_TOKEN, " bytes, got ",
                    token.size());
  impl_->handshake.expect(m, token, args);
}

bool ControllerHost::wait_hellos(double timeout) { return impl_->wait_hellos(timeout); }

std::vector<int> ControllerHost::missing() const { return impl_->handshake.missing(); }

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
  return impl_->scheduler.alive(m);
}

bool ControllerHost::has_controller(int m) const {
  USSR_CHECK_INDEX(m, static_cast<int>(impl_->slots.size()), "module");
  return impl_->handshake.expected(m);
}

int ControllerHost::pid(int m) const {
  USSR_CHECK_INDEX(m, static_cast<int>(impl_->slots.size()), "module");
  return impl_->slots[m].pid;
}

std::int64_t ControllerHost::turns(int m) const {
  USSR_CHECK_INDEX(m, static_cast<int>(impl_->slots.size()), "module");
  return impl_->scheduler.turns(m);
}

HostTimings ControllerHost::timings() const {
  HostTimings t = impl_->timings;
  t.turns += impl_->scheduler.total_turns();
  return t;
}

Comm& ControllerHost::comm() { return impl_->comm; }

void ControllerHost::shutdown() { impl_->shutdown(); }

}  // namespace ussr
