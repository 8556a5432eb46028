# SPDX-License-Identifier: MIT
"""Calibration targets: the TOML files in calibration/targets/, one [[target]] per measurable behaviour."""

from __future__ import annotations

import math
import re
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import List, Optional

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

from ..errors import description_error

#: How firm a target's source is (hardware.md section 5): FIRM = hardware paper, checked; FIRM* =
#: hardware paper, widely quoted, not re-read; REF = the reference simulator USSR; EST = derived;
#: PAPER = the locomotion paper (S4).
FIRMNESS = ("FIRM", "FIRM*", "REF", "EST", "PAPER")
MODULES = ("atron", "mtran")
_KEYS = {
    "id",
    "behaviour",
    "scenario",
    "unit",
    "source",
    "firmness",
    "value",
    "tolerance",
    "min",
    "max",
    "expect",
    "test",
    "slow",
    "parameters",
    "note",
    "known_failure",
}


@dataclass
class Target:
    """One measurable behaviour: what is expected, how sure we are, and the scenario that measures it."""

    id: str
    module: str
    behaviour: str
    scenario: str
    unit: str
    source: str
    firmness: str
    value: Optional[float] = None  # expected value, with tolerance (two-sided)
    tolerance: Optional[float] = None
    min: Optional[float] = None  # bounds (either or both)
    max: Optional[float] = None
    expect: Optional[bool] = None  # a yes/no behaviour; the scenario measures 1 (yes) or 0 (no)
    test: bool = True  # a pytest test (false: reported only, e.g. the paper's figures)
    slow: bool = False  # too slow for CI's quick run
    parameters: tuple = ()  # the parameter keys it depends on (for calibration/fit.py)
    note: str = ""
    known_failure: str = ""  # a target the model is known not to meet yet, and why (pytest: xfail)

    @property
    def expected(self) -> str:
        """The expectation as text, e.g. '6 +- 0.5 s', '<= 2 deg', 'yes'."""
        u = f" {self.unit}" if self.unit and self.unit != "-" else ""
        if self.expect is not None:
            return "yes" if self.expect else "no"
        if self.value is not None:
            return f"{self.value:g} +- {self.tolerance:g}{u}"
        if self.min is not None and self.max is not None:
            return f"{self.min:g} to {self.max:g}{u}"
        return f">= {self.min:g}{u}" if self.min is not None else f"<= {self.max:g}{u}"

    def passes(self, measured: float) -> bool:
        """True if a measured value meets the target."""
        if not math.isfinite(measured):
            return False
        if self.expect is not None:
            return (measured >= 0.5) == self.expect
        if self.value is not None:
            return abs(measured - self.value) <= self.tolerance + 1e-12
        return (self.min is None or measured >= self.min - 1e-12) and (self.max is None or measured <= self.max + 1e-12)

    def residual(self, measured: float) -> float:
        """How far a measured value is outside the target, in the target's unit (0 inside)."""
        if not math.isfinite(measured):
            return math.inf
        if self.expect is not None:
            return 0.0 if self.passes(measured) else 1.0
        if self.value is not None:
            return max(0.0, abs(measured - self.value) - self.tolerance)
        lo = self.min if self.min is not None else -math.inf
        hi = self.max if self.max is not None else math.inf
        return max(0.0, lo - measured, measured - hi)


def targets_dir() -> Path:
    """The target files: installed with the package, else the repository's calibration/targets."""
    here = Path(__file__).resolve().parent
    for d in (here / "targets", here.parents[2] / "calibration" / "targets"):
        if d.is_dir():
            return d
    raise FileNotFoundError("calibration targets not found (calibration/targets/*.toml)")


def _line_of(text: str, ident: str) -> int:
    for i, line in enumerate(text.splitlines(), 1):
        if line.replace(" ", "").startswith(f'id="{ident}"'):
            return i
    return 0


def load_targets(module: Optional[str] = None, directory: Optional[Path] = None) -> List[Target]:
    """The targets of one module family (atron, mtran) or of both, checked field by field; a bad
    file raises DescriptionError naming the file and line."""
    if module is not None and module not in MODULES:
        raise ValueError(f"unknown module family '{module}' (known: {', '.join(MODULES)})")
    from .scenarios import SCENARIOS

    directory = Path(directory) if directory is not None else targets_dir()
    out: List[Target] = []
    for fam in MODULES if module is None else (module,):
        path = directory / f"{fam}.toml"
        text = path.read_text()
        try:
            doc = tomllib.loads(text)
        except tomllib.TOMLDecodeError as e:
            found = re.search(r"at line (\d+)", str(e))  # tomllib reports the line only in its message
            raise description_error(str(path), int(found.group(1)) if found else 0, f"TOML: {e}") from None
        unknown = set(doc) - {"target"}
        if unknown:
            raise description_error(str(path), 0, f"unknown section(s) {', '.join(sorted(unknown))} (only [[target]])")
        seen = set()
        for k, t in enumerate(doc.get("target", [])):
            ident = t.get("id", f"#{k + 1}")
            line = _line_of(text, ident)

            def bad(what: str, path=path, line=line, ident=ident) -> None:
                raise description_error(str(path), line, f"target '{ident}': {what}")

            extra = set(t) - _KEYS
            if extra:
                bad(f"unknown field(s) {', '.join(sorted(extra))} (known: {', '.join(sorted(_KEYS))})")
            for req in ("id", "behaviour", "scenario", "unit", "source", "firmness"):
                if not isinstance(t.get(req), str) or not t[req]:
                    bad(f'needs {req} = "..."')
            if ident in seen:
                bad("duplicate id")
            seen.add(ident)
            if t["firmness"] not in FIRMNESS:
                bad(f"firmness must be one of {', '.join(FIRMNESS)}, got '{t['firmness']}'")
            if t["scenario"] not in SCENARIOS:
                bad(f"unknown scenario '{t['scenario']}' (known: {', '.join(sorted(SCENARIOS))})")
            kinds = [("value" in t), ("min" in t or "max" in t), ("expect" in t)]
            if sum(kinds) != 1:
                bad("give exactly one of value (with tolerance), min and/or max, or expect")
            if "value" in t and not isinstance(t.get("tolerance"), (int, float)):
                bad("value needs a numeric tolerance")
            for num in ("value", "tolerance", "min", "max"):
                if num in t and (isinstance(t[num], bool) or not isinstance(t[num], (int, float))):
                    bad(f"{num} must be a number")
            if "tolerance" in t and t["tolerance"] < 0:
                bad("tolerance must be non-negative")
            if "expect" in t and not isinstance(t["expect"], bool):
                bad("expect must be true or false")
            out.append(
                Target(
                    id=ident,
                    module=fam,
                    behaviour=t["behaviour"],
                    scenario=t["scenario"],
                    unit=t["unit"],
                    source=t["source"],
                    firmness=t["firmness"],
                    value=t.get("value"),
                    tolerance=t.get("tolerance"),
                    min=t.get("min"),
                    max=t.get("max"),
                    expect=t.get("expect"),
                    test=bool(t.get("test", True)),
                    slow=bool(t.get("slow", False)),
                    parameters=tuple(t.get("parameters", ())),
                    note=t.get("note", ""),
                    known_failure=t.get("known_failure", ""),
                )
            )
    return out
