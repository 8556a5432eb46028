# SPDX-License-Identifier: MIT
"""Experiments of Christensen, Schultz and Stoy (2013), run as trials of the ``learner`` controller.

``ussr experiment NAME [--trials N] [--minutes M] [--seed S] [--workers K] [--out DIR] [--quick]``
runs one; each writes its trials (Parquet), figures (PNG) and a Markdown report that puts our
numbers beside the paper's. See docs/REPRODUCTION.md.
"""

from __future__ import annotations

import importlib
import pkgutil

from .runner import run_trials
from ..learning.trial import ACTION_NAMES, RewardSupervisor, TrialSpec, run_trial

# every module of this package with a NAME and specs() is an experiment: adding one is adding its file
EXPERIMENTS = {}
for _info in sorted(pkgutil.iter_modules(__path__), key=lambda i: i.name):
    if _info.name not in ("runner", "reproduce"):
        _module = importlib.import_module(f".{_info.name}", __name__)
        if hasattr(_module, "NAME") and hasattr(_module, "specs"):
            EXPERIMENTS[_module.NAME] = _module

__all__ = ["ACTION_NAMES", "EXPERIMENTS", "RewardSupervisor", "TrialSpec", "run_trial", "run_trials"]
