"""The optimizer problem corpus (benches/corpus/), robotic_rs side by side with robotic 0.4.2.

Usage:

    python benches/bench_corpus.py                       # both packages, every class
    python benches/bench_corpus.py --quick               # a quarter of each class
    python benches/bench_corpus.py --classes grasp_box,ik
    python benches/bench_corpus.py --only robotic_rs     # robotic_rs live, robotic from the recorded file
    python benches/bench_corpus.py --problems all        # per-problem table of every problem (default: failing ones)
    python benches/bench_corpus.py --json out.json       # also save the raw records
    python benches/bench_corpus.py --load out.json --markdown   # the tables of a saved run
    /opt/rai-venv/bin/python benches/bench_corpus.py --only robotic --record benches/corpus/reference_robotic.json

Both packages run the same calls (the problem classes take the module object `ry`), each in
its own worker subprocess and interpreter (robotic lives in its own venv, found at
/opt/rai-venv/bin/python unless `--python-robotic` says otherwise).  A worker runs one class;
the classes alternate between the packages so that load on the machine hits both alike.  A
problem that raises is recorded as an error (n/a) and the class goes on; a worker that dies
(RAI aborts the process on some inputs) is restarted after the problem it died on.

Per problem and package the record holds the build and solve wall times, evaluations, eq,
ineq, sos, the package's own `feasible` flag, robotic's rule (eq < 0.1 and ineq < 0.1), the
geometric measures re-computed from the returned path and their verdict, and whether the
package's flag agrees with that verdict.  One judge measures both packages' paths: the
workers return them (frame poses per slice), and robotic_rs's collision engine, whose
penetration depths are exact for these convex shapes, re-measures robotic's (robotic's own
report of a deep penetration between rounded boxes can be a fraction of the true depth; its
own measure stays in the record as geom_own; `--judge own` keeps each package's own).

The class table: feas = feasible by robotic's rule, flag = the package's own flag, geom =
geometrically feasible, agree = flag == geom, time = median build + solve wall time (build:
median of the build alone: KOMO construction and objectives, or updateRootObjects), evals =
median evaluations, >2x ev = problems where robotic_rs needs more than twice robotic's
evaluations, n/a = problems a package could not run.  The checks are issue 11's targets:

* feas: robotic_rs feasible (robotic's rule) at least as often as robotic;
* time: median build + solve time at most 1/2 of robotic's;
* evals: no problem takes more than 2x robotic's evaluations (count of those that do);
* infeas: every truly infeasible problem ends with feasible = False within 3x robotic's evals;
* agree: robotic_rs's own flag agrees with the geometry on every problem.
"""

import argparse
import atexit
import json
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import corpus
from corpus import common

MODULES = ["robotic_rs", "robotic"]
# Where robotic 0.4.2 is installed (tests/reference/README.md): $RY_REFERENCE_PYTHON, else the
# reference venv that README sets up.
REFERENCE_VENV_PYTHON = os.environ.get("RY_REFERENCE_PYTHON", "/opt/rai-venv/bin/python")
REFERENCE_FILE = os.path.join(HERE, "corpus", "reference_robotic.json")
REPO_VENV_PYTHON = os.path.join(os.path.dirname(HERE), ".venv", "bin", "python")


# --------------------------------------------------------------------------
# worker: one module, one class, from spec index `start` on


def worker(module, cls, quick, out_path, start, paths_path):
    """Solve the class's problems from index `start` on; records go to out_path (rewritten after
    each solve), the returned paths to paths_path (appended, one JSON line per solve)."""
    import importlib

    import numpy as np

    results = {"module": module, "class": cls, "records": {}, "errors": {}, "running": None}
    scratch = tempfile.mkdtemp(prefix="corpus_cwd_")  # RAI writes z.log.global into the cwd
    atexit.register(shutil.rmtree, scratch, True)
    os.chdir(scratch)
    try:
        ry = importlib.import_module(module)
    except Exception as e:
        results["import_error"] = f"{type(e).__name__}: {e}"
        _dump(results, out_path)
        return
    results["version"] = _version(ry)
    specs = corpus.specs(cls, quick)
    _make, solve, check = corpus.CLASSES[cls]
    with open(paths_path, "a") as paths_file:
        for i in range(start, len(specs)):
            spec = specs[i]
            results["running"] = i
            _dump(results, out_path)

            def emit(iid, rec, komo, _spec=spec):
                rec["spec"] = _spec["id"]
                rec["spec_hash"] = corpus.spec_hash(_spec)
                X, q = common.path_arrays(komo)
                try:
                    geom, tols = check(ry, _spec, rec, X, q)
                    common.judge(rec, geom, tols)
                    rec["judge"] = module
                except Exception as e:
                    rec["geom_error"] = f"{type(e).__name__}: {' '.join(str(e).split())[:300]}"
                results["records"][iid] = rec
                paths_file.write(json.dumps({"iid": iid, "X": np.round(X, 12).tolist(), "q": q.tolist()}) + "\n")
                paths_file.flush()
                _dump(results, out_path)

            try:
                solve(ry, spec, emit)
            except Exception as e:
                msg = " ".join(str(e).split())
                results["errors"][spec["id"]] = f"{type(e).__name__}: {msg[:300]}"
    results["running"] = None
    _dump(results, out_path)


def judge_worker(module, cls, records_path, paths_path, out_path):
    """Re-measure other solves' paths with this module's collision engine."""
    import importlib

    scratch = tempfile.mkdtemp(prefix="corpus_cwd_")
    atexit.register(shutil.rmtree, scratch, True)
    os.chdir(scratch)
    ry = importlib.import_module(module)
    with open(records_path) as f:
        records = json.load(f)
    specs = {s["id"]: s for s in corpus.specs(cls)}
    check = corpus.CLASSES[cls][2]
    out = {}
    with open(paths_path) as f:
        for line in f:
            p = json.loads(line)
            rec = records.get(p["iid"])
            if rec is None:
                continue
            try:
                geom, tols = check(ry, specs[rec["spec"]], rec, p["X"], p["q"])
                out[p["iid"]] = {
                    "geom": common.judge(dict(rec), geom, tols)["geom"],
                    "geom_ok": common.verdict(geom, tols),
                }
            except Exception as e:
                out[p["iid"]] = {"error": f"{type(e).__name__}: {' '.join(str(e).split())[:300]}"}
    _dump(out, out_path)


def _version(ry):
    for attr in ("__version__", "version"):
        v = getattr(ry, attr, None)
        if callable(v):
            try:
                return str(v())
            except Exception:
                continue
        if v is not None:
            return str(v)
    return "?"


def _dump(results, path):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(results, f)
    os.replace(tmp, path)


# --------------------------------------------------------------------------
# parent: interpreters, workers


def can_import(python, module):
    try:
        r = subprocess.run(
            [python, "-c", f"import {module}"], check=False, capture_output=True, timeout=120, cwd=tempfile.gettempdir()
        )
    except (OSError, subprocess.TimeoutExpired):
        return False
    return r.returncode == 0


def pick_python(module, explicit, fallback=None):
    candidates = [explicit] if explicit else [sys.executable]
    if not explicit and module == "robotic":
        candidates.append(REFERENCE_VENV_PYTHON)
    if not explicit and fallback:
        candidates.append(fallback)
    for py in candidates:
        if py and os.path.exists(py) and can_import(py, module):
            return py
    return None


def run_class(python, module, cls, quick, paths_path):
    """All problems of a class on one module; after a native crash, go on after the problem.
    The returned paths are appended to paths_path."""
    merged = {"records": {}, "errors": {}}
    specs = corpus.specs(cls, quick)
    start = 0
    while start < len(specs):
        fd, out = tempfile.mkstemp(prefix=f"corpus_{module}_", suffix=".json")
        os.close(fd)
        cmd = [python, os.path.abspath(__file__), "--worker", module, "--cls", cls, "--out", out, "--start", str(start)]
        cmd += ["--paths", paths_path]
        if quick:
            cmd.append("--quick")
        proc = subprocess.run(cmd, check=False, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        try:
            with open(out) as f:
                res = json.load(f)
        except (OSError, json.JSONDecodeError):
            res = {"records": {}, "errors": {}, "running": start}
        finally:
            for p in (out, out + ".tmp"):
                if os.path.exists(p):
                    os.remove(p)
        for key in ("version", "import_error"):
            if key in res:
                merged[key] = res[key]
        merged["records"].update(res["records"])
        merged["errors"].update(res["errors"])
        if "import_error" in res or proc.returncode == 0:
            break
        crashed = res.get("running")
        if crashed is None:
            break
        tail = [ln for ln in proc.stderr.splitlines() if ln.strip() and not ln.startswith("STACK")]
        merged["errors"][specs[crashed]["id"]] = f"worker died (rc {proc.returncode}): {tail[-1][:200] if tail else ''}"
        start = crashed + 1
    return merged


def run_judge(python, cls, merged, paths_path):
    """Replace the records' geometry by robotic_rs's measure of the same paths (the solving
    package's own measure stays as geom_own)."""
    fd, rec_path = tempfile.mkstemp(prefix="corpus_judge_", suffix=".json")
    os.close(fd)
    out = rec_path + ".out"
    try:
        with open(rec_path, "w") as f:
            json.dump(merged["records"], f)
        cmd = [python, os.path.abspath(__file__), "--judge", "robotic_rs", "--cls", cls]
        cmd += ["--records", rec_path, "--paths", paths_path, "--out", out]
        proc = subprocess.run(cmd, check=False, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if proc.returncode != 0 or not os.path.exists(out):
            tail = [ln for ln in proc.stderr.splitlines() if ln.strip()]
            print(f"  {cls}: the judge failed (rc {proc.returncode}): {tail[-1][:200] if tail else ''}")
            return
        with open(out) as f:
            judged = json.load(f)
    finally:
        for p in (rec_path, out, out + ".tmp"):
            if os.path.exists(p):
                os.remove(p)
    for iid, j in judged.items():
        rec = merged["records"][iid]
        if "error" in j:
            rec["judge_error"] = j["error"]
            continue
        if "geom" in rec:
            rec["geom_own"], rec["geom_own_ok"] = rec["geom"], rec["geom_ok"]
        rec["geom"], rec["geom_ok"] = j["geom"], bool(j["geom_ok"])
        rec["agree"] = bool(rec["feasible"] == rec["geom_ok"])
        rec["judge"] = "robotic_rs"


# --------------------------------------------------------------------------
# tables


def median(xs):
    s = sorted(x for x in xs if x is not None)
    n = len(s)
    if n == 0:
        return None
    return s[n // 2] if n % 2 else 0.5 * (s[n // 2 - 1] + s[n // 2])


def fmt_time(t):
    if t is None:
        return "n/a"
    if t < 1e-3:
        return f"{t * 1e6:.0f}us"
    if t < 1.0:
        return f"{t * 1e3:.2f}ms"
    return f"{t:.2f}s"


def rate(recs, key):
    vals = [bool(r.get(key)) if r is not None and "evals" in r else False for r in recs]
    return sum(vals) / len(vals) if vals else None


def pct(r):
    return "n/a" if r is None else f"{100 * r:.0f}%"


def total_time(r):
    if r is None or "solve_s" not in r:
        return None
    return r["solve_s"] + r.get("build_s", 0.0)


def class_summary(cls, rs, rai):
    """rs, rai: {iid: record} (missing or errored instances count as failures)."""
    ids = sorted(set(rs) | set(rai))
    a = [rs.get(i) for i in ids]
    b = [rai.get(i) for i in ids]
    s = {"class": cls, "n": len(ids)}
    for tag, recs in (("rs", a), ("rai", b)):
        s[f"rule_{tag}"] = rate(recs, "rai_rule")
        s[f"flag_{tag}"] = rate(recs, "feasible")
        s[f"geom_{tag}"] = rate(recs, "geom_ok")
        s[f"agree_{tag}"] = rate(recs, "agree")
        s[f"time_{tag}"] = median([total_time(r) for r in recs])
        s[f"build_{tag}"] = median([r.get("build_s") for r in recs if r])
        s[f"evals_{tag}"] = median([r.get("evals") for r in recs if r])
        s[f"na_{tag}"] = sum(1 for r in recs if r is None or "evals" not in r)
    both = [(x, y) for x, y in zip(a, b) if x and y and "evals" in x and "evals" in y]
    s["evals_over"] = sum(1 for x, y in both if x["evals"] > 2 * y["evals"])
    inf = [(x, y) for x, y in zip(a, b) if (x or y or {}).get("expect") is False]
    s["infeas_n"] = len(inf)
    s["infeas_bad"] = sum(
        1
        for x, y in inf
        if not (
            x and "evals" in x and not x["feasible"] and (not y or "evals" not in y or x["evals"] <= 3 * y["evals"])
        )
    )
    if s["time_rs"] and s["time_rai"]:
        s["time_ratio"] = s["time_rs"] / s["time_rai"]
    if s["evals_rs"] and s["evals_rai"]:
        s["evals_ratio"] = s["evals_rs"] / s["evals_rai"]
    checks = {}
    if s["rule_rs"] is not None and s["rule_rai"] is not None:
        checks["feas"] = s["rule_rs"] >= s["rule_rai"]
    if "time_ratio" in s:
        checks["time"] = s["time_ratio"] <= 0.5
    checks["evals"] = s["evals_over"] == 0
    if s["infeas_n"]:
        checks["infeas"] = s["infeas_bad"] == 0
    checks["agree"] = s["agree_rs"] == 1.0
    s["checks"] = checks if rs and rai else {}
    return s


def print_class_table(summaries, markdown=False):
    cols = [
        ("class", lambda s: s["class"]),
        ("n", lambda s: str(s["n"])),
        ("feas rs/rai", lambda s: f"{pct(s['rule_rs'])}/{pct(s['rule_rai'])}"),
        ("flag rs/rai", lambda s: f"{pct(s['flag_rs'])}/{pct(s['flag_rai'])}"),
        ("geom rs/rai", lambda s: f"{pct(s['geom_rs'])}/{pct(s['geom_rai'])}"),
        ("agree rs/rai", lambda s: f"{pct(s['agree_rs'])}/{pct(s['agree_rai'])}"),
        ("time rs", lambda s: fmt_time(s["time_rs"])),
        ("time rai", lambda s: fmt_time(s["time_rai"])),
        ("t rs/rai", lambda s: f"{s['time_ratio']:.2f}" if "time_ratio" in s else "n/a"),
        ("build rs/rai", lambda s: f"{fmt_time(s['build_rs'])}/{fmt_time(s['build_rai'])}"),
        ("evals rs/rai", lambda s: f"{s['evals_rs'] or 'n/a'}/{s['evals_rai'] or 'n/a'}"),
        (">2x ev", lambda s: str(s["evals_over"])),
        ("n/a rs/rai", lambda s: f"{s['na_rs']}/{s['na_rai']}"),
        ("checks", lambda s: " ".join(f"{k}:{'ok' if v else 'MISS'}" for k, v in s["checks"].items())),
    ]
    rows = [[fn(s) for _, fn in cols] for s in summaries]
    heads = [h for h, _ in cols]
    if markdown:
        print("| " + " | ".join(heads) + " |")
        print("|" + "|".join("---" for _ in heads) + "|")
        for r in rows:
            print("| " + " | ".join(r) + " |")
        return
    widths = [max(len(h), *(len(r[i]) for r in rows)) if rows else len(h) for i, h in enumerate(heads)]
    line = "  ".join(h.ljust(w) if i == 0 else h.rjust(w) for i, (h, w) in enumerate(zip(heads, widths)))
    print(line)
    print("-" * len(line))
    for r in rows:
        print("  ".join(c.ljust(w) if i == 0 else c.rjust(w) for i, (c, w) in enumerate(zip(r, widths))))


def problem_failures(x, y):
    """Why a problem is listed in the failing table (empty: it meets the targets)."""
    why = []
    if x is None or "evals" not in x:
        return ["rs n/a"]
    ok_y = y is not None and "evals" in y
    if ok_y and y["rai_rule"] and not x["rai_rule"]:
        why.append("rs infeasible where rai is feasible")
    if ok_y and x["evals"] > 2 * y["evals"]:
        why.append("evals > 2x")
    if not x.get("agree", True):
        why.append("flag != geometry")
    if x.get("expect") is False and x["feasible"]:
        why.append("infeasible reported feasible")
    return why


def print_problem_table(cls, rs, rai, errors_rs, errors_rai, only_failing):
    ids = sorted(set(rs) | set(rai))
    rows = []
    for i in ids:
        x, y = rs.get(i), rai.get(i)
        why = problem_failures(x, y)
        if only_failing and not why:
            continue

        def cell(r):
            if r is None or "evals" not in r:
                return "n/a"
            g = r.get("geom", {})
            return (
                f"{r['evals']:>4} {fmt_time(total_time(r)):>8} eq {r['eq']:.2g} in {r['ineq']:.2g} "
                f"{'F' if r['feasible'] else '-'}{'R' if r['rai_rule'] else '-'}{'G' if r['geom_ok'] else '-'} "
                f"pos {g.get('pos', float('nan')):.2g} pen {g.get('pen', float('nan')):.2g}"
            )

        rows.append(f"  {cls}/{i:<16} rs: {cell(x):<62} rai: {cell(y):<62} {'; '.join(why)}")
    for sid, e in sorted(errors_rs.items()):
        rows.append(f"  {cls}/{sid:<16} rs: n/a -- {e}")
    for sid, e in sorted(errors_rai.items()):
        rows.append(f"  {cls}/{sid:<16} rai: n/a -- {e}")
    return rows


def load_reference(path):
    with open(path) as f:
        return json.load(f)


def print_tables(results, classes, args):
    """The class table, versions, and the per-problem table; returns the class summaries."""
    shown = [m for m in MODULES if any(results[m].get(c, {}).get("records") for c in classes)]
    print()
    summaries = []
    for cls in classes:
        rs = results["robotic_rs"].get(cls, {"records": {}})["records"]
        rai = results["robotic"].get(cls, {"records": {}})["records"]
        summaries.append(class_summary(cls, rs, rai))
    print_class_table(summaries, args.markdown)
    for m in MODULES:
        vs = {results[m][c].get("version") for c in classes if c in results[m] and results[m][c].get("version")}
        if vs:
            print(f"{m}: version {', '.join(sorted(vs))}")
    if args.problems != "none" and "robotic_rs" in shown:
        print(
            "\nproblems"
            + (" failing a target (F own flag, R robotic's rule, G geometry)" if args.problems == "failing" else "")
        )
        for cls in classes:
            rs = results["robotic_rs"].get(cls, {"records": {}, "errors": {}})
            rai = results["robotic"].get(cls, {"records": {}, "errors": {}})
            for row in print_problem_table(
                cls,
                rs["records"],
                rai["records"],
                rs.get("errors", {}),
                rai.get("errors", {}),
                args.problems == "failing",
            ):
                print(row)
    return summaries


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument(
        "--only", choices=MODULES, help="run one package live (robotic_rs: compare with the recorded robotic file)"
    )
    ap.add_argument("--quick", action="store_true", help="a quarter of the problems of each class")
    ap.add_argument("--classes", help="comma-separated class names (default: all): " + ",".join(corpus.CLASSES))
    ap.add_argument("--json", help="write the raw records to this file")
    ap.add_argument("--load", help="print the tables of a run saved with --json (runs nothing)")
    ap.add_argument("--record", help="with --only robotic: write the reference file here")
    ap.add_argument("--reference", default=REFERENCE_FILE, help="the recorded robotic results (for --only robotic_rs)")
    ap.add_argument("--problems", choices=["failing", "all", "none"], default="failing", help="per-problem table")
    ap.add_argument("--markdown", action="store_true", help="print the class table as markdown")
    ap.add_argument("--python-robotic", help="interpreter that can import robotic")
    ap.add_argument("--python-robotic_rs", dest="python_robotic_rs", help="interpreter that can import robotic_rs")
    ap.add_argument(
        "--judge",
        choices=["robotic_rs", "own"],
        default="robotic_rs",
        help="whose collision engine measures the geometry of robotic's paths (default robotic_rs: exact depths)",
    )
    ap.add_argument(
        "--rs-options",
        help="robotic_rs only: NLP_Solver options as key=value,... (e.g. method=AugmentedLag,restarts=0)",
    )
    ap.add_argument("--worker", choices=MODULES, help=argparse.SUPPRESS)
    ap.add_argument("--paths", help=argparse.SUPPRESS)
    ap.add_argument("--records", help=argparse.SUPPRESS)
    ap.add_argument("--cls", help=argparse.SUPPRESS)
    ap.add_argument("--out", help=argparse.SUPPRESS)
    ap.add_argument("--start", type=int, default=0, help=argparse.SUPPRESS)
    args = ap.parse_args()

    if args.worker:
        worker(args.worker, args.cls, args.quick, args.out, args.start, args.paths)
        return
    if args.records:
        judge_worker(args.judge, args.cls, args.records, args.paths, args.out)
        return

    if args.rs_options:
        os.environ["RY_CORPUS_RS_OPTIONS"] = args.rs_options
    if args.record and (args.only != "robotic" or args.quick):
        ap.error("--record needs --only robotic and the full corpus (no --quick)")
    classes = [c.strip() for c in args.classes.split(",")] if args.classes else list(corpus.CLASSES)
    for c in classes:
        if c not in corpus.CLASSES:
            ap.error(f"unknown class {c!r}; classes: {', '.join(corpus.CLASSES)}")
    if args.load:  # tables of a saved run
        with open(args.load) as f:
            results = json.load(f)["results"]
        classes = [c for c in classes if any(c in results[m] for m in MODULES)]
        print_tables(results, classes, args)
        return
    live = [args.only] if args.only else MODULES
    pythons = {}
    for m in live:
        explicit = args.python_robotic if m == "robotic" else args.python_robotic_rs
        py = pick_python(m, explicit)
        if py is None:
            print(f"{m}: not importable (tried {explicit or sys.executable})", file=sys.stderr)
            sys.exit(2)
        pythons[m] = py
        print(f"{m}: {py}", flush=True)
    judge_py = None
    if args.judge == "robotic_rs" and "robotic" in live:
        judge_py = pythons.get("robotic_rs") or pick_python("robotic_rs", args.python_robotic_rs, REPO_VENV_PYTHON)
        print(
            f"geometry judge: robotic_rs ({judge_py})" if judge_py else "geometry judge: none found, each package's own"
        )

    reference = None
    if args.only == "robotic_rs":
        if os.path.exists(args.reference):
            reference = load_reference(args.reference)
            print(
                f"robotic: recorded results from {os.path.relpath(args.reference)} ({reference['generator'].get('robotic', '?')})"
            )
        else:
            print(f"robotic: no recorded file at {args.reference}; robotic_rs alone")

    results = {m: {} for m in MODULES}
    t_start = time.perf_counter()
    for cls in classes:
        for m in live:
            t0 = time.perf_counter()
            fd, paths_path = tempfile.mkstemp(prefix=f"corpus_paths_{m}_", suffix=".jsonl")
            os.close(fd)
            try:
                results[m][cls] = run_class(pythons[m], m, cls, args.quick, paths_path)
                if m == "robotic" and judge_py:
                    run_judge(judge_py, cls, results[m][cls], paths_path)
            finally:
                os.remove(paths_path)
            n = len(results[m][cls]["records"])
            print(
                f"  {cls:<16} {m:<11} {n:>4} solves, {len(results[m][cls]['errors'])} errors, {time.perf_counter() - t0:.1f} s",
                flush=True,
            )
        if reference is not None:
            ref = reference["classes"].get(cls, {"records": {}, "errors": {}})
            hashes = {s["id"]: corpus.spec_hash(s) for s in corpus.specs(cls, args.quick)}
            keep = {k: v for k, v in ref["records"].items() if hashes.get(v.get("spec")) == v.get("spec_hash")}
            stale = sum(1 for v in ref["records"].values() if v.get("spec") in hashes) - len(keep)
            if stale:
                print(
                    f"  {cls}: {stale} recorded robotic results are for other problems (the corpus changed): re-record"
                )
            errors = {k: v for k, v in ref["errors"].items() if k in hashes}
            results["robotic"][cls] = {"records": keep, "errors": errors}
    print(f"total {time.perf_counter() - t_start:.0f} s")

    if args.record:
        import numpy

        out = {"classes": {}}
        if os.path.exists(args.record):  # re-recording some classes keeps the others
            out = load_reference(args.record)
        out["generator"] = {
            "script": "benches/bench_corpus.py --only robotic --record",
            "robotic": results["robotic"][classes[0]].get("version", "?"),
            "numpy": numpy.__version__,
            "python": platform.python_version(),
        }
        out["description"] = (
            "robotic's per-problem results on the corpus of benches/corpus/ (see its module docs); "
            "times are wall-clock seconds on the machine that recorded them, everything else is deterministic."
        )
        for c in classes:
            out["classes"][c] = {"records": results["robotic"][c]["records"], "errors": results["robotic"][c]["errors"]}
        with open(args.record, "w") as f:
            json.dump(out, f, indent=0, sort_keys=True)
            f.write("\n")
        print(f"recorded {args.record}")

    summaries = print_tables(results, classes, args)
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"results": results, "summaries": summaries}, f, indent=1)


if __name__ == "__main__":
    main()
