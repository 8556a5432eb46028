# SPDX-License-Identifier: MIT
"""The session with the simulator, in Python: HELLO/WELCOME, turns (TICK, PACKET, SLEEP), time, random
numbers, arguments, sending and the message handler. A line-by-line mirror of the C SDK
(cpp/controllers/src/session.c, args.c, random.c and the socket transport), so a Python controller puts the
same bytes on the wire as the C one. Every frame is encoded and decoded by the protocol's one codec
(cpp/controllers/protocol, bound as ussr._core.protocol): the format has no copy here."""

from __future__ import annotations

import math
import os
import socket
import struct
import sys
import traceback

from .._core import protocol as P

# ---- protocol.h (its values, from the codec) ---------------------------------------------------

PROTOCOL_VERSION = P.VERSION
MAX_FRAME = P.MAX_FRAME
MAX_PACKET = P.MAX_PACKET
MAX_NAME = P.MAX_NAME
MAX_ARGS = P.MAX_ARGS
MAX_LOG = P.MAX_LOG
ANY_MODULE = P.ANY_MODULE
MAX_TOKEN = P.MAX_TOKEN
CHANNEL_RADIO = P.CHANNEL_RADIO

OP_HELLO, OP_WELCOME, OP_REFUSE, OP_TICK, OP_PACKET = P.OP_HELLO, P.OP_WELCOME, P.OP_REFUSE, P.OP_TICK, P.OP_PACKET
OP_SLEEP, OP_ROTATE_TO, OP_ROTATE_CONTINUOUS, OP_STOP = P.OP_SLEEP, P.OP_ROTATE_TO, P.OP_ROTATE_CONTINUOUS, P.OP_STOP
OP_CONNECT, OP_DISCONNECT, OP_SEND, OP_LOG, OP_SENSE = P.OP_CONNECT, P.OP_DISCONNECT, P.OP_SEND, P.OP_LOG, P.OP_SENSE
OP_BYE = P.OP_BYE

SLEEP_WAKE_ON_PACKET = P.SLEEP_WAKE_ON_PACKET
SLEEP_WAKE_ON_IDLE = P.SLEEP_WAKE_ON_IDLE
SENSE_PROXIMITY = P.SENSE_PROXIMITY

FAMILY_ATRON = P.FAMILY_ATRON
FAMILY_MTRAN = P.FAMILY_MTRAN
ATRON_CONNECTORS = P.ATRON_CONNECTORS
MTRAN_CONNECTORS = P.MTRAN_CONNECTORS
MAX_CONNECTORS = P.MAX_CONNECTORS

# ---- ussr.h status codes -----------------------------------------------------------------------

OK = 0
WOKEN = 1
E_ARG = -10
E_SIZE = -11
E_NO_NEIGHBOUR = -12
E_CLOSED = -13
E_REFUSED = -14
E_VERSION = -15
E_BUSY = -16
E_TIMEOUT = -17
E_FAMILY = -18

FOREVER = 0xFFFFFFFF

EXIT_OK = 0  # the run ended (BYE, or the simulator closed the link)
EXIT_SETUP = 2  # no session: bad environment, unreachable simulator, refused
EXIT_PROTOCOL = 3  # the simulator sent a malformed frame
EXIT_EXCEPTION = 1  # the controller raised an exception nobody caught (Python's own status)

_F32 = struct.Struct("<f")


def f32(x: float) -> float:
    """x rounded to a C float (IEEE single): one C float operation is f32 of the exact double result."""
    try:
        return _F32.unpack(_F32.pack(x))[0]
    except OverflowError:  # beyond the float range: infinity, as the hardware conversion gives
        return math.copysign(math.inf, x)


# ---- errors ------------------------------------------------------------------------------------


def _note(text: str) -> None:
    sys.stderr.write(f"ussr: {text}\n")
    sys.stderr.flush()


def _exit(code: int, reason: str | None = None) -> "NoReturn":  # noqa: F821
    """ussr_transport_exit: flush what the turn queued, report reason, close and end the process."""
    s = S
    if not s.exiting:
        s.exiting = True
        if s.sock is not None:
            _flush()
    if reason:
        _note(reason)
    if s.sock is not None:
        try:
            s.sock.close()
        except OSError:
            pass
        s.sock = None
    sys.stdout.flush()
    os._exit(code)  # like C's exit: no exception unwinding through the controller


def _setup_error(what: str, detail: str | None = None) -> "NoReturn":  # noqa: F821
    _note(what + (": " + detail if detail else ""))
    os._exit(EXIT_SETUP)


def _link_lost(how: str, err: OSError | None = None) -> "NoReturn":  # noqa: F821
    S.wbuf.clear()
    _exit(EXIT_OK, how + (": " + os.strerror(err.errno) if err is not None and err.errno else ""))


def _fail(text: str) -> "NoReturn":  # noqa: F821
    _exit(EXIT_PROTOCOL, "protocol error: " + text)


#: the names of the opcodes the simulator sends (the protocol's table)
_OP_NAMES = {e["op"]: e["name"] for e in P.OPCODES if e["direction"] & P.TO_CONTROLLER}


def _fail_opcode(op: int, expected: str) -> "NoReturn":  # noqa: F821
    name = f" ({_OP_NAMES[op]})" if op in _OP_NAMES else ""
    _fail(f"unexpected opcode 0x{op:02x}{name} from the simulator, expected {expected}")


# ---- the session state (sdk.h UssrSession, plus the transport) ------------------------------------


class _Session:
    def __init__(self) -> None:
        self.open = False
        self.in_handler = False
        self.motion = False
        self.woken = False
        self.family = 0
        self.connectors = 0
        self.joints = 0
        self.reach_known = False
        self.reach = 0
        self.module_id = 0
        self.module_count = 0
        self.time = 0
        self.rng = 0
        self.handler = None
        self.name = ""
        self.args = ""
        self.sock: socket.socket | None = None
        self.exiting = False
        self.wbuf = bytearray()
        self.rbuf = b""
        self.rpos = 0
        self.family_state = None  # the family module's sensor state object (atron/mtran)


S = _Session()

#: the sensor parsers of the families, registered by atron.py and mtran.py: family -> (state, parse)
_families: dict = {}


# ---- transport (backends/socket/transport_socket.c) ------------------------------------------------


def _module_from_env() -> int:
    v = os.environ.get("USSR_MODULE")
    if not v:
        return ANY_MODULE
    ident = 0
    for i, ch in enumerate(v):
        if not ("0" <= ch <= "9") or i >= 6:
            ident = ANY_MODULE
            break
        ident = ident * 10 + ord(ch) - 48
    if ident >= ANY_MODULE:
        _note(f"USSR_MODULE='{v}' is not a module index (0..{ANY_MODULE - 1})")
        os._exit(EXIT_SETUP)
    return ident


def _token() -> bytes:
    v = os.environb.get(b"USSR_TOKEN", b"")
    if len(v) > MAX_TOKEN:
        _note(f"USSR_TOKEN has {len(v)} bytes (at most {MAX_TOKEN})")
        os._exit(EXIT_SETUP)
    return v


def _open_unix(spec: str, path: str) -> socket.socket:
    if not path:
        _setup_error("USSR_SOCKET has an empty socket path", spec)
    if len(path.encode()) >= 108:
        _setup_error("USSR_SOCKET path is too long for a Unix socket", path)
    try:
        sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    except OSError as e:
        _setup_error("cannot create a Unix socket", e.strerror)
    try:
        sock.connect(path)
    except OSError as e:
        _note(f"cannot connect to the simulator at USSR_SOCKET={spec}: {e.strerror}")
        os._exit(EXIT_SETUP)
    return sock


def _open_tcp(spec: str, hostport: str) -> socket.socket:
    colon = hostport.rfind(":")
    if colon < 0 or colon == len(hostport) - 1:
        _setup_error("USSR_SOCKET must be tcp:HOST:PORT", spec)
    host, port = hostport[:colon], hostport[colon + 1 :]
    if len(host) >= 2 and host[0] == "[" and host[-1] == "]":
        host = host[1:-1]
    if not host or len(host) >= 256:
        _setup_error("USSR_SOCKET has no usable host in tcp:HOST:PORT", spec)
    if not port.isdigit() or not port.isascii():
        _setup_error("USSR_SOCKET has a port that is not a number", spec)
    try:
        infos = socket.getaddrinfo(host, int(port), socket.AF_UNSPEC, socket.SOCK_STREAM)
    except socket.gaierror as e:
        _note(f"cannot resolve the host of USSR_SOCKET={spec}: {e.strerror}")
        os._exit(EXIT_SETUP)
    err = "no address"
    for family, kind, proto, _, addr in infos:
        try:
            sock = socket.socket(family, kind, proto)
        except OSError as e:
            err = e.strerror
            continue
        try:
            sock.connect(addr)
        except OSError as e:
            err = e.strerror
            sock.close()
            continue
        # a turn is one small burst each way: do not let Nagle hold it back
        sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        return sock
    _note(f"cannot connect to the simulator at USSR_SOCKET={spec}: {err}")
    os._exit(EXIT_SETUP)


def _open() -> int:
    spec = os.environ.get("USSR_SOCKET", "")
    module = _module_from_env()
    if S.sock is not None:
        S.sock.close()
    S.sock, S.wbuf, S.rbuf, S.rpos = None, bytearray(), b"", 0
    if not spec:
        _setup_error("USSR_SOCKET is not set (expected unix:/path, /path or tcp:HOST:PORT)")
    if spec.startswith("tcp:"):
        S.sock = _open_tcp(spec, spec[4:])
    else:
        S.sock = _open_unix(spec, spec[5:] if spec.startswith("unix:") else spec)
    return module


def _flush() -> None:
    s = S
    if not s.wbuf:
        return
    try:
        s.sock.sendall(s.wbuf)
    except (BrokenPipeError, ConnectionResetError):
        if not s.exiting:
            _link_lost("the simulator closed the connection")
    except OSError as e:
        if not s.exiting:
            _link_lost("writing to the simulator failed", e)
    s.wbuf.clear()


def _read(n: int) -> bytes:
    s = S
    if s.wbuf:  # whatever we owe the simulator goes first, or both sides would wait
        _flush()
    out = b""
    while n:
        if s.rpos == len(s.rbuf):
            try:
                got = s.sock.recv(4096)
            except ConnectionResetError:
                got = b""
            except OSError as e:
                _link_lost("reading from the simulator failed", e)
            if not got:
                _link_lost("the simulator closed the connection")
            s.rbuf, s.rpos = got, 0
        k = min(len(s.rbuf) - s.rpos, n)
        out += s.rbuf[s.rpos : s.rpos + k]
        s.rpos += k
        n -= k
    return out


# ---- frames ------------------------------------------------------------------------------------


def _check_length(status: int, op: int, n: int) -> None:
    """A decoder's status: anything but OK means the payload of n bytes does not match the fields."""
    if status != P.OK:
        _fail(f"{_OP_NAMES.get(op, '')} frame with a payload of {n} bytes does not match its fields")


def _read_frame() -> tuple:
    """One frame: its opcode and payload; BYE ends the program here."""
    head = _read(2)
    length = head[0] | head[1] << 8
    if length == 0 or length > MAX_FRAME:
        _fail(f"frame length {length} from the simulator is not in 1..{MAX_FRAME}")
    frame = _read(length)
    if frame[0] == OP_BYE:
        if P.decode_bye(frame[1:])[0] != P.OK:
            _fail("BYE frame with a payload")
        _exit(EXIT_OK)
    return frame[0], frame[1:]


def _read_packet() -> tuple:
    op, payload = _read_frame()
    if op != OP_PACKET:
        _fail_opcode(op, "PACKET")
    st, m = P.decode_packet(payload, partial=True)
    if st == P.E_LIMIT:
        _fail(f"PACKET of {m['size']} bytes is above USSR_MAX_PACKET")
    _check_length(st, op, len(payload))
    return m["channel"], m["data"]


def _take_sensors(block: bytes) -> None:
    """The sensor block of a tick, decoded by the family's module; its connector part tells which IR
    channels have a receiver."""
    s = S
    base = P.sensor_bytes(s.family)
    if not base:  # a family this SDK does not know has nothing to decode
        return
    st, k = P.decode_connector_sensors(block, s.family, s.connectors)
    if st != P.OK:
        _fail(
            f"TICK sensor block of {len(block)} bytes, expected {base} or {base + s.connectors} for an "
            f"{P.family_name(s.family)}"
        )
    # a connected partner counts as a receiver even if the simulator calls it not nearby
    s.reach = k["nearby"] | k["connected"]
    s.reach_known = True
    fam = _families.get(s.family)
    if fam is not None:
        fam[1](block)


def _await_tick() -> None:
    op, payload = _read_frame()
    if op != OP_TICK:
        _fail_opcode(op, "TICK")
    st, m = P.decode_tick(payload)
    _check_length(st, op, len(payload))
    S.time = m["time"]
    _take_sensors(m["sensors"])
    S.motion = False
    # read the tick's packets, then hand them to the handler in order, whose commands join the turn (all
    # read first, so an exception the controller catches leaves no frame of this tick behind)
    inbound = [_read_packet() for _ in range(m["packets"])]
    for channel, data in inbound:
        if S.handler is not None:
            S.in_handler = True
            try:
                S.handler(channel, data)
            finally:
                S.in_handler = False


def out(encode, *fields) -> int:
    """Queue the command frame encode(*fields) (a codec encoder) for this turn (ussr_out_end): OK, or
    E_SIZE (it does not encode) / E_CLOSED."""
    if not S.open:
        return E_CLOSED
    try:
        S.wbuf += encode(*fields)
    except ValueError:
        return E_SIZE
    return OK


def out_motion(encode, *fields) -> int:
    st = out(encode, *fields)
    if st == OK:
        S.motion = True
    return st


# ---- session -------------------------------------------------------------------------------------


def _fail_long(what: str, n: int) -> "NoReturn":  # noqa: F821
    _fail(f"WELCOME {what} of {n} bytes is too long")


def _welcome(m: dict, status: int, n: int) -> None:
    """The session facts, once the version is known to match."""
    s = S
    if status == P.E_LIMIT:
        if m["name_size"] > MAX_NAME:
            _fail_long("name", m["name_size"])
        if m["args_size"] > MAX_ARGS:
            _fail_long("argument string", m["args_size"])
        # the strings fit, so the connectors are more than the family has
        _fail(f"WELCOME gives an {P.family_name(m['family'])} {m['connectors']} connectors")
    _check_length(status, OP_WELCOME, n)
    s.module_id = m["module"]
    s.module_count = m["module_count"]
    s.time = m["time"]
    s.family = m["family"]
    s.connectors = m["connectors"]
    s.joints = m["joints"]
    s.name = m["name"].decode("utf-8", "replace")
    s.args = m["args"].decode("utf-8", "replace")
    random_seed(m["seed"])


def init() -> int:
    """Open the link, say HELLO, wait for WELCOME and the first tick: OK, E_REFUSED or E_VERSION."""
    s = S
    if s.open:
        return OK
    s.family, s.reach_known = 0, False
    for state, _ in _families.values():
        state.reset()
    want = _open()
    token = _token()
    s.wbuf += P.encode_hello(want, token)
    _flush()
    op, payload = _read_frame()
    if op == OP_REFUSE:
        st, m = P.decode_refuse(payload)
        _check_length(st, OP_REFUSE, len(payload))
        _note("the simulator refused the session: " + m["text"].decode("utf-8", "replace"))
        return E_REFUSED
    if op != OP_WELCOME:
        _fail_opcode(op, "WELCOME or REFUSE")
    st, m = P.decode_welcome(payload, partial=True)
    if st == P.E_OTHER_VERSION:
        _note(f"the simulator speaks protocol version {m['version']}, this controller {PROTOCOL_VERSION}")
        s.wbuf += P.encode_bye()
        _flush()
        return E_VERSION
    _welcome(m, st, len(payload))
    s.open = True
    _await_tick()
    return OK


def bye() -> "NoReturn":  # noqa: F821
    """Leave the simulation now (BYE; the module goes limp); does not return."""
    if S.open:
        S.wbuf += P.encode_bye()
        S.open = False
    _exit(EXIT_OK)


# ---- turns and time ------------------------------------------------------------------------------


def time_add(t0: int, dt: int) -> int:
    return FOREVER if t0 > FOREVER - dt else t0 + dt


def turn_check() -> int:
    if not S.open:
        _exit(EXIT_SETUP, "a controller waited without a session (did init fail?)")
    return E_BUSY if S.in_handler else OK


def wake_flags() -> int:
    return SLEEP_WAKE_ON_PACKET if S.handler is not None else 0


def turn_end(wake: int, flags: int) -> None:
    S.wbuf += P.encode_sleep(wake, flags)
    _flush()
    _await_tick()


def _u32(v: int, what: str) -> int:
    v = int(v)
    if not 0 <= v <= FOREVER:
        raise ValueError(f"{what} must be 0..{FOREVER} ms, got {v}")
    return v


def delay_until(t: int) -> int:
    """End the turn and sleep until time t [ms] (<= now: the next step), running the message handler
    meanwhile: OK, WOKEN or E_BUSY."""
    t = _u32(t, "the wake time")
    st = turn_check()
    if st != OK:
        return st
    S.woken = False
    while True:
        turn_end(t, wake_flags())
        if not (S.time < t and not S.woken):
            break
    return take_woken()


def delay(ms: int) -> int:
    """End the turn and sleep ms [ms], running the message handler meanwhile: OK, WOKEN or E_BUSY."""
    ms = _u32(ms, "the delay")
    st = turn_check()
    return st if st != OK else delay_until(time_add(S.time, ms))


def yield_() -> int:
    """End the turn and wake at the next physics step: OK or E_BUSY inside the handler."""
    st = turn_check()
    if st == OK:
        turn_end(S.time, wake_flags())
    return st


def wake() -> None:
    """From the message handler: end the running wait after this tick (it returns WOKEN)."""
    S.woken = True


def take_woken() -> int:
    st = WOKEN if S.woken else OK
    S.woken = False
    return st


def time_ms() -> int:
    """The simulated time of the last tick [ms]."""
    return S.time


# ---- module facts --------------------------------------------------------------------------------


def module_id() -> int:
    return S.module_id


def module_count() -> int:
    return S.module_count


def module_name() -> str:
    return S.name


def family() -> int:
    return S.family


def connector_count() -> int:
    return S.connectors


def joint_count() -> int:
    return S.joints


# ---- messages and logging ------------------------------------------------------------------------


def send(channel: int, data) -> int:
    """Send bytes (1..MAX_PACKET) on an IR channel (a connector) or CHANNEL_RADIO: OK, E_ARG, E_SIZE,
    E_NO_NEIGHBOUR or E_CLOSED."""
    s = S
    if not s.open:
        return E_CLOSED
    if not isinstance(channel, int) or not (channel == CHANNEL_RADIO or 0 <= channel < s.connectors):
        return E_ARG
    if data is None:
        return E_ARG
    data = bytes(data)
    if not 0 < len(data) <= MAX_PACKET:
        return E_SIZE
    if channel != CHANNEL_RADIO and s.reach_known and channel < 8 and not (s.reach >> channel) & 1:
        return E_NO_NEIGHBOUR
    return out(P.encode_send, channel, data)


def set_message_handler(handler) -> None:
    """handler(channel, data: bytes) is called for each inbound packet while the controller waits
    (None: drop them); set it before init to also get the first tick's packets."""
    S.handler = handler


def log(text) -> int:
    """One line of text to the simulator's log (cut at MAX_LOG bytes): OK or E_CLOSED."""
    if text is None:
        text = b""
    b = bytes(text) if isinstance(text, (bytes, bytearray)) else str(text).encode("utf-8", "replace")
    b = b[:MAX_LOG]
    if not S.open:
        return E_CLOSED
    return out(P.encode_log, b)


def log_int(label: str, value: int) -> int:
    """label immediately followed by value in decimal, cut at 71 characters (ussr_log_int)."""
    return log((label.encode("utf-8", "replace") + str(int(value)).encode())[:71])


# ---- random numbers (random.c) -------------------------------------------------------------------

_RNG_FALLBACK = 0x6D2B79F5
_M = 0xFFFFFFFF


def _mix(x: int) -> int:
    x ^= x >> 16
    x = (x * 0x7FEB352D) & _M
    x ^= x >> 15
    x = (x * 0x846CA68B) & _M
    x ^= x >> 16
    return x


def random_seed(seed: int) -> None:
    r = _mix((seed + 0x9E3779B9) & _M)
    S.rng = r if r else _RNG_FALLBACK


def random_u32() -> int:
    """The next 32 random bits (the C SDK's generator and seed: the same numbers)."""
    x = S.rng or _RNG_FALLBACK
    x ^= (x << 13) & _M
    x ^= x >> 17
    x ^= (x << 5) & _M
    S.rng = x
    r = (x * 0x9E3779BB) & _M
    return r ^ (r >> 16)


def random_float() -> float:
    """A random float in [0, 1) (a C float: 24 random bits)."""
    return (random_u32() >> 8) * (1.0 / 16777216.0)


def random_below(n: int) -> int:
    """A random integer in [0, n) for n < 2^32, unbiased; 0 if n is 0."""
    n = int(n)
    if not 0 <= n <= _M:
        raise ValueError(f"random_below needs 0 <= n < 2^32, got {n}")
    if not n:
        return 0
    threshold = ((1 << 32) - n) % n
    while True:
        r = random_u32()
        if r >= threshold:
            return r % n


# ---- uncaught exceptions ---------------------------------------------------------------------------


def _excepthook(kind, value, tb) -> None:
    """An exception nobody caught: the traceback to stderr, its last line to the simulator's log (so
    the run's events name it), then BYE and exit status 1; the module goes limp."""
    traceback.print_exception(kind, value, tb)
    sys.stderr.flush()
    s = S
    if s.open and s.sock is not None and not s.in_handler:
        text = "".join(traceback.format_exception_only(kind, value)).strip().splitlines()[-1]
        b = ("uncaught " + text).encode("utf-8", "replace")[:MAX_LOG]
        # in a turn: drop its commands (a crashed C controller's are lost too), log the exception and end
        # the turn, so the log is applied; then leave at the next tick
        s.wbuf.clear()
        s.wbuf += P.encode_log(b)
        s.wbuf += P.encode_sleep(s.time, 0)
        _flush()
        op, payload = _read_frame()  # the next tick (its packets are not handled any more)
        if op == OP_TICK:
            for _ in range(P.decode_tick(payload, partial=True)[1]["packets"]):
                _read_frame()
        s.wbuf += P.encode_bye()
    _exit(EXIT_EXCEPTION)


sys.excepthook = _excepthook
