// SPDX-License-Identifier: MIT
// The hello rules: a controller claims a module with the module's token; everything else is
// refused with a reason, and a wrong token tells nothing about which modules exist.
#include "handshake.h"

#include <algorithm>
#include <utility>

#include "protocol.h"
#include "ussr/error.h"

namespace ussr {

namespace {

// tokens compared in time independent of where they differ
bool same_token(const std::string& a, const std::uint8_t* b, size_t n) {
  if (a.size() != n) return false;
  unsigned diff = 0;
  for (size_t i = 0; i < n; ++i) diff |= static_cast<unsigned char>(a[i]) ^ b[i];
  return diff == 0;
}

}  // namespace

void Handshake::expect(int m, const std::string& token, const std::string& args) {
  Claim& c = claims_[static_cast<size_t>(m)];
  c.expected = true, c.token = token, c.args = args;
}

void Handshake::launched(int m) { claims_[static_cast<size_t>(m)].launched = true; }

void Handshake::settle(int m) { claims_[static_cast<size_t>(m)].settled = true; }

std::vector<int> Handshake::missing() const {
  std::vector<int> out;
  for (size_t m = 0; m < claims_.size(); ++m)
    if (claims_[m].expected && !claims_[m].settled) out.push_back(static_cast<int>(m));
  return out;
}

HelloVerdict Handshake::hello(const std::vector<std::uint8_t>& in) {
  HelloVerdict v;
  auto refuse = [&v](std::string reason) {
    v.kind = HelloVerdict::refuse, v.reason = std::move(reason);
    return v;
  };
  std::uint16_t len = 0;
  int8_t st = ussr_frame_peek(in.data(), static_cast<std::uint16_t>(std::min<size_t>(in.size(), 65535)), &len);
  if (st == USSR_E_SHORT) return v;
  if (st != USSR_OK || in[2] != USSR_OP_HELLO) return refuse("expected a HELLO frame first");
  UssrHello h{};
  st = ussr_decode_hello(in.data() + 3, static_cast<std::uint16_t>(len - 1), &h);
  // the codec reads the version first: a controller of another version may lay out the rest differently
  if (st == USSR_E_OTHER_VERSION)
    return refuse(
        cat("protocol version ", h.version, " is not supported (this simulator speaks ", USSR_PROTOCOL_VERSION, ")"));
  if (st != USSR_OK) return refuse("malformed HELLO (expected version, module and a token of at most 32 bytes)");
  // a wrong token gets the same answer whether or not the module exists, so it tells nothing
  const char* wrong = "no module is waiting for a controller with this token (USSR_TOKEN)";
  int m = -1;
  if (h.module == USSR_ANY_MODULE) {
    // only a controller nobody started: one the host launched knows its module
    for (size_t k = 0; k < claims_.size() && m < 0; ++k) {
      const Claim& c = claims_[k];
      if (c.expected && !c.settled && !c.launched && same_token(c.token, h.token, h.token_size))
        m = static_cast<int>(k);
    }
    if (m < 0) return refuse(wrong);
  } else {
    m = h.module;
    if (m >= static_cast<int>(claims_.size()) || !claims_[m].expected ||
        !same_token(claims_[m].token, h.token, h.token_size))
      return refuse(wrong);
    if (claims_[m].settled) return refuse(cat(who_[m], " already has a controller"));
  }
  claims_[static_cast<size_t>(m)].settled = true;
  v.kind = HelloVerdict::welcome, v.module = m, v.size = 2u + len;
  return v;
}

std::vector<std::uint8_t> refuse_frame(const std::string& reason) {
  std::vector<std::uint8_t> buf(USSR_MAX_FRAME + 2);
  UssrCursor c = ussr_cursor(buf.data(), static_cast<std::uint16_t>(buf.size()));
  const std::string r = reason.substr(0, 150);
  const UssrString s{static_cast<std::uint8_t>(r.size()), reinterpret_cast<const std::uint8_t*>(r.data())};
  buf.resize(ussr_encode_refuse(&c, &s) == USSR_OK ? c.pos : 0);
  return buf;
}

std::uint32_t module_seed(std::uint64_t seed, int m) {
  std::uint64_t z = seed * 0x9e3779b97f4a7c15ull + static_cast<std::uint64_t>(m) + 1;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return static_cast<std::uint32_t>(z ^ (z >> 31));
}

}  // namespace ussr
