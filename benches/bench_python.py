"""Side-by-side benchmark of `robotic_rs` against the reference `robotic` (RAI 0.4.2).

Usage:

    python benches/bench_python.py                    # both modules, full repetitions
    python benches/bench_python.py --quick            # few repetitions
    python benches/bench_python.py --only robotic     # one module
    python benches/bench_python.py --json out.json    # also save the raw numbers
    python benches/bench_python.py --cases chain,tutorial   # only cases whose name contains one of these

Every case is a function of the module object `ry`, so both packages run
exactly the same calls (their APIs are identical by design).  Each module runs
in its own worker subprocess: the two packages usually live in different
virtual environments, and a native crash (RAI terminates the process on some
inputs) only loses that module's remaining cases.  The interpreter for a module
is the first of: the `--python-<module>` option, this interpreter, and for
`robotic` the reference venv `/opt/rai-venv/bin/python`, that can import it.

A case that a module cannot run (missing call, exception) prints `n/a` and the
exception; the other cases go on.  Times are medians of wall-clock time
(`time.perf_counter`); the ratio column is robotic_rs / robotic (< 1 means
robotic_rs is faster), `target` the project's goal for that ratio, `succ` the
success rates of the cases that have one (IK: feasible and within 5 mm; KOMO:
feasible), `check` whether the ratio meets the goal with at least robotic's
success rate, and `evals` the median solver evaluations (robotic_rs/robotic).

Inputs are deterministic: random joint vectors come from
`numpy.random.default_rng` with fixed seeds, and reachable IK targets are the
gripper / end-effector positions of such random joint vectors.
"""

import argparse
import atexit
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

MODULES = ["robotic_rs", "robotic"]
# Where robotic 0.4.2 is installed (tests/reference/README.md): $RY_REFERENCE_PYTHON, else the
# reference venv that README sets up.
REFERENCE_VENV_PYTHON = os.environ.get("RY_REFERENCE_PYTHON", "/opt/rai-venv/bin/python")


# --------------------------------------------------------------------------
# helpers used by the cases


def median(xs):
    s = sorted(xs)
    n = len(s)
    if n == 0:
        return float("nan")
    return s[n // 2] if n % 2 else 0.5 * (s[n // 2 - 1] + s[n // 2])


def timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def load_panda_single(ry):
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    return C


# Joint limits of the 7 panda arm joints (as in pandaSingle.g; also C.getJointLimits() in
# robotic 0.4.2).  Fixed here so that both modules get identical random inputs and the
# benchmark does not depend on getJointLimits.
PANDA_LIMITS = (
    [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, 0.5, -2.8973],
    [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.0, 2.8973],
)


def random_qs(np, count, seed):
    rng = np.random.default_rng(seed)
    return [rng.uniform(PANDA_LIMITS[0], PANDA_LIMITS[1]) for _ in range(count)]


def tutorial_ik(ry, C, target, qHome, gripper="l_gripper", collisions=True):
    """The seed tutorial's IK(): KOMO(C,1,1,0,True) with its four objectives."""
    q0 = C.getJointState()
    komo = ry.KOMO(C, 1, 1, 0, collisions)
    if collisions:
        komo.addObjective([], ry.FS.accumulatedCollisions, [], ry.OT.eq)
    komo.addObjective([], ry.FS.jointState, [], ry.OT.sos, [1e-1], q0)
    komo.addObjective([], ry.FS.jointState, [], ry.OT.sos, [1e-1], qHome)
    komo.addObjective([], ry.FS.positionDiff, [gripper, target], ry.OT.eq, [1e1])
    ret = ry.NLP_Solver(komo.nlp(), verbose=0).solve()
    return komo.getPath()[0], ret


# A solve counts as a success when the module reports it feasible and the gripper is
# within IK_TOL of the target.  The two modules judge `feasible` differently (robotic:
# eq < 0.1 and ineq < 0.1; robotic_rs: eq, ineq <= 1e-3), so ik_run also reports a common
# rule applied to both: ret.eq <= COMMON_EQ and the same distance.
IK_TOL = 5e-3
COMMON_EQ = 1e-2


def ik_run(ry, np, C, targets, qHome, gripper, collisions, tol=IK_TOL):
    """Solve the tutorial IK from qHome for every target.

    Returns (median time, success rate, median #evals, success rate by the common rule)."""
    target = C.getFrame("target")
    times, ok, ok_common, evals = [], 0, 0, []
    for p in targets:
        C.setJointState(qHome)
        target.setPosition(list(p))
        dt, (q, ret) = timed(lambda: tutorial_ik(ry, C, "target", qHome, gripper, collisions))
        times.append(dt)
        evals.append(ret.evals)
        C.setJointState(q)
        err = np.linalg.norm(np.asarray(C.getFrame(gripper).getPosition()) - p)
        if ret.feasible and err < tol:
            ok += 1
        if ret.eq <= COMMON_EQ and err < tol:
            ok_common += 1
    C.setJointState(qHome)
    return median(times), ok / len(targets), median(evals), ok_common / len(targets)


# --------------------------------------------------------------------------
# the cases: each takes (ry, np, reps) and returns (median seconds, info string) or
# (median seconds, info string, metrics dict with optional "success" and "evals")


def case_load(ry, np, reps):
    ts = [timed(lambda: load_panda_single(ry))[0] for _ in range(reps["load"])]
    return median(ts), f"{reps['load']} loads"


def _fk_loop(ry, np, reps, body):
    C = load_panda_single(ry)
    qs = random_qs(np, 200, seed=2)
    f = C.getFrame("l_gripper")
    ts = []
    for i in range(reps["fk"]):
        q = qs[i % len(qs)]
        t0 = time.perf_counter()
        body(C, f, q)
        ts.append(time.perf_counter() - t0)
    return median(ts), f"{reps['fk']} calls"


def case_fk_get_position(ry, np, reps):
    def body(C, f, q):
        C.setJointState(q)
        f.getPosition()

    return _fk_loop(ry, np, reps, body)


def case_fk_eval_position(ry, np, reps):
    def body(C, f, q):
        C.setJointState(q)
        C.eval(ry.FS.position, ["l_gripper"])

    return _fk_loop(ry, np, reps, body)


def case_collisions(ry, np, reps):
    C = load_panda_single(ry)
    qs = random_qs(np, 200, seed=2)
    ts, total = [], 0.0
    for i in range(reps["fk"] // 2):
        C.setJointState(qs[i % len(qs)])
        t0 = time.perf_counter()
        C.computeCollisions()
        y, _J = C.eval(ry.FS.accumulatedCollisions, [])
        ts.append(time.perf_counter() - t0)
        total += float(np.asarray(y).ravel()[0])
    return median(ts), f"{reps['fk'] // 2} calls, sum of penetrations {total:.4g}"


def panda_targets(ry, np, C, count, seed=0):
    """Reachable targets: l_gripper positions of random q, kept if above the table (z > 0.75)."""
    rng = np.random.default_rng(seed)
    qHome = C.getJointState()
    g = C.getFrame("l_gripper")
    out = []
    while len(out) < count:
        C.setJointState(rng.uniform(PANDA_LIMITS[0], PANDA_LIMITS[1]))
        p = np.asarray(g.getPosition(), dtype=float)
        if p[2] > 0.75:
            out.append(p)
    C.setJointState(qHome)
    return out


def case_tutorial_ik(ry, np, reps):
    C = load_panda_single(ry)
    C.addFrame("target", "table").setShape(ry.ST.marker, [0.1])
    qHome = C.getJointState()
    targets = panda_targets(ry, np, C, reps["ik_targets"])
    t, rate, ev, common = ik_run(ry, np, C, targets, qHome, "l_gripper", collisions=True)
    centroid = np.mean(targets, axis=0)
    return (
        t,
        (
            f"{len(targets)} targets, success {rate:.0%} (common rule eq<={COMMON_EQ:g}: {common:.0%}), "
            f"median evals {ev:g}, target centroid [{centroid[0]:.3f} {centroid[1]:.3f} {centroid[2]:.3f}]"
        ),
        {"success": rate, "evals": ev, "success_common": common},
    )


GOAL = [0.4, 0.0, 0.9]


def komo_path(ry, C, slices):
    komo = ry.KOMO(C, 1, slices, 2, True)
    komo.addControlObjective([], 0, 1e-1)
    komo.addControlObjective([], 2, 1e0)
    komo.addObjective([], ry.FS.accumulatedCollisions, [], ry.OT.eq)
    komo.addObjective([1], ry.FS.positionDiff, ["l_gripper", "goal"], ry.OT.eq, [1e1])
    komo.addObjective([1], ry.FS.jointState, [], ry.OT.eq, [1e1], [], order=1)
    return komo


def _case_komo(ry, np, reps, slices):
    C = load_panda_single(ry)
    C.addFrame("goal").setShape(ry.ST.marker, [0.1]).setPosition(GOAL)
    ts, rets = [], []
    for _ in range(reps["komo"]):

        def solve():
            komo = komo_path(ry, C, slices)
            return komo, ry.NLP_Solver(komo.nlp(), verbose=0).solve()

        dt, (komo, ret) = timed(solve)
        ts.append(dt)
        rets.append(ret)
    path = komo.getPath()
    C.setJointState(path[-1])
    err = np.linalg.norm(np.asarray(C.getFrame("l_gripper").getPosition()) - GOAL)
    ret = rets[-1]
    rate = sum(bool(r.feasible) for r in rets) / len(rets)
    return (
        median(ts),
        (
            f"{len(rets)} solves, feasible {rate:.0%}, last: evals {ret.evals}, eq {ret.eq:.3g}, "
            f"sos {ret.sos:.4g}, final gripper error {err:.2g}"
        ),
        {"success": rate, "evals": median([r.evals for r in rets])},
    )


def case_komo20(ry, np, reps):
    return _case_komo(ry, np, reps, 20)


def case_komo40(ry, np, reps):
    return _case_komo(ry, np, reps, 40)


def build_chain(ry, n):
    """A chain of n hinges (alternating hingeX / hingeY) with links of length 1/n along z."""
    C = ry.Config()
    C.addFrame("base")
    parent = "base"
    length = 1.0 / n
    for i in range(n):
        j = C.addFrame(f"j{i}", parent)
        j.setJoint(ry.JT.hingeX if i % 2 == 0 else ry.JT.hingeY, limits=[-2.0, 2.0])
        link = C.addFrame(f"l{i}", f"j{i}")
        link.setRelativePosition([0.0, 0.0, length])
        parent = f"l{i}"
    C.addFrame("ee", parent).setShape(ry.ST.marker, [0.05])
    C.addFrame("target", "base").setShape(ry.ST.marker, [0.05])
    return C


def _case_chain(ry, np, reps, n):
    C = build_chain(ry, n)
    qHome = np.full(n, 0.2)
    C.setJointState(qHome)
    rng = np.random.default_rng(n)
    ee = C.getFrame("ee")
    targets = []
    for _ in range(reps["chain_targets"]):
        C.setJointState(rng.uniform(-1.0, 1.0, n))
        targets.append(np.asarray(ee.getPosition(), dtype=float))
    C.setJointState(qHome)
    t, rate, ev, common = ik_run(ry, np, C, targets, qHome, "ee", collisions=False)
    return (
        t,
        f"{len(targets)} targets, success {rate:.0%} (common rule: {common:.0%}), median evals {ev:g}",
        {"success": rate, "evals": ev, "success_common": common},
    )


CASES = [
    ("load pandaSingle.g", case_load),
    ("setJointState + getPosition", case_fk_get_position),
    ("setJointState + eval(position)", case_fk_eval_position),
    ("computeCollisions + eval(accColl)", case_collisions),
    ("tutorial IK w/ collisions", case_tutorial_ik),
    ("KOMO 20 slices order 2 coll", case_komo20),
    ("KOMO 40 slices order 2 coll", case_komo40),
] + [
    (f"chain IK {n} hinges", (lambda n: lambda ry, np, reps: _case_chain(ry, np, reps, n))(n)) for n in (7, 20, 50, 100)  # noqa: B023 (the factory binds n)
]


def select_cases(pattern):
    """The cases whose name contains one of the comma-separated substrings of `pattern`
    (case-insensitive); all cases for an empty pattern."""
    keys = [k.strip().lower() for k in (pattern or "").split(",") if k.strip()]
    if not keys:
        return list(CASES)
    return [(name, fn) for name, fn in CASES if any(k in name.lower() for k in keys)]


def repetitions(quick):
    if quick:
        return {"load": 3, "fk": 200, "ik_targets": 10, "komo": 1, "chain_targets": 3}
    return {"load": 20, "fk": 5000, "ik_targets": 50, "komo": 5, "chain_targets": 10}


# --------------------------------------------------------------------------
# worker: runs every case on one module, writes JSON after each case


def worker(module, quick, out_path, start=0, pattern=None):
    import importlib

    import numpy as np

    results = {"module": module, "cases": {}}
    # RAI writes its log z.log.global into the working directory: not into the repository.
    scratch = tempfile.mkdtemp(prefix="bench_cwd_")
    atexit.register(shutil.rmtree, scratch, True)
    os.chdir(scratch)
    try:
        ry = importlib.import_module(module)
    except Exception as e:  # the module is optional
        results["import_error"] = f"{type(e).__name__}: {e}"
        _dump(results, out_path)
        return
    results["version"] = _version(ry)
    reps = repetitions(quick)
    for name, fn in select_cases(pattern)[start:]:
        results["cases"][name] = {"running": True}
        _dump(results, out_path)
        try:
            out = fn(ry, np, reps)
            t, info = out[0], out[1]
            results["cases"][name] = {"median_s": t, "info": info}
            if len(out) > 2:
                results["cases"][name].update(out[2])
        except Exception as e:
            msg = " ".join(str(e).split())
            results["cases"][name] = {"error": f"{type(e).__name__}: {msg[:300]}"}
        _dump(results, out_path)


def _version(ry):
    for attr in ("version", "__version__"):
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
        json.dump(results, f, indent=1)
    os.replace(tmp, path)


# --------------------------------------------------------------------------
# parent: find interpreters, run workers, print the table


def can_import(python, module):
    try:
        # a scratch cwd: RAI writes its log file z.log.global into the working directory
        r = subprocess.run(
            [python, "-c", f"import {module}"], capture_output=True, timeout=120, cwd=tempfile.gettempdir()
        )
    except (OSError, subprocess.TimeoutExpired):
        return False
    return r.returncode == 0


def pick_python(module, explicit):
    candidates = [explicit] if explicit else [sys.executable]
    if not explicit and module == "robotic":
        candidates.append(REFERENCE_VENV_PYTHON)
    for py in candidates:
        if py and os.path.exists(py) and can_import(py, module):
            return py
    return None


def run_worker(python, module, quick, pattern=None):
    """Run the cases in worker subprocesses; after a native crash, restart after the crashed case."""
    merged = {"module": module, "cases": {}}
    cases = select_cases(pattern)
    start = 0
    while start < len(cases):
        fd, out = tempfile.mkstemp(prefix=f"bench_{module}_", suffix=".json")
        os.close(fd)
        cmd = [python, os.path.abspath(__file__), "--worker", module, "--out", out, "--start", str(start)]
        if quick:
            cmd.append("--quick")
        if pattern:
            cmd += ["--cases", pattern]
        proc = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        try:
            with open(out) as f:
                res = json.load(f)
        except (OSError, json.JSONDecodeError):
            res = {"module": module, "cases": {}}
        finally:
            for p in (out, out + ".tmp"):
                if os.path.exists(p):
                    os.remove(p)
        for key in ("version", "import_error"):
            if key in res:
                merged[key] = res[key]
        merged["cases"].update(res["cases"])
        if "import_error" in res:
            break
        if proc.returncode == 0:
            break
        tail = [ln for ln in proc.stderr.splitlines() if ln.strip() and not ln.startswith("STACK")]
        why = f"worker died (rc {proc.returncode}): {tail[-1][:200] if tail else ''}"
        crashed = next(
            (
                i
                for i, (name, _fn) in enumerate(cases)
                if i >= start and merged["cases"].get(name, {"running": True}).get("running")
            ),
            None,
        )
        if crashed is None:
            break
        merged["cases"][cases[crashed][0]] = {"error": why}
        start = crashed + 1
    merged["python"] = python
    return merged


def fmt_time(t):
    if t is None:
        return "n/a"
    if t < 1e-3:
        return f"{t * 1e6:.1f} us"
    if t < 1.0:
        return f"{t * 1e3:.2f} ms"
    return f"{t:.2f} s"


# Project targets for the ratio robotic_rs / robotic (median times); cases with a success
# rate must also reach at least robotic's rate.
TARGET_RATIO = {
    "load pandaSingle.g": 1 / 5,
    "setJointState + getPosition": 1 / 3,
    "setJointState + eval(position)": 1 / 3,
    "computeCollisions + eval(accColl)": 1 / 3,
    "tutorial IK w/ collisions": 1 / 2,
    "KOMO 20 slices order 2 coll": 1 / 2,
    "KOMO 40 slices order 2 coll": 1 / 2,
    "chain IK 7 hinges": 1 / 2,
    "chain IK 20 hinges": 1 / 2,
    "chain IK 50 hinges": 1 / 2,
    "chain IK 100 hinges": 1 / 2,
}


def fmt_rate(r):
    return "" if r is None else f"{r:.0%}"


def print_table(results, modules, cases=None):
    """One row per case: the median time of each module, the ratio robotic_rs / robotic,
    the success rates where the case has one, and the target check."""
    w = 36
    both = len(modules) == 2
    print()
    head = f"{'case':<{w}}" + "".join(f"{m:>12}" for m in modules)
    if both:
        head += f"{'ratio rs/rai':>14}{'target':>8}"
    head += "".join(f"{'succ ' + ('rs' if m == 'robotic_rs' else 'rai'):>9}" for m in modules)
    if both:
        head += f"{'check':>7}{'evals rs/rai':>14}"
    print(head)
    print("-" * len(head))
    notes = []
    for name, _fn in cases if cases is not None else CASES:
        row = f"{name:<{w}}"
        ts, rates = [], []
        for m in modules:
            c = results[m]["cases"].get(name, {})
            t = c.get("median_s")
            ts.append(t)
            rates.append(c.get("success"))
            row += f"{fmt_time(t):>12}"
            if "import_error" in results[m]:
                continue
            if "error" in c:
                notes.append(f"  [{m}] {name}: n/a -- {c['error']}")
            elif c.get("info"):
                notes.append(f"  [{m}] {name}: {c['info']}")
        ratio = None
        if both:
            a, b = ts
            ratio = a / b if a and b else None
            goal = TARGET_RATIO.get(name)
            row += f"{ratio:>14.3g}" if ratio is not None else f"{'n/a':>14}"
            row += f"{'<=' + format(goal, '.2g'):>8}" if goal else f"{'':>8}"
        row += "".join(f"{fmt_rate(r):>9}" for r in rates)
        if both:
            check = ""
            if ratio is not None and goal:
                ok = ratio <= goal
                if rates[0] is not None and rates[1] is not None:
                    ok = ok and rates[0] >= rates[1]
                check = "ok" if ok else "MISS"
            row += f"{check:>7}"
            evs = [results[m]["cases"].get(name, {}).get("evals") for m in modules]
            row += f"{'/'.join(format(e, 'g') for e in evs):>14}" if all(e is not None for e in evs) else ""
        print(row)
    print()
    for m in modules:
        r = results[m]
        print(
            f"{m}: version {r.get('version', '?')}, python {r.get('python', '?')}"
            + (f", import failed: {r['import_error']}" if "import_error" in r else "")
        )
    print("\nnotes:")
    for n in notes:
        print(n)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--only", choices=MODULES, help="benchmark one module only")
    ap.add_argument("--quick", action="store_true", help="few repetitions")
    ap.add_argument("--json", help="write all results to this file")
    ap.add_argument("--python-robotic", help="interpreter that can import robotic")
    ap.add_argument("--python-robotic_rs", dest="python_robotic_rs", help="interpreter that can import robotic_rs")
    ap.add_argument(
        "--cases", help="comma-separated substrings: run only the cases whose name contains one (case-insensitive)"
    )
    ap.add_argument("--worker", choices=MODULES, help=argparse.SUPPRESS)
    ap.add_argument("--out", help=argparse.SUPPRESS)
    ap.add_argument("--start", type=int, default=0, help=argparse.SUPPRESS)
    args = ap.parse_args()

    if args.worker:
        worker(args.worker, args.quick, args.out, args.start, args.cases)
        return

    modules = [args.only] if args.only else MODULES
    results = {}
    for m in modules:
        explicit = args.python_robotic if m == "robotic" else args.python_robotic_rs
        py = pick_python(m, explicit)
        if py is None:
            results[m] = {"module": m, "cases": {}, "import_error": "no interpreter found that can import it"}
            print(
                f"{m}: not importable (tried {explicit or sys.executable}"
                + (f", {REFERENCE_VENV_PYTHON}" if m == "robotic" and not explicit else "")
                + ")"
            )
            continue
        print(f"running {m} with {py} ...", flush=True)
        results[m] = run_worker(py, m, args.quick, args.cases)
    print_table(results, modules, select_cases(args.cases))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1)


if __name__ == "__main__":
    main()
