// SPDX-License-Identifier: MIT
// The controller host's hello rules on byte buffers, without sockets: who may claim a module,
// and what every other first frame is told.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "handshake.h"
#include "protocol.h"

using namespace ussr;

namespace {
using Bytes = std::vector<std::uint8_t>;

const std::string kWrongToken = "no module is waiting for a controller with this token (USSR_TOKEN)";
const std::string kMalformed = "malformed HELLO (expected version, module and a token of at most 32 bytes)";

// a frame as on the wire: u16 length (opcode and payload), opcode, payload
Bytes frame(std::uint8_t op, const Bytes& payload) {
  const size_t n = payload.size() + 1;
  Bytes f(2 + n);
  f[0] = static_cast<std::uint8_t>(n & 0xff), f[1] = static_cast<std::uint8_t>(n >> 8), f[2] = op;
  std::copy(payload.begin(), payload.end(), f.begin() + 3);
  return f;
}

// a HELLO payload, written by hand so that any version and token length can be sent
Bytes hello(std::uint16_t module, const std::string& token, std::uint16_t version = USSR_PROTOCOL_VERSION) {
  Bytes p{static_cast<std::uint8_t>(version & 0xff), static_cast<std::uint8_t>(version >> 8),
          static_cast<std::uint8_t>(module & 0xff), static_cast<std::uint8_t>(module >> 8),
          static_cast<std::uint8_t>(token.size())};
  p.insert(p.end(), token.begin(), token.end());
  return frame(USSR_OP_HELLO, p);
}

// three modules: 0 launched by the host with token "t0", 1 and 2 external with "ext", and 3 with no
// controller
Handshake three() {
  Handshake h({"module 'a' (0)", "module 'b' (1)", "module 'c' (2)", "module 'd' (3)"});
  h.expect(0, "t0", "args of a");
  h.launched(0);
  h.expect(1, "ext", "");
  h.expect(2, "ext", "");
  return h;
}

std::string refused(Handshake& h, const Bytes& in) {
  const HelloVerdict v = h.hello(in);
  REQUIRE(v.kind == HelloVerdict::refuse);
  return v.reason;
}
}  // namespace

TEST_CASE("a HELLO with the module's token is welcomed; the bytes after it are not part of it") {
  Handshake h = three();
  CHECK(h.missing() == std::vector<int>{0, 1, 2});
  Bytes in = hello(0, "t0");
  const size_t size = in.size();
  in.push_back(0x42);  // sent too early: the host judges it at the module's first tick
  const HelloVerdict v = h.hello(in);
  CHECK(v.kind == HelloVerdict::welcome);
  CHECK(v.module == 0);
  CHECK(v.size == size);
  CHECK(h.settled(0));
  CHECK(h.args(0) == "args of a");
  CHECK(h.missing() == std::vector<int>{1, 2});
}

TEST_CASE("an incomplete HELLO waits for more bytes and claims nothing") {
  Handshake h = three();
  const Bytes full = hello(1, "ext");
  for (size_t n = 0; n < full.size(); ++n) {
    const HelloVerdict v = h.hello(Bytes(full.begin(), full.begin() + static_cast<long>(n)));
    CHECK(v.kind == HelloVerdict::more);
    CHECK(v.reason.empty());
  }
  CHECK(h.missing() == std::vector<int>{0, 1, 2});
}

TEST_CASE("a wrong token, another module's token and a module without a controller all get the same answer") {
  Handshake h = three();
  for (const Bytes& in : {hello(0, "t1"), hello(0, "t"), hello(0, "t00"), hello(0, ""), hello(0, "ext"), hello(1, "t0"),
                          hello(3, ""), hello(3, "t0"), hello(4, "t0"), hello(0xfffe, "ext")})
    CHECK(refused(h, in) == kWrongToken);
  CHECK(h.missing() == std::vector<int>{0, 1, 2});
}

TEST_CASE("a module that has its controller is named in the refusal, but only to one who knows its token") {
  Handshake h = three();
  REQUIRE(h.hello(hello(1, "ext")).kind == HelloVerdict::welcome);
  CHECK(refused(h, hello(1, "ext")) == "module 'b' (1) already has a controller");
  CHECK(refused(h, hello(1, "guess")) == kWrongToken);
  // a launched controller that died before its hello is settled the same way
  h.settle(0);
  CHECK(refused(h, hello(0, "t0")) == "module 'a' (0) already has a controller");
  CHECK(h.missing() == std::vector<int>{2});
}

TEST_CASE("ANY_MODULE claims the first open module with its token, never one the host launched") {
  Handshake h = three();
  CHECK(refused(h, hello(USSR_ANY_MODULE, "t0")) == kWrongToken);  // module 0 is launched
  HelloVerdict v = h.hello(hello(USSR_ANY_MODULE, "ext"));
  CHECK((v.kind == HelloVerdict::welcome && v.module == 1));
  v = h.hello(hello(USSR_ANY_MODULE, "ext"));
  CHECK((v.kind == HelloVerdict::welcome && v.module == 2));
  CHECK(refused(h, hello(USSR_ANY_MODULE, "ext")) == kWrongToken);  // none left
  // the launched module is claimed by its number
  v = h.hello(hello(0, "t0"));
  CHECK((v.kind == HelloVerdict::welcome && v.module == 0));
  CHECK(h.missing().empty());
}

TEST_CASE("another protocol version is refused with both versions, whatever follows it") {
  Handshake h = three();
  CHECK(refused(h, hello(0, "t0", 1)) == "protocol version 1 is not supported (this simulator speaks 2)");
  CHECK(refused(h, hello(0, "t0", 3)) == "protocol version 3 is not supported (this simulator speaks 2)");
  CHECK(refused(h, frame(USSR_OP_HELLO, {0x07, 0x00})) ==
        "protocol version 7 is not supported (this simulator speaks 2)");
  CHECK_FALSE(h.settled(0));
}

TEST_CASE("a first frame that is not a HELLO, or is not a frame, is refused") {
  Handshake h = three();
  const std::string first = "expected a HELLO frame first";
  CHECK(refused(h, frame(USSR_OP_SLEEP, {0, 0, 0, 0, 0})) == first);
  CHECK(refused(h, frame(USSR_OP_WELCOME, {})) == first);
  CHECK(refused(h, Bytes{0, 0, USSR_OP_HELLO}) == first);                   // length 0
  CHECK(refused(h, Bytes{USSR_MAX_FRAME + 1, 0, USSR_OP_HELLO}) == first);  // longer than any frame
  CHECK(refused(h, Bytes{0xff, 0xff}) == first);                            // judged on its length alone
}

TEST_CASE("a malformed HELLO is refused: truncated, too long, or a token over 32 bytes") {
  Handshake h = three();
  Bytes cut = hello(1, "ext");
  cut.pop_back();
  cut[0] = static_cast<std::uint8_t>(cut[0] - 1);  // a complete frame whose token ends early
  CHECK(refused(h, cut) == kMalformed);
  Bytes extra = hello(1, "ext");
  extra.push_back(0);
  extra[0] = static_cast<std::uint8_t>(extra[0] + 1);  // a byte after the token inside the frame
  CHECK(refused(h, extra) == kMalformed);
  CHECK(refused(h, hello(1, std::string(33, 'x'))) == kMalformed);
  CHECK(refused(h, frame(USSR_OP_HELLO, {})) == kMalformed);
  CHECK(h.missing() == std::vector<int>{0, 1, 2});
}

TEST_CASE("a token of 32 bytes, and an empty one, claim a module that expects them") {
  Handshake h({"module 'a' (0)", "module 'b' (1)"});
  h.expect(0, std::string(32, 'k'), "");
  h.expect(1, "", "");
  CHECK(h.hello(hello(0, std::string(32, 'k'))).kind == HelloVerdict::welcome);
  CHECK(h.hello(hello(USSR_ANY_MODULE, "")).module == 1);
}

TEST_CASE("REFUSE carries the reason, cut to 150 bytes") {
  for (const std::string& reason : {std::string("no"), std::string(150, 'r'), std::string(400, 'r')}) {
    const Bytes f = refuse_frame(reason);
    std::uint16_t len = 0;
    REQUIRE(ussr_frame_peek(f.data(), static_cast<std::uint16_t>(f.size()), &len) == USSR_OK);
    CHECK(f.size() == 2u + len);
    CHECK(f[2] == USSR_OP_REFUSE);
    UssrString text{};
    REQUIRE(ussr_decode_refuse(f.data() + 3, static_cast<std::uint16_t>(len - 1), &text) == USSR_OK);
    CHECK(std::string(reinterpret_cast<const char*>(text.text), text.size) == reason.substr(0, 150));
  }
}

TEST_CASE("module seeds are fixed by the run's seed and differ between modules") {
  // pinned: a controller's random numbers, and so a run, depend on them
  CHECK(module_seed(0, 0) == module_seed(0, 0));
  CHECK(module_seed(0, 0) != module_seed(0, 1));
  CHECK(module_seed(0, 1) != module_seed(1, 0));
  CHECK(module_seed(7, 3) == 4150140766u);
}
