"""Install checks and demo scenes (`ry.test.RndScene()` of the tutorial's install step)."""

from __future__ import annotations

import numpy as np

from ._config import Config
from ._enums import ST


def RndScene(seed: int = 0, n: int = 30) -> Config:
    """Builds a random scene of boxes, spheres and capsules above a table and shows it
    (headless: builds it and returns). Returns the configuration."""
    rng = np.random.default_rng(seed)
    C = Config()
    C.addFrame("table").setShape(ST.ssBox, [2.0, 2.0, 0.1, 0.02]).setPosition([0, 0, 0.6]).setColor([0.3, 0.3, 0.3])
    kinds = [(ST.ssBox, lambda s: [s, s, s, 0.2 * s]), (ST.sphere, lambda s: [0.5 * s]), (ST.capsule, lambda s: [s, 0.3 * s])]
    for i in range(n):
        kind, size = kinds[i % len(kinds)]
        s = float(rng.uniform(0.05, 0.15))
        f = C.addFrame(f"obj{i}")
        f.setShape(kind, size(s)).setPosition(list(rng.uniform([-0.8, -0.8, 0.7], [0.8, 0.8, 1.5])))
        f.setQuaternion(list(rng.normal(size=4))).setColor(list(rng.uniform(0, 1, 3))).setContact(1)
    C.view()
    return C
