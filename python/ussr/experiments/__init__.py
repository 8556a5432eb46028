# SPDX-License-Identifier: MIT
"""Experiments of Christensen, Schultz and Stoy (2013), run as trials of the ``learner`` controller.

``ussr experiment NAME [--trials N] [--minutes M] [--seed S] [--workers K] [--out DIR] [--quick]``
runs one; each writes its trials (Parquet), figures (PNG) and a Markdown report that puts our
numbers beside the paper's. See docs/REPRODUCTION.md.
"""

from __future__ import annotations

from . import (gait_table, module_loss, morphology, mtran_gait_table, physical, quadruped, reconfiguration,
               scalability, two_wheeler)
from .runner import run_trials
from ..learning.trial import ACTION_NAMES, RewardSupervisor, TrialSpec, run_trial

EXPERIMENTS = {m.NAME: m for m in (two_wheeler, quadruped, morphology, physical, gait_table, mtran_gait_table,
                                          reconfiguration, module_loss, scalability)}

__all__ = ["ACTION_NAMES", "EXPERIMENTS", "RewardSupervisor", "TrialSpec", "run_trial", "run_trials"]
