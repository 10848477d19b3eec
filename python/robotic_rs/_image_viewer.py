"""`ImageViewer`: robotic's window for camera images (`v.view(rgb)`, `v.viewFloat(depth)`).

robotic_rs opens no windows: the viewer keeps the last image it was given (`image`, as
uint8 H × W × 3 for `view`, the float array for `viewFloat`) for code that wants to look
at it, and returns 0, the "no key pressed" of robotic's window, so loops such as
`key |= v.view(image); if key == ord('q'): break` run to their end.
"""

from __future__ import annotations

from typing import Any

import numpy as np


class ImageViewer:
    """Keeps the last image shown; `view`/`viewFloat` return 0 (no key pressed)."""

    def __init__(self) -> None:
        self.image: np.ndarray | None = None

    def view(self, _img: Any) -> int:
        """Takes an H × W × 3 (or H × W) uint8 image; returns 0."""
        img = np.asarray(_img)
        if img.ndim not in (2, 3) or (img.ndim == 3 and img.shape[2] not in (1, 3, 4)):
            raise ValueError(f"ImageViewer.view: expected an H × W or H × W × 3 image, given shape {img.shape}")
        self.image = img.astype(np.uint8, copy=True)
        return 0

    def viewFloat(self, _img: Any) -> int:
        """Takes an H × W float image (e.g. depth); returns 0."""
        img = np.asarray(_img, dtype=np.float64)
        if img.ndim != 2:
            raise ValueError(f"ImageViewer.viewFloat: expected an H × W array, given shape {img.shape}")
        self.image = img.copy()
        return 0
