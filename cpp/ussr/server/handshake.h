// SPDX-License-Identifier: MIT
// Internal: which controllers the host waits for, and what it answers a new connection's first
// bytes (HELLO -> WELCOME or REFUSE). Works on byte buffers: no sockets, no world.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace ussr {

/// What the bytes a new connection has sent so far come to.
struct HelloVerdict {
  enum Kind { more, refuse, welcome } kind = more;  ///< more: the HELLO frame is not complete yet
  int module = -1;                                  ///< welcome: the module it claimed
  std::string reason;                               ///< refuse: why (sent in REFUSE and reported)
  size_t size = 0;  ///< welcome: bytes of the HELLO frame (what follows is judged at the first tick)
};

/// The claims on the modules' controllers.
class Handshake {
 public:
  /// who[m] names module m in refusals ("module 'a' (0)").
  explicit Handshake(std::vector<std::string> who) : who_(std::move(who)), claims_(who_.size()) {}

  /// Wait for a controller for module m that says hello with token; args go to it in WELCOME.
  void expect(int m, const std::string& token, const std::string& args);
  /// Module m's controller was started by the host: only a HELLO naming m can claim it.
  void launched(int m);
  /// Module m's controller will never say hello (its process ended before).
  void settle(int m);

  bool expected(int m) const { return claims_[static_cast<size_t>(m)].expected; }
  /// Module m's controller said hello or never will.
  bool settled(int m) const { return claims_[static_cast<size_t>(m)].settled; }
  const std::string& args(int m) const { return claims_[static_cast<size_t>(m)].args; }
  /// Modules expected and not settled, in module order.
  std::vector<int> missing() const;

  /// Judge the first bytes of a connection; a welcome settles the module it claimed.
  HelloVerdict hello(const std::vector<std::uint8_t>& in);

 private:
  struct Claim {
    bool expected = false, launched = false, settled = false;
    std::string token, args;
  };
  int claimant(std::uint16_t module, const std::uint8_t* token, size_t n, std::string& reason) const;
  std::vector<std::string> who_;
  std::vector<Claim> claims_;
};

/// The REFUSE frame with reason (cut to 150 bytes), empty if it does not encode.
std::vector<std::uint8_t> refuse_frame(const std::string& reason);

/// Module m's random seed (in WELCOME) from the run's seed: splitmix64, so neighbours differ.
std::uint32_t module_seed(std::uint64_t seed, int m);

}  // namespace ussr
