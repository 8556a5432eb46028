# SPDX-License-Identifier: MIT
"""The exception hierarchy: ``Error`` and its subclasses, raised by the core and by Python code."""

from ._core import ControllerError, DescriptionError, Error, PhysicsError

__all__ = ["Error", "ControllerError", "DescriptionError", "PhysicsError", "description_error"]


def description_error(file: str, line: int, reason: str) -> DescriptionError:
    """Make a DescriptionError carrying file, line and reason, formatted like the core's."""
    where = f"{file}:{line}" if line > 0 else str(file)
    exc = DescriptionError(f"{where}: {reason}")
    exc.file, exc.line, exc.reason = str(file), line, reason
    return exc
