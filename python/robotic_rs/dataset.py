"""Datasets of solved grasps: many records generated in parallel, written as Parquet shards.

A record is one solved problem: a box of random size and pose on the table of
`scenarios/pandaSingle.g`, the Panda's random start, and the grasp KOMO solves (the
gripper's fingers across the box, collisions and joint limits kept): the solved joint
vector, feasibility and the solver's numbers, plus the record's `seed`. Everything in a
record follows from its seed (`grasp_record(seed)` regenerates it exactly), and the seed
from the dataset's `base_seed` and the record's index (`record_seed`), so a dataset does
not depend on how it was split over workers.

`generate(n, out_dir)` splits the indices into shards of `shard_size` records, solves
each shard as one task on a backend, and writes `shard-00000.parquet`, ... as the shards
finish (the driver writes them, so workers need no shared file system):

* ``"ray"``: Ray tasks, one CPU each; `ray.init()` on this machine by default, or a
  cluster at `address` (needs the extra ``pip install robotic-rs[ray]``: ray, pyarrow);
* ``"process"``: a local pool of `workers` processes (spawned), no Ray needed;
* ``"serial"``: this process, one shard after the other.

All three give the same records, bit for bit. A shard is written to a temporary name and
renamed when complete, and `manifest.json` records the dataset's parameters: re-running
the same call after a crash skips the shards already written and solves only the rest
(other parameters in the same directory raise ValueError). A progress bar (tqdm when
installed, else a plain line on stderr) counts the records written.

`read(out_dir)` reads the shards back as a list of records in index order.
"""

from __future__ import annotations

import json
import math
import os
import sys
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np

#: The generator's name and version, stored in the manifest and in every shard: records
#: of another version are not mixed into a dataset on resume.
GENERATOR = "panda_box_grasp"
VERSION = 1
SCENE = "scenarios/pandaSingle.g"
MANIFEST = "manifest.json"

# The columns of a record, in order, with their Arrow types (`_arrow_schema`).
_FLOAT_LISTS = ("box_size", "box_position", "box_quaternion", "q_start", "q", "gripper_position")
_FLOATS = ("f", "sos", "eq", "ineq")
COLUMNS = (
    "index",
    "seed",
    "scene",
    "grasp_axis",
    *_FLOAT_LISTS[:4],
    "feasible",
    "q",
    "gripper_position",
    *_FLOATS,
    "evals",
)


def record_seed(base_seed: int, index: int) -> int:
    """The seed of record `index` of the dataset with `base_seed`: independent streams
    for every index (numpy's SeedSequence), as a non-negative 63-bit integer."""
    state = np.random.SeedSequence(entropy=int(base_seed), spawn_key=(int(index),)).generate_state(1, np.uint64)
    return int(state[0] >> np.uint64(1))


def _scene(seed: int) -> tuple[Any, Any, dict[str, Any]]:
    """The randomized scene of `seed`: the configuration, the grasp KOMO and the drawn
    parameters. numpy's generator makes the draws the same on every machine."""
    from . import FS, OT, ST, Config, KOMO_ManipulationHelper, raiPath

    rng = np.random.default_rng(seed)
    size = rng.uniform([0.03, 0.03, 0.04], [0.07, 0.07, 0.12])
    # on the table top (z = .05 above the table's centre), in front of the arm's base
    # (at y = -.2): some poses are out of reach, and stay in the data as infeasible
    rel = np.array([rng.uniform(-0.35, 0.35), rng.uniform(-0.05, 0.35), 0.05 + size[2] / 2])
    yaw = rng.uniform(-math.pi, math.pi)
    axis = "x" if rng.uniform() < 0.5 else "y"
    C = Config()
    C.addFile(raiPath(SCENE))
    q_start = C.getJointState() + rng.uniform(-0.3, 0.3, C.getJointDimension())
    C.setJointState(q_start)
    box = C.addFrame("box", "table")
    box.setShape(ST.ssBox, [*size, 0.005]).setContact(1)
    box.setRelativePosition(rel).setRelativeQuaternion([math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)])
    helper = KOMO_ManipulationHelper()
    helper.setup_inverse_kinematics(C)
    helper.grasp_box(1.0, "l_gripper", "box", "l_palm", axis)
    helper.komo.addObjective([], FS.qItself, [], OT.sos, [1e-1])
    drawn = {
        "seed": int(seed),
        "scene": SCENE,
        "grasp_axis": axis,
        "box_size": size.tolist(),
        "box_position": box.getPosition().tolist(),
        "box_quaternion": box.getQuaternion().tolist(),
        "q_start": q_start.tolist(),
    }
    return C, helper.komo, drawn


def grasp_problem(seed: int) -> Any:
    """The grasp KOMO of `seed` (not solved): for solving many with `solveKOMOsParallel`."""
    return _scene(seed)[1]


def _finish(C: Any, komo: Any, drawn: dict[str, Any], ret: Any) -> dict[str, Any]:
    q = np.asarray(komo.getPath())[-1]
    C.setJointState(q)
    return {
        **drawn,
        "feasible": bool(ret.feasible),
        "q": q.tolist(),
        "gripper_position": C.getFrame("l_gripper").getPosition().tolist(),
        "f": float(ret.f),
        "sos": float(ret.sos),
        "eq": float(ret.eq),
        "ineq": float(ret.ineq),
        "evals": int(ret.evals),
    }


def grasp_record(seed: int, index: int = -1) -> dict[str, Any]:
    """The record of `seed`: the scene drawn from it and the grasp solved by the default
    solver from the start state (deterministic: the same record in any process). Sets
    `rnd_seed(0)` before the solve (robotic's process-wide generator, which the solver's
    initialization streams derive from), so earlier draws in the process do not matter."""
    from . import NLP_Solver, rnd_seed

    C, komo, drawn = _scene(seed)
    # robotic's own generator (the solvers' initialization streams derive from it) as in
    # a fresh process, so the record does not depend on earlier draws in this process
    rnd_seed(0)
    ret = NLP_Solver(komo.nlp(), verbose=0).solve(0)
    return {"index": int(index), **_finish(C, komo, drawn, ret)}


def grasp_records_parallel(seeds: Sequence[int], threads: int = 0, first_index: int = 0) -> list[dict[str, Any]]:
    """The records of `seeds`, their problems solved together by `solveKOMOsParallel` on
    `threads` threads (the scenes are built in this thread, holding the GIL)."""
    from . import rnd_seed, solveKOMOsParallel

    scenes = [_scene(s) for s in seeds]
    rnd_seed(0)  # as grasp_record: each problem draws from its own stream of this seed
    rets = solveKOMOsParallel([k for _, k, _ in scenes], threads)
    return [{"index": first_index + i, **_finish(C, k, d, r)} for i, ((C, k, d), r) in enumerate(zip(scenes, rets))]


def _shard_records(base_seed: int, indices: Sequence[int]) -> dict[str, list[Any]]:
    """One task: the records of `indices` as columns (plain lists: small to send back)."""
    records = [grasp_record(record_seed(base_seed, i), i) for i in indices]
    return {c: [r[c] for r in records] for c in COLUMNS}


# ---------------------------------------------------------------------------- the shards


def _shards(n: int, shard_size: int) -> list[range]:
    return [range(s, min(s + shard_size, n)) for s in range(0, n, shard_size)]


def shard_path(out_dir: str | os.PathLike[str], shard: int) -> Path:
    return Path(out_dir) / f"shard-{shard:05d}.parquet"


def _pyarrow() -> Any:
    try:
        import pyarrow  # type: ignore[import, unused-ignore]
        import pyarrow.parquet  # type: ignore[import, unused-ignore]
    except ImportError as e:
        raise ImportError("robotic_rs.dataset writes Parquet with pyarrow: pip install 'robotic-rs[ray]' (or pyarrow)") from e
    return pyarrow


def _arrow_schema(pa: Any, meta: dict[str, Any]) -> Any:
    types = {"index": pa.int64(), "seed": pa.int64(), "scene": pa.string(), "grasp_axis": pa.string()}
    types.update({c: pa.list_(pa.float64()) for c in _FLOAT_LISTS})
    types.update({c: pa.float64() for c in _FLOATS})
    types.update({"feasible": pa.bool_(), "evals": pa.int64()})
    return pa.schema([(c, types[c]) for c in COLUMNS], metadata={"robotic_rs.dataset": json.dumps(meta)})


def _write_shard(out_dir: Path, shard: int, columns: dict[str, list[Any]], meta: dict[str, Any]) -> None:
    """Writes the shard under a temporary name and renames it: a shard file that exists is
    complete (a crash while writing leaves only the temporary file, rewritten next time)."""
    pa = _pyarrow()
    table = pa.table(columns, schema=_arrow_schema(pa, {**meta, "shard": shard}))
    final = shard_path(out_dir, shard)
    tmp = final.with_name(f".{final.name}.{os.getpid()}.tmp")
    pa.parquet.write_table(table, tmp)
    os.replace(tmp, final)


def _manifest(out_dir: Path, meta: dict[str, Any]) -> None:
    """Writes the manifest, or checks that the one there describes the same dataset."""
    path = out_dir / MANIFEST
    if path.exists():
        old = json.loads(path.read_text(encoding="utf-8"))
        if old != meta:
            raise ValueError(f"{path} describes another dataset: {old}; this call asks for {meta} (use another out_dir)")
        return
    tmp = path.with_name(f".{MANIFEST}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(meta, indent=1) + "\n", encoding="utf-8")
    os.replace(tmp, path)


def read(out_dir: str | os.PathLike[str]) -> list[dict[str, Any]]:
    """The records of the finished shards in `out_dir`, in index order."""
    pa = _pyarrow()
    records: list[dict[str, Any]] = []
    for path in sorted(Path(out_dir).glob("shard-*.parquet")):
        records.extend(pa.parquet.read_table(path).to_pylist())
    records.sort(key=lambda r: r["index"])
    return records


# ---------------------------------------------------------------------------- progress


class _Progress:
    """tqdm's bar when tqdm is installed, else one line on stderr rewritten in place."""

    def __init__(self, total: int, done: int, enabled: bool) -> None:
        self.total, self.done, self.enabled = total, done, enabled
        self.start, self.start_done = time.perf_counter(), done
        self.bar: Any = None
        if not enabled:
            return
        try:
            from tqdm.auto import tqdm  # type: ignore[import, unused-ignore]
        except ImportError:
            self._line()
            return
        self.bar = tqdm(total=total, initial=done, unit="rec", desc="grasp records")

    def _line(self, end: str = "") -> None:
        rate = (self.done - self.start_done) / max(time.perf_counter() - self.start, 1e-9)
        sys.stderr.write(f"\rgrasp records: {self.done}/{self.total} ({rate:.1f}/s){end}")
        sys.stderr.flush()

    def update(self, k: int) -> None:
        self.done += k
        if self.bar is not None:
            self.bar.update(k)
        elif self.enabled:
            self._line()

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
        elif self.enabled:
            self._line("\n")


# ---------------------------------------------------------------------------- backends


def _run_serial(base_seed: int, todo: list[tuple[int, range]]) -> Iterator[tuple[int, dict[str, list[Any]]]]:
    for shard, indices in todo:
        yield shard, _shard_records(base_seed, indices)


def _run_process(base_seed: int, todo: list[tuple[int, range]], workers: int | None) -> Iterator[tuple[int, dict[str, list[Any]]]]:
    import concurrent.futures as cf
    import multiprocessing

    # spawn: the workers start from a clean interpreter (no fork of a process whose
    # threads may hold locks), as Ray's workers do
    context = multiprocessing.get_context("spawn")
    with cf.ProcessPoolExecutor(max_workers=workers or os.cpu_count() or 1, mp_context=context) as pool:
        futures = {pool.submit(_shard_records, base_seed, list(indices)): shard for shard, indices in todo}
        try:
            for future in cf.as_completed(futures):
                yield futures[future], future.result()
        finally:
            for future in futures:
                future.cancel()


def _ray_task() -> Any:
    import ray  # type: ignore[import, unused-ignore]

    return ray.remote(num_cpus=1, max_retries=3)(_shard_records)


def _run_ray(base_seed: int, todo: list[tuple[int, range]], address: str | None, workers: int | None) -> Iterator[tuple[int, dict[str, list[Any]]]]:
    try:
        import ray  # type: ignore[import, unused-ignore]
    except ImportError as e:
        raise ImportError("backend='ray' needs Ray: pip install 'robotic-rs[ray]' (or use backend='process')") from e
    started = False
    if not ray.is_initialized():
        # a local cluster of `workers` CPUs (all of them by default), or the given cluster
        kwargs: dict[str, Any] = {"address": address, "include_dashboard": False, "log_to_driver": False}
        if address is None and workers is not None:
            kwargs["num_cpus"] = workers
        ray.init(**kwargs)
        started = True
    try:
        task = _ray_task()
        pending = {task.remote(base_seed, list(indices)): shard for shard, indices in todo}
        try:
            while pending:
                ready, _ = ray.wait(list(pending), num_returns=1)
                for ref in ready:
                    yield pending.pop(ref), ray.get(ref)
        finally:
            for ref in pending:
                ray.cancel(ref)
    finally:
        if started:
            ray.shutdown()


def _backend(name: str) -> str:
    if name == "auto":
        try:
            import ray  # type: ignore[import, unused-ignore]  # noqa: F401
        except ImportError:
            return "process"
        return "ray"
    if name not in ("ray", "process", "serial"):
        raise ValueError(f"backend must be 'auto', 'ray', 'process' or 'serial', given {name!r}")
    return name


def generate(
    n: int,
    out_dir: str | os.PathLike[str],
    *,
    base_seed: int = 0,
    shard_size: int = 100,
    backend: str = "auto",
    workers: int | None = None,
    address: str | None = None,
    progress: bool = True,
    on_shard: Callable[[int], None] | None = None,
) -> list[Path]:
    """Generates records 0..n-1 of the dataset `base_seed` into Parquet shards in
    `out_dir`, skipping the shards already there (a resumed run). `backend`: "ray",
    "process", "serial", or "auto" (Ray when installed, else processes). `workers`: CPUs
    of the local Ray cluster or processes of the pool (default: every core); `address`:
    a Ray cluster to join. `on_shard(shard)` is called after each shard is written.
    Returns the paths of all n records' shards."""
    if n < 0 or shard_size < 1:
        raise ValueError(f"generate: n must be >= 0 and shard_size >= 1, given n={n}, shard_size={shard_size}")
    if workers is not None and workers < 1:
        raise ValueError(f"generate: workers must be >= 1, given {workers}")
    backend = _backend(backend)
    _pyarrow()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    meta = {"generator": GENERATOR, "version": VERSION, "n": int(n), "shard_size": int(shard_size), "base_seed": int(base_seed)}
    _manifest(out, meta)
    shards = _shards(n, shard_size)
    todo = [(s, r) for s, r in enumerate(shards) if not shard_path(out, s).exists()]
    bar = _Progress(n, n - sum(len(r) for _, r in todo), progress)
    try:
        if todo:
            if backend == "serial":
                results: Iterable[tuple[int, dict[str, list[Any]]]] = _run_serial(base_seed, todo)
            elif backend == "process":
                results = _run_process(base_seed, todo, workers)
            else:
                results = _run_ray(base_seed, todo, address, workers)
            for shard, columns in results:
                _write_shard(out, shard, columns, meta)
                bar.update(len(columns["index"]))
                if on_shard is not None:
                    on_shard(shard)
    finally:
        bar.close()
    return [shard_path(out, s) for s in range(len(shards))]
