# SPDX-License-Identifier: MIT
# `pre-commit install` once; the hooks are the checks of scripts/lint.sh (CI runs them too), with the
# tools of the project's venv (pinned in pyproject.toml's `lint` extra), so they need no network.
repos:
  - repo: local
    hooks:
      - id: ruff-check
        name: ruff check
        entry: .venv/bin/ruff check --force-exclude
        language: system
        types_or: [python, pyi]
      - id: ruff-format
        name: ruff format
        entry: .venv/bin/ruff format --force-exclude --check
        language: system
        types_or: [python, pyi]
      - id: clang-format
        name: clang-format
        entry: .venv/bin/clang-format --dry-run -Werror
        language: system
        types_or: [c, c++]
        exclude: ^tests/data/
