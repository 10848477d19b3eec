#!/usr/bin/env python3
"""Convert Franka's Panda visual meshes into the compact meshes shipped with robotic-rs.

Source: the Apache-2.0 Franka meshes (`franka_ros/franka_description`) as the PyPI
package `example-robot-data` carries them, `robots/panda_description/meshes/visual/*.dae`
(COLLADA). Output: `python/robotic_rs/rai-robotModels/panda/meshes/`

* `link0.ply` ... `link7.ply`, `hand.ply`, `finger.ply`: binary little-endian PLY,
  float32 x y z + uchar red green blue per vertex, int32 triangles. Each file is in
  its Franka link frame, in meters (the frames of `panda.g` carry them, see there).
* `LICENSE`: the Apache-2.0 license text shipped with the source meshes.
* `NOTICE`: where the meshes come from and what was changed.

What is done to the meshes: every triangle primitive of the COLLADA scene is placed by
its node transforms (unit scale applied); primitives are grouped by their material's
diffuse color (which becomes the vertex color); each color group is welded (identical
positions share a vertex) and decimated by quadric edge collapse
(`fast-simplification`, Fast-Quadric-Mesh-Simplification) to `--ratio` of its
triangles (groups under `--keep-below` triangles are kept as they are). Nothing else:
the data are never edited by hand; re-run this script to regenerate them.

Usage (from the repository root):

    pip install fast-simplification==0.2.0 numpy
    python scripts/convert_panda_meshes.py                 # installed example-robot-data, else pip download
    python scripts/convert_panda_meshes.py --source DIR    # DIR = .../robots/panda_description
    python scripts/convert_panda_meshes.py --check         # verify the committed files are up to date

Without `--source`, the installed distribution `example-robot-data` is used when
present; otherwise `pip download example-robot-data==6.0.0 --no-deps` fetches the
wheel into a temporary folder and only `panda_description` is read from it.
"""

from __future__ import annotations

import argparse
import hashlib
import importlib.metadata
import io
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
OUT_DIR = ROOT / "python" / "robotic_rs" / "rai-robotModels" / "panda" / "meshes"
PACKAGE = "example-robot-data"
PACKAGE_VERSION = "6.0.0"
DESCRIPTION = "robots/panda_description"
MESHES = ["link0", "link1", "link2", "link3", "link4", "link5", "link6", "link7", "hand", "finger"]
DEFAULT_RATIO = 0.3
DEFAULT_KEEP_BELOW = 400


# ----------------------------------------------------------------- finding the source


def find_source(tmp: Path) -> Path:
    """The panda_description folder of an installed or downloaded example-robot-data."""
    try:
        dist = importlib.metadata.distribution(PACKAGE)
        share = Path(str(dist.locate_file(f"cmeel.prefix/share/example-robot-data/{DESCRIPTION}")))
        if share.is_dir():
            print(f"source: installed {PACKAGE} {dist.version}: {share}")
            return share
    except importlib.metadata.PackageNotFoundError:
        pass
    print(f"source: pip download {PACKAGE}=={PACKAGE_VERSION} (no dependencies)")
    subprocess.run(
        [sys.executable, "-m", "pip", "download", "--quiet", "--no-deps", "-d", str(tmp), f"{PACKAGE}=={PACKAGE_VERSION}"],
        check=True,
    )
    wheel = next(tmp.glob("example_robot_data-*.whl"))
    prefix = f"cmeel.prefix/share/example-robot-data/{DESCRIPTION}/"
    with zipfile.ZipFile(wheel) as z:
        members = [n for n in z.namelist() if n.startswith(prefix) and not n.endswith("/")]
        z.extractall(tmp, members)
    return tmp / prefix


def check_license(source: Path) -> str:
    """The license text; fails unless the description says Apache-2.0 and ships the text."""
    readme = (source / "README.md").read_text(encoding="utf-8")
    license_text = (source / "LICENSE").read_text(encoding="utf-8")
    if "Apache-2.0" not in readme or "Apache License" not in license_text or "Version 2.0" not in license_text:
        raise SystemExit(f"{source}: expected an Apache-2.0 README and LICENSE")
    upstream = next((line for line in readme.splitlines() if line.startswith("upstream:")), "upstream: ?")
    print(f"license: Apache-2.0 ({upstream.strip()})")
    return license_text


# ----------------------------------------------------------------- COLLADA reading


def _local(tag: str) -> str:
    return tag.rsplit("}", 1)[-1]


def _children(e: ET.Element, name: str) -> list[ET.Element]:
    return [c for c in e if _local(c.tag) == name]


def _child(e: ET.Element, name: str) -> ET.Element | None:
    found = _children(e, name)
    return found[0] if found else None


def _floats(e: ET.Element | None) -> np.ndarray:
    return np.array((e.text or "").split() if e is not None else [], dtype=np.float64)


def _node_matrix(node: ET.Element) -> np.ndarray:
    m = np.eye(4)
    for c in node:
        name = _local(c.tag)
        v = _floats(c)
        if name == "matrix":
            m = m @ v.reshape(4, 4)
        elif name == "translate":
            t = np.eye(4)
            t[:3, 3] = v
            m = m @ t
        elif name == "scale":
            m = m @ np.diag([v[0], v[1], v[2], 1.0])
        elif name == "rotate":
            axis = v[:3] / np.linalg.norm(v[:3])
            a = np.radians(v[3])
            k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
            r = np.eye(4)
            r[:3, :3] = np.eye(3) + np.sin(a) * k + (1 - np.cos(a)) * (k @ k)
            m = m @ r
    return m


def read_dae(path: Path) -> dict[tuple[int, int, int], tuple[np.ndarray, np.ndarray]]:
    """Triangles of the visual scene grouped by diffuse color (uchar RGB): points (V×3), faces (F×3)."""
    root = ET.parse(path).getroot()
    by_id = {e.get("id"): e for e in root.iter() if e.get("id")}
    asset = _child(root, "asset")
    unit = _child(asset, "unit") if asset is not None else None
    meter = float(unit.get("meter", "1")) if unit is not None else 1.0
    up = _child(asset, "up_axis") if asset is not None else None
    if up is not None and (up.text or "").strip() not in ("", "Z_UP"):
        raise SystemExit(f"{path}: up axis {up.text} (the Franka meshes are Z_UP)")

    def color_of(material_id: str | None) -> tuple[int, int, int]:
        material = by_id.get((material_id or "").lstrip("#"))
        if material is None:
            return (204, 204, 204)
        effect = by_id.get(_child(material, "instance_effect").get("url", "").lstrip("#"))
        for shading in effect.iter():
            if _local(shading.tag) in ("phong", "lambert", "blinn", "constant"):
                diffuse = _child(shading, "diffuse")
                color = _child(diffuse, "color") if diffuse is not None else None
                if color is not None:
                    rgb = _floats(color)[:3]
                    return tuple(int(round(255 * float(np.clip(c, 0, 1)))) for c in rgb)
        return (204, 204, 204)

    groups: dict[tuple[int, int, int], list[np.ndarray]] = {}

    def visit(node: ET.Element, parent: np.ndarray) -> None:
        m = parent @ _node_matrix(node)
        for inst in _children(node, "instance_geometry"):
            bindings = {}
            for im in inst.iter():
                if _local(im.tag) == "instance_material":
                    bindings[im.get("symbol")] = im.get("target")
            mesh = _child(by_id[inst.get("url").lstrip("#")], "mesh")
            for prim in mesh:
                kind = _local(prim.tag)
                if kind not in ("triangles", "polylist"):
                    continue
                inputs = _children(prim, "input")
                stride = 1 + max(int(i.get("offset", "0")) for i in inputs)
                vin = next(i for i in inputs if i.get("semantic") == "VERTEX")
                vertices = by_id[vin.get("source").lstrip("#")]
                pos_in = next(i for i in _children(vertices, "input") if i.get("semantic") == "POSITION")
                source = by_id[pos_in.get("source").lstrip("#")]
                pts = _floats(_child(source, "float_array")).reshape(-1, 3)
                idx = _floats(_child(prim, "p")).astype(np.int64).reshape(-1, stride)[:, int(vin.get("offset", "0"))]
                if kind == "triangles":
                    tris = idx.reshape(-1, 3)
                else:
                    counts = _floats(_child(prim, "vcount")).astype(np.int64)
                    tris_l, at = [], 0
                    for n in counts:
                        poly = idx[at : at + n]
                        tris_l += [[poly[0], poly[k], poly[k + 1]] for k in range(1, n - 1)]
                        at += n
                    tris = np.array(tris_l, dtype=np.int64).reshape(-1, 3)
                world = (np.c_[pts, np.ones(len(pts))] @ m.T)[:, :3] * meter
                if np.linalg.det(m[:3, :3]) < 0:
                    tris = tris[:, [0, 2, 1]]
                color = color_of(bindings.get(prim.get("material"), prim.get("material")))
                groups.setdefault(color, []).append(world[tris].reshape(-1, 3))
        for child in _children(node, "node"):
            visit(child, m)

    scene_ref = _child(_child(root, "scene"), "instance_visual_scene").get("url").lstrip("#")
    for node in _children(by_id[scene_ref], "node"):
        visit(node, np.eye(4))
    out = {}
    for color, soups in sorted(groups.items()):
        corners = np.concatenate(soups)
        points, inverse = np.unique(corners, axis=0, return_inverse=True)
        faces = inverse.reshape(-1, 3)
        faces = faces[(faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2]) & (faces[:, 0] != faces[:, 2])]
        out[color] = (points, faces)
    return out


# ----------------------------------------------------------------- decimation and output


def decimate(points: np.ndarray, faces: np.ndarray, ratio: float, keep_below: int) -> tuple[np.ndarray, np.ndarray]:
    if len(faces) < keep_below:
        return points, faces
    import fast_simplification

    p, f = fast_simplification.simplify(points.astype(np.float32), faces.astype(np.int32), target_reduction=1.0 - ratio)
    return np.asarray(p, dtype=np.float64), np.asarray(f, dtype=np.int64)


PANDA_COMMENT = "Franka Emika Panda visual mesh (Apache-2.0), converted by scripts/convert_panda_meshes.py"


def ply_bytes(
    parts: list[tuple[tuple[int, int, int] | None, np.ndarray, np.ndarray]], comment: str = PANDA_COMMENT
) -> bytes:
    """Binary little-endian PLY: float32 positions, uchar RGB per vertex unless every part's color is None."""
    vertices = np.concatenate([p for _, p, _ in parts]).astype("<f4")
    colored = any(c is not None for c, _, _ in parts)
    offsets = np.cumsum([0] + [len(p) for _, p, _ in parts[:-1]])
    faces = np.concatenate([f + o for (_, _, f), o in zip(parts, offsets, strict=True)]).astype("<i4")
    color_props = "property uchar red\nproperty uchar green\nproperty uchar blue\n" if colored else ""
    header = (
        f"ply\nformat binary_little_endian 1.0\ncomment {comment}\n"
        f"element vertex {len(vertices)}\nproperty float x\nproperty float y\nproperty float z\n"
        f"{color_props}"
        f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n"
    ).encode("ascii")
    if colored:
        gray = (204, 204, 204)
        colors = np.concatenate([np.tile(np.array(c or gray, dtype=np.uint8), (len(p), 1)) for c, p, _ in parts])
        vrec = np.zeros(len(vertices), dtype=[("p", "<f4", 3), ("c", "u1", 3)])
        vrec["p"], vrec["c"] = vertices, colors
    else:
        vrec = np.zeros(len(vertices), dtype=[("p", "<f4", 3)])
        vrec["p"] = vertices
    frec = np.zeros(len(faces), dtype=[("n", "u1"), ("i", "<i4", 3)])
    frec["n"], frec["i"] = 3, faces
    buf = io.BytesIO()
    buf.write(header)
    buf.write(vrec.tobytes())
    buf.write(frec.tobytes())
    return buf.getvalue()


NOTICE = """Franka Emika Panda visual meshes
================================

The files link0.ply ... link7.ply, hand.ply and finger.ply in this folder are
derived from the Franka Emika Panda visual meshes of franka_ros
(franka_description, https://github.com/frankaemika/franka_ros), Copyright
Franka Emika GmbH, licensed under the Apache License, Version 2.0 (see LICENSE
in this folder). They were taken from the copy that the PyPI package
example-robot-data {version} ships in robots/panda_description/meshes/visual/.

Changes: converted from COLLADA to binary PLY with per-vertex colors (each
material's diffuse color), welded, and decimated by quadric edge collapse to
{ratio:g} of the triangles of each color group, by
scripts/convert_panda_meshes.py of robotic-rs. The geometry is otherwise
unchanged (meters, in Franka's link frames).
"""


def convert(source: Path, ratio: float, keep_below: int) -> dict[str, bytes]:
    files: dict[str, bytes] = {"LICENSE": check_license(source).encode("utf-8")}
    total_in = total_out = 0
    for name in MESHES:
        groups = read_dae(source / "meshes" / "visual" / f"{name}.dae")
        parts = []
        for color, (points, faces) in groups.items():
            p, f = decimate(points, faces, ratio, keep_below)
            parts.append((color, p, f))
            total_in += len(faces)
            total_out += len(f)
        data = ply_bytes(parts)
        files[f"{name}.ply"] = data
        n_tri = sum(len(f) for _, _, f in parts)
        print(f"{name}.ply: {len(groups)} colors, {n_tri} triangles, {len(data) / 1024:.0f} KiB")
    files["NOTICE"] = NOTICE.format(version=PACKAGE_VERSION, ratio=ratio).encode("utf-8")
    print(f"total: {total_in} -> {total_out} triangles, {sum(len(v) for v in files.values()) / 1024:.0f} KiB")
    return files


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--source", type=Path, help="a panda_description folder (default: installed or downloaded)")
    ap.add_argument("--out", type=Path, default=OUT_DIR)
    ap.add_argument("--ratio", type=float, default=DEFAULT_RATIO, help="fraction of triangles kept per color group")
    ap.add_argument("--keep-below", type=int, default=DEFAULT_KEEP_BELOW, help="groups with fewer triangles stay as they are")
    ap.add_argument("--check", action="store_true", help="only compare with the files in --out")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        source = args.source or find_source(Path(tmp))
        files = convert(source, args.ratio, args.keep_below)
    if args.check:
        stale = [n for n, d in files.items() if not (args.out / n).is_file() or (args.out / n).read_bytes() != d]
        for n in stale:
            print(f"out of date: {args.out / n}")
        return 1 if stale else 0
    args.out.mkdir(parents=True, exist_ok=True)
    for n, d in files.items():
        (args.out / n).write_bytes(d)
    digest = hashlib.sha256(b"".join(files[n] for n in sorted(files))).hexdigest()[:16]
    print(f"wrote {len(files)} files to {args.out} (sha256 of all: {digest})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
