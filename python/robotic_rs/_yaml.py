"""YAML text of a configuration's dict (`Config.asYaml`, and the file `Config.addDict`
reads back), in the layout robotic prints.

One top-level entry per frame. A frame with at most three attributes is written in flow
style (`b(a): {joint: hingeX, size: [0.1]}`, however long), one with more as a block of
`  key: value` lines (robotic's rule, measured on frames of 3 long and 4 short entries); `flow_only` writes every frame in flow style with floats at full precision (what
the `.yml` reader of `Config.addFile` accepts, read back exactly). Numbers print with up to 8 significant digits, integral floats
with a trailing point (`1.`), as RAI's writer does; booleans as `True`/`False`.
"""

from __future__ import annotations

import json
import math
import re
from typing import Any

FLOW_ENTRIES = 3
_PLAIN = re.compile(r"^[A-Za-z_][\w./<>$-]*$")
# A `.g` file token as asDict gives it (`'<…/link1.ply>'`): written bare, as robotic does.
_FILE = re.compile(r"^<[^<>\"\n]+>$")


def scalar(v: Any, exact: bool = False) -> str:
    """One value in flow form; `exact`: floats with all their digits (round trips)."""
    if isinstance(v, bool):
        return "True" if v else "False"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isfinite(v) and v == int(v) and abs(v) < 1e15:
            return f"{int(v)}."
        return repr(v) if exact else f"{v:.8g}"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k}: {scalar(x, exact)}" for k, x in v.items()) + "}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(scalar(x, exact) for x in v) + "]"
    if hasattr(v, "tolist"):
        return scalar(v.tolist(), exact)
    s = str(v)
    return s if _PLAIN.match(s) or _FILE.match(s) else json.dumps(s)


def to_yaml(d: dict[str, Any], serial: bool = False, flow_only: bool = False) -> str:
    """The dict as YAML text (see the module doc); `serial`: the whole dict as one flow
    mapping with quoted keys, as robotic's `asYaml(True)`."""
    if serial:
        return "{" + ", ".join(f"{json.dumps(k)}: {_serial(v)}" for k, v in d.items()) + "}\n"
    lines = []
    for key, value in d.items():
        flow = f"{key}: {scalar(value, exact=flow_only)}"
        if flow_only or not isinstance(value, dict) or len(value) <= FLOW_ENTRIES:
            lines.append(flow)
        else:
            lines.append(f"{key}:")
            lines.extend(f"  {k}: {scalar(v)}" for k, v in value.items())
    return "\n".join(lines) + "\n"


def _serial(v: Any) -> str:
    if isinstance(v, dict):
        return "{" + ", ".join(f"{json.dumps(k)}: {_serial(x)}" for k, x in v.items()) + "}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_serial(x) for x in v) + "]"
    if isinstance(v, str):
        return json.dumps(v)
    return scalar(v)
