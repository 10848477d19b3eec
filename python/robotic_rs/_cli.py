"""Console scripts: `ry-info` (version and self-check) and `ry-urdf2g` (URDF to `.g`)."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path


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


def ry_urdf2g(argv: list[str] | None = None) -> int:
    """`ry-urdf2g robot.urdf [-o robot.g] [-p DIR]...`: converts a URDF into a `.g` file.

    The URDF is loaded as `Config.addFile` loads it (links and joints become frames with
    their URDF names, see the module doc of `ry_kin::urdf`) and written with
    `Config.write()`, so loading the `.g` file gives the same frames, joints, shapes and
    poses. `package://` mesh paths are searched in the `-p` directories, then in
    `ROS_PACKAGE_PATH` and `AMENT_PREFIX_PATH`, then above the URDF; the `.g` file names
    the meshes by absolute path.
    """
    parser = argparse.ArgumentParser(prog="ry-urdf2g", description="Convert a URDF robot description into a .g file.")
    parser.add_argument("urdf", type=Path, help="the .urdf file")
    parser.add_argument("-o", "--output", help="the .g file to write (default: the URDF's name with .g; '-': standard output)")
    parser.add_argument(
        "-p",
        "--package-path",
        action="append",
        default=[],
        metavar="DIR",
        help="a directory holding ROS packages (or a package itself) for package:// paths; may be repeated",
    )
    parser.add_argument("--prefix", default="", help="a prefix for every frame name")
    args = parser.parse_args(argv)

    import robotic_rs as ry

    # The native loader reads the package search path from the environment.
    previous = os.environ.get("ROS_PACKAGE_PATH")
    if args.package_path:
        os.environ["ROS_PACKAGE_PATH"] = os.pathsep.join([*map(str, args.package_path), *([previous] if previous else [])])
    C = ry.Config()
    try:
        C.addFile(str(args.urdf.resolve()), args.prefix)
    except RuntimeError as e:
        print(f"ry-urdf2g: {e}", file=sys.stderr)
        return 1
    finally:
        if previous is None:
            os.environ.pop("ROS_PACKAGE_PATH", None)
        else:
            os.environ["ROS_PACKAGE_PATH"] = previous
    text = f"# converted from {args.urdf.name} by ry-urdf2g (robotic-rs {ry.version()})\n" + C.write()
    if args.output == "-":
        sys.stdout.write(text)
        return 0
    out = Path(args.output) if args.output else args.urdf.with_suffix(".g")
    out.write_text(text, encoding="utf-8")
    print(f"ry-urdf2g: wrote {out} ({C.getFrameDimension()} frames, {C.getJointDimension()} dofs)")
    return 0


if __name__ == "__main__":
    sys.exit(ry_info())
