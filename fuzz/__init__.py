# SPDX-License-Identifier: MIT
"""Coverage-guided fuzzing of ussr's file readers with atheris (docs/reliability.md, "Fuzzing")."""
