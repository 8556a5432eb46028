# SPDX-License-Identifier: MIT
"""Module controllers in Python: the C SDK's calls over the same wire protocol.

A controller is a script run as its own process, one per module (``controller="my_ctrl.py key=value"``)::

    from ussr.controller import init, delay, arg_float, atron, OK
    if init() != OK:
        raise SystemExit(2)
    atron.rotate_continuous(arg_float("speed", 1.0))
    while True:
        delay(1000)

It is lockstep and deterministic like a C controller: the same calls put the same bytes on the wire, and the
random numbers and argument parsing are the C SDK's. Calls return the C status codes (``OK``, ``WOKEN``,
``E_ARG``, ...). Its frames are encoded and decoded by the protocol's one codec (``ussr._core.protocol``);
nothing else of ussr is used.
"""

from . import atron, mtran  # noqa: F401  (registers the family sensor parsers)
from .arguments import arg_float, arg_floats, arg_has, arg_int, arg_is, arg_str, args
from .session import (
    CHANNEL_RADIO,
    E_ARG,
    E_BUSY,
    E_CLOSED,
    E_FAMILY,
    E_NO_NEIGHBOUR,
    E_REFUSED,
    E_SIZE,
    E_TIMEOUT,
    E_VERSION,
    FAMILY_ATRON,
    FAMILY_MTRAN,
    FOREVER,
    MAX_LOG,
    MAX_PACKET,
    OK,
    WOKEN,
    bye,
    connector_count,
    delay,
    delay_until,
    family,
    init,
    joint_count,
    log,
    log_int,
    module_count,
    module_id,
    module_name,
    random_below,
    random_float,
    random_u32,
    send,
    set_message_handler,
    time_ms,
    wake,
)
from .session import yield_

#: ``yield`` is a Python keyword: ``ussr.controller.yield_()`` (or ``getattr(ussr.controller, "yield")``)
globals()["yield"] = yield_

__all__ = [
    "CHANNEL_RADIO",
    "E_ARG",
    "E_BUSY",
    "E_CLOSED",
    "E_FAMILY",
    "E_NO_NEIGHBOUR",
    "E_REFUSED",
    "E_SIZE",
    "E_TIMEOUT",
    "E_VERSION",
    "FAMILY_ATRON",
    "FAMILY_MTRAN",
    "FOREVER",
    "MAX_LOG",
    "MAX_PACKET",
    "OK",
    "WOKEN",
    "arg_float",
    "arg_floats",
    "arg_has",
    "arg_int",
    "arg_is",
    "arg_str",
    "args",
    "atron",
    "bye",
    "connector_count",
    "delay",
    "delay_until",
    "family",
    "init",
    "joint_count",
    "log",
    "log_int",
    "module_count",
    "module_id",
    "module_name",
    "mtran",
    "random_below",
    "random_float",
    "random_u32",
    "send",
    "set_message_handler",
    "time_ms",
    "wake",
    "yield_",
]
