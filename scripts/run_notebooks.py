"""Runs notebooks cell by cell against `robotic` and `robotic_rs` and prints, per cell,
whether the two behave the same.

    python scripts/run_notebooks.py DIR [--robotic-python PY] [--only a,b] [--cells]

DIR is a local copy of the notebooks (for the public tutorials:
`git -C <rai-tutorials checkout> archive HEAD | tar -x -C DIR`); nothing from it is
written back. Each package runs on its own copy of DIR, so files a notebook writes never
reach the other run. For robotic_rs, `import robotic ...`/`from robotic ...` lines become
`robotic_rs` (in the notebooks and in the `.py` files next to them); nothing else changes.

Kernels are ipykernel processes driven by nbclient. The robotic_rs kernel is the Python
running this script (it needs nbclient, ipykernel, and whatever the notebooks import,
e.g. matplotlib). The robotic kernel runs on a virtual display (Xvfb; its viewer needs
one) with `--robotic-python`; if that interpreter has no ipykernel, this script's
interpreter runs the kernel with the robotic interpreter's site-packages appended to
`sys.path`, so `robotic` comes from there and everything else from here.

A cell is
  same     both ran, and their text output (streams and results; rich displays are not
           compared) is equal once run-dependent text is masked (timings, build times, memory
           addresses, temporary and package paths, the extension modules' names in
           reprs (`robotic._robotic.X`, `robotic_rs._native.X`), the viewers' and the
           physics engines' own notices) and RAI's C++ log entries are dropped
           (`-- file.cpp:function:line(level) ...` with the lines an array in it
           continues on, its `== ERROR:` lines and stack dumps: traces of its
           implementation);
  close    both ran, the text agrees and every number is within the tolerance below;
  differs  both ran, the text or a number differs;
  fails    robotic ran it, robotic_rs raised (or timed out, or did not get to it);
  both-fail  both raised;
  ref-fails  robotic raised, robotic_rs ran it.
Numbers are close when |a − b| ≤ ATOL + RTOL·max(|a|, |b|); for the fields of a solver
report that measure the solver rather than the problem (time, evals, and the small
residuals eq/ineq/sos/err when both are below SOLVER_RESIDUAL), any values agree. That
matches the documented tolerances of the solvers (docs/behaviour.md §O4).

`--cache DIR` keeps each run's results as JSON; `--run robotic_rs` re-executes only that
package and takes the other from the cache (robotic's results do not change).
"""

from __future__ import annotations

import argparse
import atexit
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
from dataclasses import asdict, dataclass, field
from pathlib import Path

ATOL = 1e-3
RTOL = 1e-3
SOLVER_RESIDUAL = 1e-2

PACKAGES = ("robotic", "robotic_rs")
IMPORT_LINE = re.compile(r"^(\s*(?:import|from)\s+)robotic\b", re.MULTILINE)
NUMBER = re.compile(r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?|[-+]?(?:nan|inf)\b")
ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")
ADDRESS = re.compile(r"0x[0-9a-fA-F]+")
# Keys whose values depend on the machine or the run, not on the computation.
TIMING = re.compile(
    r"(\b(?:time|sec|ctrlTime|timeElapsed|elapsed|fps|duration|timing)\b['\"]?\s*[:=]\s*)"
    r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
)
# `ry.compiled()`: when the native module was built.
BUILD_TIME = re.compile(r"compile time: [A-Z][a-z]{2} [ \d]\d \d{4} \d{2}:\d{2}:\d{2}")
SOLVER_FREE = re.compile(r"\b(evals|time)\b['\"]?\s*:\s*$")
SOLVER_RESIDUALS = re.compile(r"\b(eq|ineq|sos|err)\b['\"]?\s*:\s*$")
# Lines about the display itself: robotic's font warning without fonts, our viewer's
# address; and our physics engine's description of its scene (robotic's engine logs its
# own, in RAI_LOG form).
DISPLAY_NOISE = re.compile(
    r"^(-- WARNING:RenderData\.cpp.*FreeType.*|-- robotic_rs viewer: .*|-- robotic_rs physics: .*)$", re.MULTILINE
)
# The extension module in reprs: `<robotic._robotic.Frame object at ...>`.
EXTENSION_MODULE = re.compile(r"\brobotic(?:_rs\._native|\._robotic)\.")
# RAI's C++ log: `-- file.cpp:function:line(level) ...`, `== ERROR:file.cpp:...`, its
# stack dumps. They trace RAI's implementation (its source files and line numbers), not
# results; robotic_rs does not imitate them.
RAI_LOG = re.compile(
    r"^(?:(?:--|==) (?:WARNING:|ERROR:)?[\w.-]+\.(?:cpp|h|hpp|ipp|cxx):.*|STACK\d+ .*|-- i_Physx\.cpp:.*)$",
    re.MULTILINE,
)


@dataclass
class Cell:
    index: int
    source: str
    status: str = "ok"  # ok | error | timeout
    error: str = ""
    text: str = ""


@dataclass
class Run:
    package: str
    notebook: str
    cells: list[Cell] = field(default_factory=list)


def start_display() -> tuple[subprocess.Popen | None, str]:
    """Starts a virtual X display for robotic's viewer (its kernels get DISPLAY; a kernel
    under `xvfb-run` would survive being killed, xvfb-run being its parent)."""
    if not shutil.which("Xvfb"):
        return None, os.environ.get("DISPLAY", "")
    for n in range(90, 140):
        if os.path.exists(f"/tmp/.X{n}-lock"):
            continue
        proc = subprocess.Popen(
            ["Xvfb", f":{n}", "-screen", "0", "1280x1024x24", "-nolisten", "tcp"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        )
        try:
            proc.wait(timeout=1.0)
        except subprocess.TimeoutExpired:
            return proc, f":{n}"
    return None, os.environ.get("DISPLAY", "")


def kernel_spec(package: str, robotic_python: str, spec_root: Path, display: str) -> str:
    """Writes a kernelspec for `package` under spec_root and returns its name."""
    name = f"ry-{package}"
    env: dict[str, str] = {}
    if package == "robotic_rs":
        argv = [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"]
    else:
        has_kernel = subprocess.run(
            [robotic_python, "-c", "import ipykernel"], capture_output=True
        ).returncode == 0
        if has_kernel:
            argv = [robotic_python, "-m", "ipykernel_launcher", "-f", "{connection_file}"]
        else:
            site = subprocess.run(
                [robotic_python, "-c", "import os, robotic; print(os.path.dirname(os.path.dirname(robotic.__file__)))"],
                capture_output=True, text=True, check=True,
            ).stdout.strip()
            boot = (
                f"import sys; sys.path.append({site!r}); "
                "from ipykernel import kernelapp; kernelapp.launch_new_instance()"
            )
            argv = [sys.executable, "-c", boot, "-f", "{connection_file}"]
        if display:
            env["DISPLAY"] = display
    spec_dir = spec_root / "kernels" / name
    spec_dir.mkdir(parents=True, exist_ok=True)
    spec = {"argv": argv, "env": env, "display_name": name, "language": "python", "interrupt_mode": "message"}
    (spec_dir / "kernel.json").write_text(json.dumps(spec))
    return name


def prepare_copy(src: Path, dst: Path, package: str) -> None:
    shutil.copytree(src, dst, symlinks=True, ignore=shutil.ignore_patterns(".git"))
    if package != "robotic_rs":
        return
    for path in list(dst.rglob("*.ipynb")) + list(dst.rglob("*.py")):
        text = path.read_text(encoding="utf-8", errors="replace")
        if path.suffix == ".ipynb":
            nb = json.loads(text)
            for cell in nb.get("cells", []):
                if cell.get("cell_type") == "code":
                    src_text = "".join(cell["source"]) if isinstance(cell["source"], list) else cell["source"]
                    cell["source"] = IMPORT_LINE.sub(r"\1robotic_rs", src_text)
            path.write_text(json.dumps(nb), encoding="utf-8")
        else:
            path.write_text(IMPORT_LINE.sub(r"\1robotic_rs", text), encoding="utf-8")


def cell_text(outputs) -> str:
    parts = []
    for out in outputs:
        kind = out.get("output_type")
        if kind == "stream":
            parts.append(out.get("text", ""))
        elif kind == "execute_result":
            parts.append(out.get("data", {}).get("text/plain", "") + "\n")
    return "".join(parts)


def run_notebook(path: Path, package: str, kernel: str, timeout: int, env: dict) -> Run:
    """Executes the code cells in order in one kernel. A cell that raises is recorded and
    the run goes on (as a user would); a cell that does not finish within `timeout`
    seconds ends the run: the kernel is killed (C++ code does not always honour an
    interrupt) and the remaining cells count as not run."""
    import nbclient
    import nbformat
    from nbclient.exceptions import CellTimeoutError, DeadKernelError
    from nbclient.util import run_sync

    nb = nbformat.read(path, as_version=4)
    run = Run(package, path.name)
    client = nbclient.NotebookClient(
        nb, timeout=timeout, kernel_name=kernel, allow_errors=True,
        interrupt_on_timeout=False, resources={"metadata": {"path": str(path.parent)}},
    )
    old_env = dict(os.environ)
    os.environ.update(env)
    stopped = ""
    try:
        client.reset_execution_trackers()
        with client.setup_kernel(cleanup_kc=True):
            for index, nbcell in enumerate(nb.cells):
                if nbcell.cell_type != "code":
                    continue
                cell = Cell(index, nbcell.source)
                if stopped:
                    cell.status, cell.error = "error", stopped
                    run.cells.append(cell)
                    continue
                try:
                    client.execute_cell(nbcell, index)
                except CellTimeoutError:
                    cell.status, cell.error = "timeout", f"no result within {timeout} s"
                    stopped = f"not run: cell {index} timed out"
                except DeadKernelError as e:
                    cell.status, cell.error = "error", f"kernel died: {e}"
                    stopped = f"not run: the kernel died in cell {index}"
                for out in nbcell.get("outputs", []):
                    if out.get("output_type") == "error" and cell.status == "ok":
                        cell.status = "error"
                        cell.error = f"{out.get('ename')}: {out.get('evalue')}"
                cell.text = cell_text(nbcell.get("outputs", []))
                run.cells.append(cell)
                if stopped and client.km is not None:
                    run_sync(client.km.shutdown_kernel)(now=True)
                    break
    except Exception as e:  # a kernel that does not start or cannot be stopped cleanly
        if not run.cells:
            run.cells.append(Cell(-1, "", "error", f"notebook did not run: {type(e).__name__}: {e}"))
    finally:
        os.environ.clear()
        os.environ.update(old_env)
    seen = {c.index for c in run.cells}
    for index, nbcell in enumerate(nb.cells):
        if nbcell.cell_type == "code" and index not in seen and run.cells and run.cells[0].index >= 0:
            run.cells.append(Cell(index, nbcell.source, "error", stopped or "not run"))
    return run


def normalize(text: str, roots: list[str]) -> str:
    text = ANSI.sub("", text)
    text = DISPLAY_NOISE.sub("", text)
    text = drop_rai_log(text)
    text = EXTENSION_MODULE.sub("ry.", text)
    for root in roots:
        text = text.replace(root, "<dir>")
    text = re.sub(r"\S*/rai-robotModels/", "<raiPath>/", text)
    text = ADDRESS.sub("0x…", text)
    text = TIMING.sub(r"\1<t>", text)
    text = BUILD_TIME.sub("compile time: <t>", text)
    return "\n".join(line.rstrip() for line in text.strip().splitlines() if line.strip())


def drop_rai_log(text: str) -> str:
    """Drops RAI's log entries; an entry whose array breaks over lines (`limits: [-2.8,`
    then ` 2.8] and mass 0.58`) takes its continuation lines with it, up to the line that
    closes its brackets."""
    out, open_brackets = [], 0
    for line in text.split("\n"):
        if open_brackets > 0:
            open_brackets += line.count("[") - line.count("]")
            continue
        if RAI_LOG.fullmatch(line):
            open_brackets = max(0, line.count("[") - line.count("]"))
            continue
        out.append(line)
    return "\n".join(out)


def split_numbers(text: str) -> tuple[list[str], list[float]]:
    pieces, numbers, last = [], [], 0
    for m in NUMBER.finditer(text):
        pieces.append(text[last:m.start()])
        numbers.append(float(m.group()))
        last = m.end()
    pieces.append(text[last:])
    return pieces, numbers


def numbers_close(text_a: str, text_b: str) -> bool:
    pieces_a, nums_a = split_numbers(text_a)
    pieces_b, nums_b = split_numbers(text_b)
    if len(nums_a) != len(nums_b) or [p.strip() for p in pieces_a] != [p.strip() for p in pieces_b]:
        return False
    for i, (a, b) in enumerate(zip(nums_a, nums_b)):
        before = pieces_a[i]
        if SOLVER_FREE.search(before):
            continue
        if SOLVER_RESIDUALS.search(before) and abs(a) <= SOLVER_RESIDUAL and abs(b) <= SOLVER_RESIDUAL:
            continue
        if math.isnan(a) and math.isnan(b):
            continue
        if not abs(a - b) <= ATOL + RTOL * max(abs(a), abs(b)):
            return False
    return True


def compare(ref: Cell, ours: Cell, roots: list[str]) -> tuple[str, str]:
    if ref.status != "ok" and ours.status != "ok":
        return "both-fail", f"robotic: {ref.error[:80]} | robotic_rs: {ours.error[:80]}"
    if ref.status != "ok":
        return "ref-fails", ref.error[:120]
    if ours.status != "ok":
        return "fails", ours.error[:160]
    a, b = normalize(ref.text, roots), normalize(ours.text, roots)
    if a == b:
        return "same", ""
    if numbers_close(a, b):
        return "close", ""
    for la, lb in zip(a.splitlines() + [""] * 999, b.splitlines() + [""] * 999):
        if la != lb:
            return "differs", f"robotic: {la[:70]!r} | robotic_rs: {lb[:70]!r}"
    return "differs", ""


LETTER = {"same": "=", "close": "~", "differs": "D", "fails": "F", "both-fail": "x", "ref-fails": "r"}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dir", type=Path, help="directory holding the notebooks")
    ap.add_argument("--robotic-python", default="/opt/rai-venv/bin/python",
                    help="interpreter with robotic installed (default: %(default)s)")
    ap.add_argument("--only", default="", help="comma-separated notebook names (without .ipynb)")
    ap.add_argument("--timeout", type=int, default=300, help="seconds per cell")
    ap.add_argument("--cache", type=Path, help="keep results here; with --run, reuse the other package's")
    ap.add_argument("--run", default=",".join(PACKAGES), help="packages to execute (others from --cache)")
    ap.add_argument("--cells", action="store_true", help="list every cell that is not 'same'")
    ap.add_argument("--json", type=Path, help="write the per-cell table as JSON")
    args = ap.parse_args()

    notebooks = sorted(p for p in args.dir.glob("*.ipynb"))
    if args.only:
        wanted = {n.removesuffix(".ipynb") for n in args.only.split(",")}
        notebooks = [p for p in notebooks if p.stem in wanted]
    if not notebooks:
        print(f"no notebooks in {args.dir}", file=sys.stderr)
        return 2
    to_run = set(args.run.split(","))

    work = Path(tempfile.mkdtemp(prefix="ry-notebooks-"))
    xvfb, display = start_display() if "robotic" in to_run else (None, "")
    if xvfb is not None:
        atexit.register(xvfb.terminate)
    spec_root = work / "jupyter"
    env = {
        "JUPYTER_PATH": str(spec_root),
        "MPLBACKEND": "Agg",
        "PYDEVD_DISABLE_FILE_VALIDATION": "1",
    }
    runs: dict[str, dict[str, Run]] = {p: {} for p in PACKAGES}
    roots = []
    for package in PACKAGES:
        if package not in to_run:
            for nb in notebooks:
                cached = args.cache / package / f"{nb.stem}.json" if args.cache else None
                if not cached or not cached.exists():
                    print(f"no cached {package} result for {nb.name}", file=sys.stderr)
                    return 2
                data = json.loads(cached.read_text())
                runs[package][nb.name] = Run(data["package"], data["notebook"], [Cell(**c) for c in data["cells"]])
                roots.extend(data.get("roots", []))
            continue
        copy = work / package
        prepare_copy(args.dir, copy, package)
        roots.append(str(copy))
        kernel = kernel_spec(package, args.robotic_python, spec_root, display)
        for nb in notebooks:
            print(f"[{package}] {nb.name} ...", file=sys.stderr, flush=True)
            run = run_notebook(copy / nb.name, package, kernel, args.timeout, env)
            runs[package][nb.name] = run
            if args.cache:
                out = args.cache / package / f"{nb.stem}.json"
                out.parent.mkdir(parents=True, exist_ok=True)
                out.write_text(json.dumps({**asdict(run), "roots": [str(copy)]}, indent=1))

    totals = dict.fromkeys(LETTER, 0)
    table = []
    print(f"\n{'notebook':<28} cells  same close differs fails both-fail ref-fails   per cell")
    for nb in notebooks:
        ref = {c.index: c for c in runs["robotic"][nb.name].cells}
        ours = {c.index: c for c in runs["robotic_rs"][nb.name].cells}
        counts = dict.fromkeys(LETTER, 0)
        letters, details = [], []
        for index in sorted(set(ref) | set(ours)):
            r = ref.get(index, Cell(index, "", "error", "not run"))
            o = ours.get(index, Cell(index, "", "error", "not run"))
            status, detail = compare(r, o, roots)
            counts[status] += 1
            letters.append(LETTER[status])
            table.append({"notebook": nb.stem, "cell": index, "status": status, "detail": detail})
            if status != "same":
                details.append((index, status, detail, (r.source or o.source).strip().splitlines()[:1]))
        for k in totals:
            totals[k] += counts[k]
        n = sum(counts.values())
        print(f"{nb.stem:<28} {n:>5} {counts['same']:>5} {counts['close']:>5} {counts['differs']:>7} "
              f"{counts['fails']:>5} {counts['both-fail']:>9} {counts['ref-fails']:>9}   {''.join(letters)}")
        if args.cells:
            for index, status, detail, first in details:
                print(f"    [{index}] {status:<9} {first[0][:50] if first else ''!r}  {detail}")
    n = sum(totals.values())
    print(f"{'total':<28} {n:>5} {totals['same']:>5} {totals['close']:>5} {totals['differs']:>7} "
          f"{totals['fails']:>5} {totals['both-fail']:>9} {totals['ref-fails']:>9}")
    print("per cell: = same, ~ close, D differs, F fails on robotic_rs, x both fail, r only robotic fails")
    if args.json:
        args.json.write_text(json.dumps(table, indent=1))
    shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
