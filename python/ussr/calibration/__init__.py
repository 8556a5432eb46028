# SPDX-License-Identifier: MIT
"""Calibration: hardware targets (calibration/targets/*.toml), the scenarios that measure them in the
simulator, the report of ``ussr calibrate``, and the fitting of the open parameters (docs/calibration.md)."""

from .scenarios import SCENARIOS, Measurement  # noqa: F401
from .targets import Target, load_targets, targets_dir  # noqa: F401
