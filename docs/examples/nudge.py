# SPDX-License-Identifier: MIT
"""nudge: one module asks its neighbour over IR to turn, the neighbour turns and answers.
The Python twin of nudge.c. Arguments: leader=1 on the module that asks. The leader sends b"N" and
a count on every connector with a neighbour every 2 s. A follower's message handler notes the
request and calls wake(), so the main loop, asleep in delay(), returns at once (WOKEN), turns the
joint a quarter turn and answers b"A" on the channel the request came in on."""

import sys

from ussr.controller import (
    FOREVER,
    OK,
    WOKEN,
    arg_is,
    atron,
    connector_count,
    delay,
    init,
    log_int,
    send,
    set_message_handler,
    wake,
)

request = None  # (channel, count) of the last request


def on_message(channel: int, data: bytes) -> None:
    """Runs inside delay() / atron.wait_idle(), like an interrupt: note the packet, wake the loop."""
    global request
    if len(data) == 2 and data[0] == ord("N"):
        request = (channel, data[1])
        wake()
    elif len(data) == 2 and data[0] == ord("A"):
        log_int("leader: answered on connector ", channel)


set_message_handler(on_message)  # before init: also gets the first tick's packets
if init() != OK:
    sys.exit(2)
if arg_is("leader", "1"):
    n = 0
    while True:
        n = (n + 1) & 0xFF
        for c in range(connector_count()):
            send(c, bytes((ord("N"), n)))  # no neighbour: refused (E_NO_NEIGHBOUR)
        delay(2000)
while True:
    if delay(FOREVER) != WOKEN or request is None:
        continue  # sleep until the handler wakes us
    channel, count = request
    request = None
    log_int("follower: nudged, request ", count)
    atron.rotate_degrees(90)
    atron.wait_idle(FOREVER)
    send(channel, bytes((ord("A"), count)))
    log_int("follower: turned to ", atron.angle_deg())
