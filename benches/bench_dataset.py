"""Throughput of the grasp dataset pipeline (robotic_rs.dataset) per backend and core count.

Usage:

    python benches/bench_dataset.py                  # 96 records, shards of 8
    python benches/bench_dataset.py --n 48 --quick   # fewer records, fewer no-op tasks
    python benches/bench_dataset.py --json out.json  # also save the raw numbers

Every backend solves the same records (records 0..n-1 of base seed 0; the script checks
they are identical to the serial run's) and is timed end to end, wall clock:

* serial: this process, one record after the other (the per-record cost itself);
* solveKOMOsParallel with 1 and 2 threads: the scenes built here, the KOMOs solved
  together with the GIL released (no process boundary, no Parquet);
* process pool with 1 and 2 workers: `generate(backend="process")`, Parquet included;
* Ray with num_cpus 1 and 2: `generate(backend="ray")` on a local cluster started
  beforehand (its start-up is reported on its own line), Parquet included.

The overhead per task is measured twice: no-op tasks (the round trip of a task that does
nothing, back to back on one worker) and the end-to-end difference to the serial run
divided by the number of tasks (shards). Ray and the process pool need the extra
`robotic-rs[ray]`; missing backends print n/a. Build the extension in release mode for
meaningful numbers (README: benchmarks).
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
import tempfile
import time
from typing import Any


def _noop(x: int) -> int:
    return x


def timed(f: Any) -> tuple[float, Any]:
    t = time.perf_counter()
    out = f()
    return time.perf_counter() - t, out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=96)
    ap.add_argument("--shard", type=int, default=8)
    ap.add_argument("--quick", action="store_true", help="fewer no-op tasks")
    ap.add_argument("--json", help="write the numbers to this file")
    args = ap.parse_args()

    from robotic_rs import dataset

    n, shard = args.n, args.shard
    tasks = -(-n // shard)
    noops = 100 if args.quick else 400
    rows: list[dict[str, Any]] = []
    work = tempfile.mkdtemp(prefix="bench_dataset_")

    def row(backend: str, cores: int, seconds: float | None, note: str = "") -> None:
        r = {"backend": backend, "cores": cores, "seconds": seconds, "records_per_s": None if seconds is None else n / seconds, "note": note}
        rows.append(r)
        rate = "n/a" if seconds is None else f"{n / seconds:8.1f}"
        wall = "" if seconds is None else f"{seconds:7.2f} s"
        print(f"{backend:<22} {cores:>5} {rate:>12} {wall:>10}  {note}", flush=True)

    print(f"{n} records, shards of {shard} ({tasks} tasks); load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    print(f"{'backend':<22} {'cores':>5} {'records/s':>12} {'wall':>10}")
    seeds = [dataset.record_seed(0, i) for i in range(n)]
    dataset.grasp_record(seeds[0], 0)  # warm: imports, model file cache
    t_serial, serial = timed(lambda: [dataset.grasp_record(s, i) for i, s in enumerate(seeds)])
    feasible = sum(r["feasible"] for r in serial)
    row("serial", 1, t_serial, f"{1e3 * t_serial / n:.1f} ms/record, {feasible}/{n} feasible")

    for threads in (1, 2):
        t, recs = timed(lambda threads=threads: dataset.grasp_records_parallel(seeds, threads))
        row("solveKOMOsParallel", threads, t, "same records" if recs == serial else "RECORDS DIFFER")

    overhead: dict[str, Any] = {}
    try:
        import pyarrow  # noqa: F401
    except ImportError:
        for backend in ("process pool", "ray"):
            for cores in (1, 2):
                row(backend, cores, None, "pyarrow not installed")
        pyarrow_ok = False
    else:
        pyarrow_ok = True

    def run(backend: str, cores: int) -> tuple[float, bool]:
        out = os.path.join(work, f"{backend}-{cores}")
        t, _ = timed(lambda: dataset.generate(n, out, shard_size=shard, backend=backend, workers=cores, progress=False))
        same = dataset.read(out) == serial
        shutil.rmtree(out)
        return t, same

    if pyarrow_ok:
        import concurrent.futures as cf
        import multiprocessing

        for cores in (1, 2):
            t, same = run("process", cores)
            row("process pool", cores, t, f"{'same records' if same else 'RECORDS DIFFER'}, pool start included")
        with cf.ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn")) as pool:
            pool.submit(_noop, 0).result()
            t, _ = timed(lambda: [pool.submit(_noop, i).result() for i in range(noops)])
        overhead["process_noop_ms"] = 1e3 * t / noops
        t1 = next(r["seconds"] for r in rows if r["backend"] == "process pool" and r["cores"] == 1)
        overhead["process_end_to_end_ms"] = 1e3 * (t1 - t_serial) / tasks

        try:
            import ray
        except ImportError:
            for cores in (1, 2):
                row("ray", cores, None, "ray not installed")
        else:
            for cores in (1, 2):
                t_init, _ = timed(lambda cores=cores: ray.init(num_cpus=cores, include_dashboard=False, log_to_driver=False))
                # the first task starts the workers and imports robotic_rs there
                t_warm, _ = timed(lambda cores=cores: ray.get([dataset._ray_task().remote(0, [0]) for _ in range(cores)]))
                t, same = run("ray", cores)
                row("ray", cores, t, f"{'same records' if same else 'RECORDS DIFFER'}; init {t_init:.1f} s, workers' warm-up {t_warm:.1f} s not included")
                if cores == 1:
                    noop = ray.remote(num_cpus=1)(_noop)
                    ray.get(noop.remote(0))
                    t_seq, _ = timed(lambda noop=noop: [ray.get(noop.remote(i)) for i in range(noops)])
                    t_batch, _ = timed(lambda noop=noop: ray.get([noop.remote(i) for i in range(noops)]))
                    overhead["ray_noop_round_trip_ms"] = 1e3 * t_seq / noops
                    overhead["ray_noop_pipelined_ms"] = 1e3 * t_batch / noops
                    overhead["ray_end_to_end_ms"] = 1e3 * (t - t_serial) / tasks
                ray.shutdown()

    record_bytes = None
    if pyarrow_ok:
        out = os.path.join(work, "size")
        dataset.generate(n, out, shard_size=shard, backend="serial", progress=False)
        record_bytes = sum(os.path.getsize(p) for p in dataset.Path(out).glob("shard-*.parquet")) / n
        # the driver's own work per shard: turning the task's columns into a Parquet file
        columns = {c: [r[c] for r in serial[:shard]] for c in dataset.COLUMNS}
        meta = {"generator": dataset.GENERATOR}
        t, _ = timed(lambda: [dataset._write_shard(dataset.Path(out), 0, columns, meta) for _ in range(50)])
        overhead["driver_write_shard_ms"] = 1e3 * t / 50
        print(f"Parquet: {record_bytes:.0f} bytes per record (shards of {shard}); the driver writes a shard in {1e3 * t / 50:.2f} ms")
    print("overhead per task (ms):", ", ".join(f"{k} {v:.2f}" for k, v in overhead.items()) or "n/a")
    shutil.rmtree(work, ignore_errors=True)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump({"n": n, "shard": shard, "rows": rows, "overhead": overhead, "parquet_bytes_per_record": record_bytes}, f, indent=1)


if __name__ == "__main__":
    sys.exit(main())
