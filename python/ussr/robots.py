# SPDX-License-Identifier: MIT
"""Bundled robot descriptions, generated robots (the millipede), and lookup of description files by name."""

from __future__ import annotations

import os
from pathlib import Path

from . import _core
from .errors import description_error
from .generators import millipede, millipede_xml  # noqa: F401  (ussr.robots.millipede)

ROBOT_DIR = Path(__file__).resolve().parent / "robots"

#: Robots built by a generator instead of a file: name -> (function, its parameters).
GENERATED = {"millipede": (millipede, ("legs",))}


def bundled_robots() -> dict[str, Path]:
    """Names (file stem) and paths of the descriptions shipped with ussr."""
    return {p.stem: p for p in sorted(ROBOT_DIR.glob("*.xml"))}


def find_description(name: str | os.PathLike) -> Path:
    """Resolve a description: an existing file first, else a bundled robot by file name or stem."""
    path = Path(name)
    if path.is_file():
        return path
    if path.is_dir():
        raise description_error(str(path), 0, "is a directory, not a description file")
    if path.exists():  # a device, FIFO or socket: reading it would not end, or block
        raise description_error(str(path), 0, "not a regular file (a device, FIFO or socket)")
    bundled = bundled_robots()
    stem = path.name[:-4] if path.name.endswith(".xml") else path.name
    if path.parent == Path(".") and stem in bundled:
        return bundled[stem]
    known = ", ".join(bundled) or "none"
    raise description_error(str(path), 0, f"no such file, and no bundled robot of that name (bundled: {known})")


def generate(name: str | os.PathLike, **params) -> _core.Model | None:
    """The Model of a generated robot (``millipede``, parameter ``legs``), or None if `name` is an existing
    file or not a generated robot. Parameters left as None take their defaults; a parameter for a name
    that is not a generated robot is a ValueError."""
    given = {k: v for k, v in params.items() if v is not None}
    key = str(name)[:-4] if str(name).endswith(".xml") else str(name)
    if Path(name).is_file() or key not in GENERATED:
        if given:
            raise ValueError(
                f"{name}: {', '.join(sorted(given))} applies only to the generated robots ({', '.join(GENERATED)})"
            )
        return None
    fn, allowed = GENERATED[key]
    unknown = sorted(set(given) - set(allowed))
    if unknown:
        raise ValueError(f"{key}: unknown parameter {', '.join(unknown)} (allowed: {', '.join(allowed)})")
    return fn(**given)


def load(name: str | os.PathLike, **params) -> _core.Model:
    """Load a description file, a bundled robot, or a generated robot (``load("millipede", legs=20)``)."""
    model = generate(name, **params)
    return model if model is not None else _core.load_description(str(find_description(name)))
