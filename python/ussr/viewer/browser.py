# SPDX-License-Identifier: MIT
"""Headless Chromium driven over the Chrome DevTools Protocol on a pipe (--remote-debugging-pipe):
no X server, no network port, no third-party client. WebGL runs on SwiftShader (software)."""

from __future__ import annotations

import base64
import fcntl
import json
import os
import select
import shutil
import subprocess
import tempfile
import time
from pathlib import Path
from typing import Any, Optional

from .page import ViewerError

#: Chromium executables tried in turn; USSR_CHROMIUM overrides them.
CHROMIUM_NAMES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")


def find_chromium() -> str:
    """Path of the Chromium executable, or a ViewerError saying how to install it."""
    env = os.environ.get("USSR_CHROMIUM")
    if env:
        path = shutil.which(env)
        if path is None:
            raise ViewerError(f"USSR_CHROMIUM={env}: no such executable")
        return path
    for name in CHROMIUM_NAMES:
        path = shutil.which(name)
        if path is not None:
            return path
    raise ViewerError("chromium not found: install it with 'apt-get install chromium' (or set USSR_CHROMIUM)")


class Browser:
    """One headless Chromium with one page. Use as a context manager.

    Console errors and uncaught exceptions of the page are collected in `errors`.
    Every call waits at most `timeout` wall seconds.
    """

    def __init__(self, width: int = 960, height: int = 640, timeout: float = 60.0):
        if width < 16 or height < 16:
            raise ViewerError(f"image size must be at least 16 x 16 pixels, got {width} x {height}")
        self.width, self.height, self.timeout = int(width), int(height), float(timeout)
        self.errors: list[str] = []
        self._next_id = 0
        self._buf = b""
        self._events: list[dict] = []
        exe = find_chromium()
        self._profile = tempfile.mkdtemp(prefix="ussr-chromium-")
        self._log = open(os.path.join(self._profile, "stderr.log"), "w+b")
        # the page pipe: we write commands to the browser's fd 3 and read replies from its fd 4
        to_child_r, self._to_child = os.pipe()
        self._from_child, from_child_w = os.pipe()

        # (Python's own descriptors are not inheritable, so close_fds=False passes only these two)
        def wire_fds() -> None:  # runs in the child before exec
            a = fcntl.fcntl(to_child_r, fcntl.F_DUPFD, 10)
            b = fcntl.fcntl(from_child_w, fcntl.F_DUPFD, 10)
            os.dup2(a, 3)
            os.dup2(b, 4)

        args = [
            exe,
            "--headless=new",
            "--remote-debugging-pipe",
            f"--user-data-dir={self._profile}",
            "--no-first-run",
            "--no-default-browser-check",
            "--disable-extensions",
            "--disable-sync",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-dev-shm-usage",
            "--hide-scrollbars",
            "--mute-audio",
            "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader",
            f"--window-size={self.width},{self.height}",
            "about:blank",
        ]
        if os.geteuid() == 0:
            args.insert(1, "--no-sandbox")  # Chromium refuses to run as root inside its sandbox
        try:
            self._proc = subprocess.Popen(
                args, stdin=subprocess.DEVNULL, stdout=self._log, stderr=self._log, preexec_fn=wire_fds, close_fds=False
            )
        except OSError as e:
            self._cleanup()
            raise ViewerError(f"cannot start {exe}: {e}") from None
        finally:
            os.close(to_child_r)
            os.close(from_child_w)
        try:
            target = self._call("Target.createTarget", {"url": "about:blank"})["targetId"]
            self._session = self._call("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
            for method in ("Page.enable", "Runtime.enable", "Log.enable"):
                self._call(method, session=True)
            self._call(
                "Emulation.setDeviceMetricsOverride",
                {"width": self.width, "height": self.height, "deviceScaleFactor": 1, "mobile": False},
                session=True,
            )
        except BaseException:
            self.close()
            raise

    # ---- protocol ---------------------------------------------------------------------------

    def _send(self, msg: dict) -> None:
        data = json.dumps(msg).encode() + b"\0"
        while data:
            n = os.write(self._to_child, data)
            data = data[n:]

    def _receive(self, deadline: float) -> dict:
        while b"\0" not in self._buf:
            left = deadline - time.monotonic()
            if left <= 0:
                raise ViewerError(f"chromium did not answer within {self.timeout:g} s{self._stderr_tail()}")
            ready, _, _ = select.select([self._from_child], [], [], min(left, 1.0))
            if ready:
                chunk = os.read(self._from_child, 1 << 20)
                if not chunk:
                    raise ViewerError(f"chromium exited (status {self._proc.poll()}){self._stderr_tail()}")
                self._buf += chunk
        raw, self._buf = self._buf.split(b"\0", 1)
        return json.loads(raw)

    def _note(self, msg: dict) -> None:
        """Keep page errors; queue the other events."""
        method, p = msg.get("method"), msg.get("params", {})
        if method == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
            self.errors.append(
                "console: " + " ".join(str(a.get("value", a.get("description", ""))) for a in p.get("args", []))
            )
        elif method == "Runtime.exceptionThrown":
            d = p.get("exceptionDetails", {})
            self.errors.append("exception: " + d.get("exception", {}).get("description", d.get("text", "")))
        elif method == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
            e = p["entry"]
            self.errors.append(f"log: {e.get('text', '')} {e.get('url', '')}".strip())
        else:
            self._events.append(msg)

    def _call(self, method: str, params: Optional[dict] = None, session: bool = False) -> dict:
        self._next_id += 1
        msg: dict[str, Any] = {"id": self._next_id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = self._session
        self._send(msg)
        deadline = time.monotonic() + self.timeout
        while True:
            reply = self._receive(deadline)
            if reply.get("id") == self._next_id:
                if "error" in reply:
                    raise ViewerError(f"chromium: {method}: {reply['error'].get('message', reply['error'])}")
                return reply.get("result", {})
            if "method" in reply:
                self._note(reply)

    def _wait_event(self, method: str) -> dict:
        deadline = time.monotonic() + self.timeout
        while True:
            for i, e in enumerate(self._events):
                if e.get("method") == method:
                    return self._events.pop(i)
            msg = self._receive(deadline)
            if "method" in msg:
                self._note(msg)

    def _stderr_tail(self) -> str:
        try:
            self._log.flush()
            self._log.seek(0)
            lines = [
                line
                for line in self._log.read().decode(errors="replace").splitlines()
                if "dbus" not in line and line.strip()
            ]
            return (":\n  " + "\n  ".join(lines[-8:])) if lines else ""
        except (OSError, ValueError):
            return ""

    # ---- page -------------------------------------------------------------------------------

    def open(self, path: os.PathLike, fragment: str = "") -> None:
        """Load a local HTML file (with an optional URL fragment) and wait for its load event."""
        self.open_url(Path(path).resolve().as_uri() + (f"#{fragment}" if fragment else ""))

    def open_url(self, url: str) -> None:
        """Load a page by its URL (a live view's http://127.0.0.1 address) and wait for its load event."""
        self._events.clear()
        result = self._call("Page.navigate", {"url": url}, session=True)
        if result.get("errorText"):
            raise ViewerError(f"chromium cannot open {url}: {result['errorText']}")
        self._wait_event("Page.loadEventFired")

    def click(self, x: float, y: float) -> None:
        """A left mouse click at (x, y) CSS pixels of the page, as a person's."""
        for kind, buttons in (("mouseMoved", 0), ("mousePressed", 1), ("mouseReleased", 0)):
            self._call(
                "Input.dispatchMouseEvent",
                {
                    "type": kind,
                    "x": x,
                    "y": y,
                    "button": "left" if kind != "mouseMoved" else "none",
                    "buttons": buttons,
                    "clickCount": 1,
                },
                session=True,
            )

    def open_viewer(self, path: os.PathLike, fragment: str = "") -> None:
        """Load a replay page and check that its viewer started."""
        self.open(path, fragment)
        if not self.evaluate("!!(window.ussrViewer && window.ussrViewer.ready)"):
            raise ViewerError(f"the replay page {path} did not start: " + ("; ".join(self.errors) or "no error shown"))

    def evaluate(self, expression: str) -> Any:
        """Evaluate a JavaScript expression in the page (awaiting a promise) and return its value."""
        r = self._call(
            "Runtime.evaluate", {"expression": expression, "returnByValue": True, "awaitPromise": True}, session=True
        )
        if "exceptionDetails" in r:
            d = r["exceptionDetails"]
            raise ViewerError(f"page script failed: {d.get('exception', {}).get('description', d.get('text'))}")
        return r.get("result", {}).get("value")

    def screenshot(self) -> bytes:
        """The page as a PNG image of width x height pixels."""
        r = self._call("Page.captureScreenshot", {"format": "png"}, session=True)
        return base64.b64decode(r["data"])

    # ---- lifetime ---------------------------------------------------------------------------

    def close(self) -> None:
        proc = getattr(self, "_proc", None)
        if proc is not None and proc.poll() is None:
            try:
                self._send({"id": 0, "method": "Browser.close", "params": {}})
                proc.wait(timeout=5)
            except (OSError, subprocess.TimeoutExpired):
                proc.kill()
                proc.wait()
        self._cleanup()

    def _cleanup(self) -> None:
        for fd in ("_to_child", "_from_child"):
            f = getattr(self, fd, None)
            if f is not None:
                try:
                    os.close(f)
                except OSError:
                    pass
                setattr(self, fd, None)
        if not self._log.closed:
            self._log.close()
        shutil.rmtree(self._profile, ignore_errors=True)

    def __enter__(self) -> "Browser":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
