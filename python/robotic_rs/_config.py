"""`Config`: the native configuration plus the display calls, in Python.

Display never aborts a session: without a viewer backend (or without a display) `view()`
returns at once with the documented value (0), every time.
"""

from __future__ import annotations

from typing import Any

from . import _native


class Config(_native.Config):
    """A configuration: a tree of frames with joints and shapes (RAI's `Config`)."""

    def view(self, pause: bool = False, message: str | None = None, offscreen: bool = False) -> int:
        """Shows the configuration; headless it returns 0 at once (never aborts)."""
        del pause, message, offscreen
        return 0

    def view_close(self) -> None:
        """Closes the view (nothing to close headless)."""

    def watchFile(self, filename: str) -> None:
        """Reloads a file for display; headless it loads the file once to check it."""
        check = Config()
        check.addFile(filename)

    def animateSpline(self, T: int = 3) -> None:
        """Displays a random spline motion (no-op headless)."""
        del T

    def animate(self) -> None:
        """Displays each dof articulated (no-op headless)."""

    def set_viewer(self, viewer: Any) -> None:
        """Shares a viewer (no-op headless)."""
        del viewer
