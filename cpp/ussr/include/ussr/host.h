// SPDX-License-Identifier: MIT
// The simulator side of the controller socket: starts or accepts one controller process per
// module and runs them in lockstep with the physics (cpp/controllers/protocol/protocol.h).
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ussr/comm.h"
#include "ussr/world.h"

namespace ussr {

/// Settings of a controller host.
struct HostConfig {
  std::string endpoint;  ///< "unix:/path" (or a bare path) or "tcp:HOST:PORT" (PORT 0 picks one).
  /// CPU time a controller the host started may use to answer one tick [s] (wall time for an
  /// external controller, whose CPU time the host cannot see).
  double turn_timeout = 5.0;
  /// Wall time a started controller may wait inside one turn without using CPU [s] (blocked).
  double blocked_timeout = 60.0;
  bool strict = false;           ///< Any controller fault stops the run with ControllerError.
  double proximity_range = 0.3;  ///< Range of the proximity sensors [m].
};

/// What happened to a controller (reported, not printed).
enum class HostEventKind {
  log,        ///< The controller logged a line.
  connected,  ///< The controller said hello.
  exited,     ///< The controller process ended or closed its socket; its module goes limp.
  hung,       ///< No answer within the turn timeout; killed; its module goes limp.
  protocol,   ///< A malformed, truncated, oversized or invalid frame; cut off; its module goes limp.
  refused,    ///< A connection was refused at hello (wrong version or module).
};

/// One event, in simulated-time order.
struct HostEvent {
  double time = 0;  ///< Simulated time [s].
  int module = -1;  ///< Module index, -1 if none.
  HostEventKind kind = HostEventKind::log;
  std::string text;
  bool fault() const {
    return kind == HostEventKind::exited || kind == HostEventKind::hung || kind == HostEventKind::protocol;
  }
};

/// Wall time the host spent outside World::step since it started [s] (profiling).
struct HostTimings {
  double controllers = 0;  ///< Turns: ticks out, waiting for the controllers, their commands applied.
  double comm = 0;         ///< The communication model between steps (IR and radio deliveries).
  std::int64_t turns = 0;  ///< Controller turns, all modules.
};

/// Runs the controllers of a world's modules in lockstep; owns the Comm model.
class ControllerHost {
 public:
  /// Listen on cfg.endpoint for the controllers of world's modules.
  ControllerHost(World& world, const HostConfig& cfg, std::uint64_t seed);
  ~ControllerHost();
  ControllerHost(const ControllerHost&) = delete;
  ControllerHost& operator=(const ControllerHost&) = delete;

  /// The endpoint controllers connect to (with the TCP port resolved).
  const std::string& endpoint() const;
  /// Start a controller process for module m (argv[0] the executable; args go to it in WELCOME),
  /// with its own random HELLO token in USSR_TOKEN.
  void launch(int m, const std::vector<std::string>& argv, const std::string& args);
  /// Expect an externally started controller for module m, which must say hello with token.
  void expect(int m, const std::string& args, const std::string& token);
  /// Accept hellos for up to timeout [s wall]; true once every expected controller has connected or died.
  bool wait_hellos(double timeout);
  /// Modules still waiting for their controller's hello.
  std::vector<int> missing() const;
  /// Step physics and controllers in lockstep until the world's time reaches t [s].
  void run_until(double t);
  /// The world the host steps.
  const World& world() const;
  /// Send a supervisor radio packet to every module (received at its next tick).
  void broadcast(const std::vector<std::uint8_t>& data);
  /// Send a supervisor radio packet to module m only (received at its next tick).
  void send_to(int m, const std::vector<std::uint8_t>& data);
  /// Remove and return the events so far.
  std::vector<HostEvent> take_events();
  /// True if module m has a controller that is still running.
  bool alive(int m) const;
  /// True if module m was given a controller.
  bool has_controller(int m) const;
  /// Process id of module m's launched controller, -1 if none.
  int pid(int m) const;
  /// Controller turns (ticks answered) of module m since the start.
  std::int64_t turns(int m) const;
  /// Wall time by stage since the start (see HostTimings).
  HostTimings timings() const;
  /// The communication model.
  Comm& comm();
  /// Tell every controller the run is over, reap or kill the processes, remove the socket.
  void shutdown();

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace ussr
