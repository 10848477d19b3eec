"""Debian's chromium, headless, driven over the DevTools protocol (CDP) for the viewer's
browser tests and benchmark: no browser download, no driver, only the `websockets`
client that viser already depends on.

    with Chromium() as browser:
        page = browser.open("http://127.0.0.1:8080")
        page.wait_for("window.__viserSceneTree !== undefined")
        names = page.evaluate("Object.keys(window.__viserSceneTree.getState())")

`find_chromium()` is None when no chromium is installed (the tests then skip; the test
script installs it). One browser is meant to serve a whole test module: a cold start of
chromium with its software renderer takes seconds on a loaded machine.
"""

from __future__ import annotations

import base64
import json
import os
import shutil
import subprocess
import tempfile
import time
import urllib.request
from typing import Any

FLAGS = [
    "--headless=new",
    "--no-sandbox",
    "--disable-gpu",
    "--enable-unsafe-swiftshader",
    "--use-angle=swiftshader",
    "--no-first-run",
    "--no-default-browser-check",
    "--disable-extensions",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--mute-audio",
    # a page in a background tab must keep rendering (the viewer page is never focused)
    "--disable-background-timer-throttling",
    "--disable-renderer-backgrounding",
    "--disable-backgrounding-occluded-windows",
    "--window-size=640,480",
]


def find_chromium() -> str | None:
    """The chromium binary (`RY_CHROMIUM` overrides), or None."""
    explicit = os.environ.get("RY_CHROMIUM")
    if explicit:
        return explicit if os.path.exists(explicit) else None
    for name in ("chromium", "chromium-browser", "google-chrome", "chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


class CDPError(RuntimeError):
    pass


class Page:
    """One tab, over its own DevTools websocket."""

    def __init__(self, ws_url: str):
        from websockets.sync.client import connect

        self._ws = connect(ws_url, max_size=None, open_timeout=30)
        self._next = 0
        self.events: list[dict] = []

    def close(self) -> None:
        try:
            self._ws.close()
        except Exception:
            pass

    def send(self, method: str, params: dict | None = None, timeout: float = 60.0) -> dict:
        self._next += 1
        msg_id = self._next
        self._ws.send(json.dumps({"id": msg_id, "method": method, "params": params or {}}))
        deadline = time.monotonic() + timeout
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                raise TimeoutError(f"CDP {method}: no answer within {timeout} s")
            reply = json.loads(self._ws.recv(timeout=left))
            if reply.get("id") == msg_id:
                if "error" in reply:
                    raise CDPError(f"CDP {method}: {reply['error']}")
                return reply.get("result", {})
            if "method" in reply:
                self.events.append(reply)

    def navigate(self, url: str) -> None:
        self.send("Page.enable")
        self.send("Page.navigate", {"url": url})

    def evaluate(self, expression: str, timeout: float = 60.0) -> Any:
        """The value of a JavaScript expression in the page (promises are awaited)."""
        r = self.send(
            "Runtime.evaluate",
            {"expression": expression, "returnByValue": True, "awaitPromise": True},
            timeout=timeout,
        )
        if "exceptionDetails" in r:
            raise CDPError(f"JavaScript failed: {r['exceptionDetails'].get('exception', {}).get('description', r['exceptionDetails'])}")
        return r.get("result", {}).get("value")

    def wait_for(self, expression: str, timeout: float = 60.0, interval: float = 0.05) -> Any:
        """Polls a JavaScript expression until it is truthy; returns its value."""
        deadline = time.monotonic() + timeout
        last: Any = None
        while time.monotonic() < deadline:
            try:
                last = self.evaluate(f"(() => {{ try {{ return ({expression}); }} catch (e) {{ return null; }} }})()")
            except CDPError:
                last = None
            if last:
                return last
            time.sleep(interval)
        raise TimeoutError(f"the page never satisfied `{expression}` within {timeout} s (last value {last!r})")

    def screenshot(self) -> bytes:
        """A PNG of the tab."""
        return base64.b64decode(self.send("Page.captureScreenshot", {"format": "png"})["data"])


class Chromium:
    """A headless chromium with remote debugging on a free loopback port."""

    def __init__(self, executable: str | None = None, start_timeout: float = 150.0):
        exe = executable or find_chromium()
        if exe is None:
            raise FileNotFoundError("no chromium found (apt-get install -y chromium)")
        self._profile = tempfile.mkdtemp(prefix="ry-chromium-")
        self._proc = subprocess.Popen(
            [exe, *FLAGS, "--remote-debugging-address=127.0.0.1", "--remote-debugging-port=0", f"--user-data-dir={self._profile}", "about:blank"],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        self._pages: list[Page] = []
        port_file = os.path.join(self._profile, "DevToolsActivePort")
        deadline = time.monotonic() + start_timeout
        while True:
            if os.path.exists(port_file):
                with open(port_file) as f:
                    lines = f.read().split()
                if len(lines) >= 2:
                    self.port = int(lines[0])
                    break
            if self._proc.poll() is not None:
                self.close()
                raise RuntimeError(f"chromium exited at start (code {self._proc.returncode})")
            if time.monotonic() > deadline:
                self.close()
                raise TimeoutError(f"chromium did not start within {start_timeout} s")
            time.sleep(0.05)

    def _json(self, path: str, method: str = "GET") -> Any:
        req = urllib.request.Request(f"http://127.0.0.1:{self.port}{path}", method=method)
        with urllib.request.urlopen(req, timeout=30) as r:
            return json.loads(r.read().decode())

    def open(self, url: str) -> Page:
        """A new tab showing `url`."""
        target = self._json("/json/new?about:blank", method="PUT")
        page = Page(target["webSocketDebuggerUrl"])
        self._pages.append(page)
        page.navigate(url)
        return page

    def close(self) -> None:
        for p in self._pages:
            p.close()
        self._pages.clear()
        if self._proc.poll() is None:
            self._proc.terminate()
            try:
                self._proc.wait(10)
            except subprocess.TimeoutExpired:
                self._proc.kill()
                self._proc.wait(10)
        shutil.rmtree(self._profile, ignore_errors=True)

    def __enter__(self) -> Chromium:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
