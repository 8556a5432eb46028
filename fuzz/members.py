# SPDX-License-Identifier: MIT
"""The recording harness's second input form: an archive's members, split at SEPARATOR."""

from __future__ import annotations

import io
import zipfile

SEPARATOR = b"\n@@ussr-member@@\n"
MEMBERS = (
    "header.json",
    "events.json",
    "time.npy",
    "message_time.npy",
    "part_pos.npy",
    "part_quat.npy",
    "joint_angle.npy",
    "messages.npy",
)


def members_archive(data: bytes) -> bytes:
    """A stored (uncompressed) ZIP whose members, in MEMBERS order, are `data` split at SEPARATOR:
    the archive's CRCs are right, so mutations reach the JSON and .npy readers instead of stopping
    at a CRC check."""
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_STORED) as z:
        for name, part in zip(MEMBERS, data.split(SEPARATOR)):
            z.writestr(name, part)
    return buf.getvalue()
