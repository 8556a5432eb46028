# SPDX-License-Identifier: MIT
"""The Python side of the ``learner`` controller (cpp/controllers/bundled/learner.c): its log format
(``log``), one learning trial, a robot of learners with its reward supervisor and its per-iteration
table (``trial``), and the analysis of trial tables (``report``). Below both the paper's experiments
(``ussr.experiments``) and the sweeps (``ussr.sweeps``), which run trials; it imports neither.
"""
