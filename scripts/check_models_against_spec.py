#!/usr/bin/env python3
"""Check our Panda model files against the frame tables of the spec.

Reads the tables of /work/shared/spec/models.md (one per model file) and
loads the corresponding file under models/ with a small reader for the subset
of the .g format these files use (frames, `Prefix`, `Include`, `Edit`,
comments). For every frame it compares, in order: name, parent, joint type,
relative pose at q = 0 (active joints at 0; inactive joints at their `q:`;
mimic joints copy their source), shape, size, color, contact, limits and the
extra attributes. Frames the table marks `mesh` must carry no shape yet
(visual meshes are added separately), and their colors are not checked.

Usage: python3 scripts/check_models_against_spec.py [path/to/models.md]
Exit status 0 if every file matches, 1 otherwise. Needs numpy only.
"""

from __future__ import annotations

import math
import re
import sys
from pathlib import Path

import numpy as np

MODELS_DIR = Path(__file__).resolve().parent.parent / "python" / "robotic_rs" / "rai-robotModels"
DEFAULT_SPEC = Path(__file__).resolve().parent.parent.parent / "shared" / "spec" / "models.md"
POSE_TOL = 1e-9
NUM_TOL = 1e-12


# ---------------------------------------------------------------- .g reader


class GraphReader:
    """Recursive-descent reader for the .g subset used by our model files."""

    KEY_STOP = set(":,;[{}()<=!~'#\n\r\t\"")

    def __init__(self, text: str, path: Path):
        self.s = text
        self.i = 0
        self.path = path

    def error(self, msg: str) -> ValueError:
        line = self.s.count("\n", 0, self.i) + 1
        return ValueError(f"{self.path}:{line}: {msg}")

    def skip(self) -> None:
        while self.i < len(self.s):
            c = self.s[self.i]
            if c in " \t\r\n,;":
                self.i += 1
            elif c == "#":
                while self.i < len(self.s) and self.s[self.i] != "\n":
                    self.i += 1
            else:
                return

    def peek(self) -> str:
        return self.s[self.i] if self.i < len(self.s) else ""

    def nodes(self, closing: str | None) -> list[tuple[str, list[str], object]]:
        """Read nodes up to `closing` (or end of text): (key, parents, value)."""
        out = []
        while True:
            self.skip()
            c = self.peek()
            if c == "":
                if closing:
                    raise self.error("missing '}'")
                return out
            if c == closing:
                self.i += 1
                return out
            out.append(self.node())

    def node(self) -> tuple[str, list[str], object]:
        start = self.i
        while self.i < len(self.s) and self.s[self.i] not in (self.KEY_STOP - {"("}):
            if self.s[self.i] == "(":
                break
            self.i += 1
        key = self.s[start:self.i].strip()
        parents: list[str] = []
        self.skip_spaces()
        if self.peek() == "(":
            end = self.s.index(")", self.i)
            parents = self.s[self.i + 1:end].split()
            self.i = end + 1
        self.skip_spaces()
        if self.peek() in (":", "="):
            self.i += 1
            return key, parents, self.value()
        if self.peek() == "{":
            return key, parents, self.value()
        if self.peek() == "!":
            self.i += 1
            return key, parents, False
        return key, parents, True

    def skip_spaces(self) -> None:
        while self.peek() in (" ", "\t"):
            self.i += 1

    def value(self) -> object:
        self.skip_spaces()
        c = self.peek()
        if c == "{":
            self.i += 1
            return {k: v for k, _, v in self.nodes("}")}
        if c == "[":
            end = self.s.index("]", self.i)
            body = self.s[self.i + 1:end]
            self.i = end + 1
            return [float(x) for x in re.split(r"[\s,;]+", body.strip()) if x]
        if c in ('"', "'"):
            end = self.s.index(c, self.i + 1)
            v = self.s[self.i + 1:end]
            self.i = end + 1
            return v
        if c == "<":
            end = self.s.index(">", self.i)
            v = ("file", self.s[self.i + 1:end])
            self.i = end + 1
            return v
        m = re.compile(r"[^\s,;}]+").match(self.s, self.i)
        if not m:
            return True
        word = m.group(0)
        self.i = m.end()
        if word in ("true", "True"):
            return True
        if word in ("false", "False"):
            return False
        if c.isdigit() or c in "-.":
            return float(word)
        return word


def read_frames(path: Path) -> list[dict]:
    """Frames of a .g file after Include/Prefix/Edit, as dicts in file order."""
    frames: list[dict] = []
    edits: list[tuple[str, list[str], list]] = []
    prefix = ""
    nodes = GraphReader(path.read_text(), path).nodes(None)
    for key, parents, value in nodes:
        if key == "Prefix":
            prefix = value if isinstance(value, str) else ""
            continue
        if key == "Include":
            sub = read_frames(path.parent / value[1])
            for f in sub:
                f["name"] = prefix + f["name"]
                if f["parent"]:
                    f["parent"] = prefix + f["parent"]
                if isinstance(f["attrs"].get("mimic"), str):
                    f["attrs"]["mimic"] = prefix + f["attrs"]["mimic"]
            frames.extend(sub)
            prefix = ""
            continue
        words = key.split()
        if words and words[0] == "Edit":
            edits.append((prefix + words[-1], parents, value))
            continue
        frames.append({
            "name": prefix + key,
            "parent": parents[0] if parents else None,
            "attrs": dict(value) if isinstance(value, dict) else {},
        })
    for target, parents, value in edits:
        hit = [f for f in frames if f["name"] == target]
        if not hit:
            raise ValueError(f"{path}: Edit of unknown frame {target}")
        for f in hit:
            if parents:
                f["parent"] = parents[0]
            f["attrs"].update(value)
    return frames


# ---------------------------------------------------------- transformations


def qmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array([
        w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
        w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
        w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
        w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
    ])


def qrot(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    return qmul(qmul(q, np.array([0.0, *v])), q * np.array([1, -1, -1, -1]))[1:]


def axis_angle(angle: float, axis) -> np.ndarray:
    axis = np.asarray(axis, float)
    n = np.linalg.norm(axis)
    if angle == 0 or n == 0:
        return np.array([1.0, 0, 0, 0])
    return np.array([math.cos(angle / 2), *(math.sin(angle / 2) * axis / n)])


def compose(a: tuple, b: tuple) -> tuple:
    (pa, qa), (pb, qb) = a, b
    return pa + qrot(qa, pb), qmul(qa, qb)


def identity() -> tuple:
    return np.zeros(3), np.array([1.0, 0, 0, 0])


def parse_transform(value: str | list[float]) -> tuple:
    """Pose (p, q) of a transformation string (turtle semantics) or array."""
    if isinstance(value, list):
        v = np.asarray(value, float)
        if len(v) == 3:
            return v, np.array([1.0, 0, 0, 0])
        if len(v) == 4:
            return np.zeros(3), v / np.linalg.norm(v)
        if len(v) == 7:
            return v[:3], v[3:] / np.linalg.norm(v[3:])
        raise ValueError(f"transform array of length {len(v)}")
    p, q = identity()
    for tag, args in re.findall(r"([A-Za-z])\s*\(([^)]*)\)", value):
        a = [float(x) for x in args.split()]
        if tag == "t":
            p = p + qrot(q, np.array(a))
        elif tag == "d":
            q = qmul(q, axis_angle(math.radians(a[0]), a[1:]))
        elif tag == "r":
            q = qmul(q, axis_angle(a[0], a[1:]))
        elif tag == "q":
            q = qmul(q, np.array(a) / np.linalg.norm(a))
        elif tag == "E":
            for ang, ax in zip(a, np.eye(3)):
                q = qmul(q, axis_angle(ang, ax))
        else:
            raise ValueError(f"unsupported transform tag {tag!r} in {value!r}")
    return p, q / np.linalg.norm(q)


def joint_transform(kind: str, q: float) -> tuple:
    p, rot = identity()
    axis = {"X": 0, "Y": 1, "Z": 2}[kind[-1]]
    if kind.startswith("hinge"):
        rot = axis_angle(q, np.eye(3)[axis])
    elif kind.startswith("trans"):
        p = q * np.eye(3)[axis]
    else:
        raise ValueError(f"unsupported joint {kind}")
    return p, rot


def relative_pose_at_zero(frames: list[dict], f: dict) -> tuple:
    """Relative pose with active joints at 0, as the spec tables show it."""
    a = f["attrs"]
    joint = a.get("joint")
    if joint in (None, "rigid", "none"):
        return parse_transform(a["Q"]) if "Q" in a else identity()
    if "mimic" in a:
        src = next(g for g in frames if g["name"] == a["mimic"])
        p, q = relative_pose_at_zero(frames, src)
        if a.get("joint_scale", 1.0) == -1.0:
            q = q * np.array([1, -1, -1, -1])
            p = -qrot(q, p)
        return p, q
    active = a.get("joint_active", True) is not False
    return joint_transform(joint, 0.0 if active else float(a.get("q", 0.0)))


# ------------------------------------------------------------- spec tables


def read_spec(path: Path) -> dict[str, list[dict]]:
    tables: dict[str, list[dict]] = {}
    current = None
    for line in path.read_text().splitlines():
        m = re.match(r"^### (\S+\.g)", line)
        if m:
            current = m.group(1)
            tables[current] = []
            continue
        if current and re.match(r"^\| \d+ \|", line):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            keys = ["id", "frame", "parent", "joint", "pose", "shape", "size",
                    "color", "contact", "limits", "other"]
            tables[current].append(dict(zip(keys, cells)))
    return tables


def numbers(cell: str) -> list[float]:
    return [float(x) for x in re.findall(r"-?[\d.]+(?:e-?\d+)?", cell)]


def parse_other(cell: str) -> dict[str, object]:
    out: dict[str, object] = {}
    for key, val in re.findall(r"(\w+): (\[[^\]]*\]|\{[^}]*\}|[^,]+)", cell):
        val = val.strip()
        if val.startswith("["):
            out[key] = numbers(val)
        elif val.startswith("{"):
            out[key] = {k: v == "True" for k, v in re.findall(r"'(\w+)': (\w+)", val)}
        elif val in ("True", "False"):
            out[key] = val == "True"
        else:
            try:
                out[key] = float(val)
            except ValueError:
                out[key] = val
    return out


def close(a, b) -> bool:
    a = np.atleast_1d(np.asarray(a, float))
    b = np.atleast_1d(np.asarray(b, float))
    return a.shape == b.shape and bool(np.all(np.abs(a - b) <= NUM_TOL))


def check_file(name: str, rows: list[dict]) -> tuple[list[str], float]:
    frames = read_frames(MODELS_DIR / name)
    errs: list[str] = []
    max_dev = 0.0
    if len(frames) != len(rows):
        errs.append(f"{len(frames)} frames, spec has {len(rows)}")
    for row, f in zip(rows, frames):
        tag = f"{name} #{row['id']} {row['frame']}"
        a = f["attrs"]
        if f["name"] != row["frame"]:
            errs.append(f"{tag}: name is {f['name']}")
        if (f["parent"] or "") != row["parent"]:
            errs.append(f"{tag}: parent {f['parent']} != {row['parent']}")
        if (a.get("joint") or "") != row["joint"]:
            errs.append(f"{tag}: joint {a.get('joint')} != {row['joint']!r}")
        p, q = relative_pose_at_zero(frames, f)
        want = np.array(numbers(row["pose"]))
        dev = float(np.max(np.abs(np.concatenate([p, q]) - want)))
        max_dev = max(max_dev, dev)
        if dev > POSE_TOL:
            errs.append(f"{tag}: pose {np.round(np.concatenate([p, q]), 10)} != {want} (dev {dev:.2e})")
        if row["shape"] == "mesh":
            if "mesh" not in a:
                errs.append(f"{tag}: mesh frame must carry its visual mesh")
        else:
            if (a.get("shape") or "") != row["shape"]:
                errs.append(f"{tag}: shape {a.get('shape')} != {row['shape']!r}")
            if row["size"] and not close(a.get("size", []), numbers(row["size"])):
                errs.append(f"{tag}: size {a.get('size')} != {row['size']}")
            if not row["size"] and "size" in a:
                errs.append(f"{tag}: unexpected size")
            if row["color"] and not close(a.get("color", []), numbers(row["color"])):
                errs.append(f"{tag}: color {a.get('color')} != {row['color']}")
            if not row["color"] and "color" in a:
                errs.append(f"{tag}: unexpected color")
        if row["contact"]:
            if a.get("contact") != float(row["contact"]):
                errs.append(f"{tag}: contact {a.get('contact')} != {row['contact']}")
        elif "contact" in a:
            errs.append(f"{tag}: unexpected contact")
        if row["limits"] and not close(a.get("limits", []), numbers(row["limits"])):
            errs.append(f"{tag}: limits {a.get('limits')} != {row['limits']}")
        for key, want_val in parse_other(row["other"]).items():
            got = a.get(key)
            ok = close(got, want_val) if isinstance(want_val, (float, list)) else got == want_val
            if not ok:
                errs.append(f"{tag}: {key} {got!r} != {want_val!r}")
    return errs, max_dev


def main() -> int:
    spec = Path(sys.argv[1]) if len(sys.argv) > 1 else DEFAULT_SPEC
    failed = False
    for name, rows in read_spec(spec).items():
        errs, dev = check_file(name, rows)
        status = "ok" if not errs else f"{len(errs)} mismatches"
        print(f"{name}: {len(rows)} frames, max pose deviation {dev:.2e}: {status}")
        for e in errs:
            print("  " + e)
        failed |= bool(errs)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
