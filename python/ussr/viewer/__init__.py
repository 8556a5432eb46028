# SPDX-License-Identifier: MIT
"""Replaying recordings: the self-contained HTML viewer (``ussr view``) and pictures and videos made
from it in headless Chromium (``ussr render``). See docs/recording.md."""

from .browser import Browser, find_chromium
from .page import ViewerError, build_page, write_page
from .render import Renderer, render_mp4, render_png

__all__ = [
    "Browser",
    "Renderer",
    "ViewerError",
    "build_page",
    "find_chromium",
    "render_mp4",
    "render_png",
    "write_page",
]
