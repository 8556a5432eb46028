# SPDX-License-Identifier: MIT
"""The learner controller's log lines (cpp/controllers/bundled/learner.c), parsed in this one place.

One line per iteration (per table row in gait-table mode; M-TRAN adds the actuator):
``it=K R=reward [row=r [joint=j]] a=action q=Q0,Q1,...``: the iteration, the reward it received,
the action now chosen and the Q values. Other lines (``learner: ...``) are the learner's reports.
"""

from __future__ import annotations

import re
from typing import NamedTuple, Optional

_LINE = re.compile(
    r"it=(?P<it>\d+) R=(?P<reward>\S+)(?: row=(?P<row>\d+))?(?: joint=(?P<joint>\d+))? "
    r"a=(?P<action>\d+) q=(?P<q>\S+)"
)

#: Names of the learner's actions in action mode (Sect. 5.2 of the paper).
ACTION_NAMES = ("HomeStop", "RightRotate", "LeftRotate")
#: The prefix of the learner's reports ("learner: reconfigured", "learner: fault", ...).
REPORT = "learner: "


class LogLine(NamedTuple):
    iteration: int
    reward: float
    row: int  # gait-table row (0 in action mode)
    joint: int  # M-TRAN actuator (0 for ATRON)
    action: int
    q: list


def parse(text: str) -> Optional[LogLine]:
    """The iteration line in `text`, or None if it is not one."""
    m = _LINE.match(text)
    if not m:
        return None
    return LogLine(
        int(m["it"]),
        float(m["reward"]),
        int(m["row"] or 0),
        int(m["joint"] or 0),
        int(m["action"]),
        [float(x) for x in m["q"].split(",")],
    )
