# SPDX-License-Identifier: MIT
"""Bundled robot descriptions and lookup of description files by name."""

from __future__ import annotations

import os
from pathlib import Path

from . import _core
from .errors import description_error

ROBOT_DIR = Path(__file__).resolve().parent / "robots"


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
    bundled = bundled_robots()
    stem = path.name[:-4] if path.name.endswith(".xml") else path.name
    if path.parent == Path(".") and stem in bundled:
        return bundled[stem]
    known = ", ".join(bundled) or "none"
    raise description_error(str(path), 0, f"no such file, and no bundled robot of that name (bundled: {known})")


def load(name: str | os.PathLike) -> _core.Model:
    """Load a description file or a bundled robot into a Model."""
    return _core.load_description(str(find_description(name)))
