"""Console scripts."""

from __future__ import annotations

import sys


def ry_info() -> int:
    """`ry-info`: version, build and model path, then a quick self-check."""
    import robotic_rs as ry

    print("version:", ry.version())
    print("compiled:", ry.compiled())
    print("raiPath:", ry.raiPath())
    C = ry.Config()
    C.addFile(ry.raiPath("panda/panda.g"))
    print("self-check: panda.g has", C.getFrameDimension(), "frames,", C.getJointDimension(), "dofs")
    return 0


if __name__ == "__main__":
    sys.exit(ry_info())
