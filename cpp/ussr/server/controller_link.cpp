// SPDX-License-Identifier: MIT
// A controller's frames: split, decoded with the codec and checked against its module, so that a
// malformed or impossible command cuts the controller off with what was wrong, never the host.
#include "controller_link.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>

#include "endpoint.h"
#include "ussr/error.h"

namespace ussr {

namespace {

Reading fault(HostEventKind kind, std::string reason) {
  Reading r;
  r.kind = Reading::fault, r.cut = kind, r.reason = std::move(reason);
  return r;
}

// what is wrong with a frame of n payload bytes that the codec would not decode
std::string bad_frame(const UssrOpcodeInfo& info, size_t n, int8_t st) {
  if (!info.variable && (st == USSR_E_SHORT || st == USSR_E_LONG))
    return cat(info.name, " with ", n, " payload bytes (expected ", int(info.payload), ")");
  return cat(info.name, " with ", n, " payload bytes: ", ussr_status_text(st));
}

// decode one command frame into cmd with the codec, and check it against a module of joints and
// connectors; empty string if fine, else what is wrong
std::string decode(const std::uint8_t* f, std::uint16_t len, int joints, int connectors, Command& cmd) {
  const UssrOpcodeInfo* info = ussr_opcode_info(f[0]);
  if (!info || !(info->direction & USSR_TO_SIMULATOR) || f[0] == USSR_OP_HELLO)
    return cat("unknown or misdirected opcode 0x", std::hex, int(f[0]));
  UssrMessage& msg = cmd.msg;
  const int8_t st = ussr_decode_message(f, len, &msg);
  if (st != USSR_OK) return bad_frame(*info, len - 1u, st);
  switch (msg.op) {
    case USSR_OP_ROTATE_TO: {
      const UssrRotateTo& r = msg.u.rotate_to;
      if (r.joint >= joints) return cat("ROTATE_TO joint ", int(r.joint), " does not exist");
      if (!std::isfinite(r.angle)) return "ROTATE_TO angle is not finite";
      if (r.dir < -1 || r.dir > 1) return cat("ROTATE_TO direction ", int(r.dir), " is not -1, 0 or 1");
      break;
    }
    case USSR_OP_ROTATE_CONTINUOUS: {
      const UssrRotateContinuous& r = msg.u.rotate_continuous;
      if (r.joint >= joints) return cat("ROTATE_CONTINUOUS joint ", int(r.joint), " does not exist");
      if (!(std::abs(r.speed) <= 1.0f)) return cat("ROTATE_CONTINUOUS speed ", r.speed, " is outside [-1, 1]");
      break;
    }
    case USSR_OP_STOP:
      if (msg.u.value >= joints) return cat("STOP joint ", int(msg.u.value), " does not exist");
      break;
    case USSR_OP_CONNECT:
    case USSR_OP_DISCONNECT:
      if (msg.u.value >= connectors) return cat("connector ", int(msg.u.value), " does not exist");
      break;
    case USSR_OP_SEND:
      if (msg.u.packet.channel != USSR_CHANNEL_RADIO && msg.u.packet.channel >= connectors)
        return cat("SEND on channel ", int(msg.u.packet.channel), ", which does not exist");
      cmd.bytes.assign(msg.u.packet.data, msg.u.packet.data + msg.u.packet.size);
      break;
    case USSR_OP_LOG:
      cmd.bytes.assign(msg.u.text.text, msg.u.text.text + msg.u.text.size);
      break;
    default:
      break;  // SLEEP, SENSE and BYE act on the turn, not on the world
  }
  return "";
}

}  // namespace

ControllerLink::ControllerLink(ControllerLink&& o) noexcept
    : fd_(std::exchange(o.fd_, -1)),
      in_(std::move(o.in_)),
      commands_(std::move(o.commands_)),
      frames_(o.frames_),
      sense_(o.sense_) {}

ControllerLink& ControllerLink::operator=(ControllerLink&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = std::exchange(o.fd_, -1), in_ = std::move(o.in_), commands_ = std::move(o.commands_);
    frames_ = o.frames_, sense_ = o.sense_;
  }
  return *this;
}

void ControllerLink::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

long ControllerLink::read() { return read_some(fd_, in_); }

void ControllerLink::consume(size_t n) {
  in_.erase(in_.begin(), in_.begin() + static_cast<long>(std::min(n, in_.size())));
}

std::string ControllerLink::write(const std::uint8_t* data, size_t n, double timeout) const {
  return write_all(fd_, data, n, timeout);
}

void ControllerLink::start_turn() { commands_.clear(), frames_ = 0; }

Reading ControllerLink::pump(int joints, int connectors) {
  const long r = read();
  if (r == 0 || r == -2)
    return fault(HostEventKind::exited, partial() ? "closed its connection inside a frame (truncated)"
                                                  : "closed its connection during its turn");
  if (r < 0) return {};
  return parse(joints, connectors);
}

Reading ControllerLink::parse(int joints, int connectors) {
  Reading out;
  size_t pos = 0;
  while (out.kind == Reading::more && pos < in_.size()) {
    std::uint16_t len = 0;
    const size_t avail = std::min<size_t>(in_.size() - pos, 65535);
    const int8_t st = ussr_frame_peek(in_.data() + pos, static_cast<std::uint16_t>(avail), &len);
    if (st == USSR_E_SHORT) break;
    if (st != USSR_OK) {
      const unsigned claimed = in_[pos] | (avail > 1 ? in_[pos + 1] << 8 : 0);
      return fault(HostEventKind::protocol,
                   cat("sent a frame of length ", claimed, " (allowed 1 to ", USSR_MAX_FRAME, ")"));
    }
    if (++frames_ > USSR_MAX_TURN_FRAMES)
      return fault(HostEventKind::protocol, cat("sent more than ", USSR_MAX_TURN_FRAMES, " frames in one turn"));
    Command cmd;
    const std::string err = decode(in_.data() + pos + 2, len, joints, connectors, cmd);
    pos += 2u + len;
    if (!err.empty()) return fault(HostEventKind::protocol, "sent a bad frame: " + err);
    switch (cmd.msg.op) {
      case USSR_OP_BYE:
        return fault(HostEventKind::exited, "said goodbye");
      case USSR_OP_SLEEP:
        out.kind = Reading::slept, out.wake_ms = cmd.msg.u.sleep.wake, out.flags = cmd.msg.u.sleep.flags;
        break;
      case USSR_OP_SENSE:
        sense_ = cmd.msg.u.value;
        break;
      default:
        commands_.push_back(std::move(cmd));
    }
  }
  consume(pos);
  return out;
}

Reading ControllerLink::boundary() {
  const long r = read();
  if (!in_.empty()) return fault(HostEventKind::protocol, "sent a frame outside its turn");
  if (r == 0 || r == -2) return fault(HostEventKind::exited, "closed its connection");
  return {};
}

}  // namespace ussr
