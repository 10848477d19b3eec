"""The grasp dataset pipeline (python/robotic_rs/dataset.py).

Covered: a record follows from its seed alone (the same in another process, regenerated
from the seed stored in it) and says the truth about its grasp (a feasible record's
gripper is at the box, within the fingers' reach); `solveKOMOsParallel` solves the same
records; the process pool and a local Ray cluster (num_cpus=2) write exactly the serial
run's records; a run killed halfway (SIGKILL of the driver) and run again loses and
duplicates nothing and solves only the missing shards; a directory holding another
dataset is refused; the progress line without tqdm. The Parquet tests skip without
pyarrow, the Ray ones without ray (the extra `robotic-rs[ray]`).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import robotic_rs as ry
from robotic_rs import dataset

# Small on purpose: a grasp takes ~0.1 s in a release build, several times that in the
# debug build CI tests; the Ray tests together stay well under a minute.
N, SHARD = 6, 2


def needs_pyarrow() -> None:
    pytest.importorskip("pyarrow.parquet")


@pytest.fixture(scope="module")
def serial() -> list[dict[str, Any]]:
    """The reference: records 0..N-1 of base seed 7, solved one after the other here."""
    return [dataset.grasp_record(dataset.record_seed(7, i), i) for i in range(N)]


def test_records_say_the_truth_about_their_grasps(serial: list[dict[str, Any]]) -> None:
    assert [r["index"] for r in serial] == list(range(N))
    assert len({r["seed"] for r in serial}) == N
    feasible = [r for r in serial if r["feasible"]]
    # the poses are drawn partly out of reach: both outcomes occur
    assert N // 2 <= len(feasible) < N
    for r in serial:
        assert len(r["q"]) == len(r["q_start"]) == 7 and len(r["box_quaternion"]) == 4
        assert r["grasp_axis"] in ("x", "y") and r["scene"] == dataset.SCENE
        assert np.isclose(np.linalg.norm(r["box_quaternion"]), 1.0)
        if r["feasible"]:
            assert r["eq"] < 1e-2 and r["ineq"] < 1e-2
            # the gripper's centre inside the box, up to the margins of the grasp
            dist = np.subtract(r["gripper_position"], r["box_position"])
            assert np.linalg.norm(dist) < np.linalg.norm(r["box_size"]) / 2 + 0.02
    for r in serial:
        if not r["feasible"]:
            assert max(r["eq"], r["ineq"]) > 1e-3


def test_a_record_is_regenerated_from_its_seed(serial: list[dict[str, Any]]) -> None:
    r = serial[4]
    ry.rnd_seed(123)  # earlier seeds and draws in the process do not matter
    assert dataset.grasp_record(r["seed"], 4) == r
    assert dataset.record_seed(7, 4) == r["seed"] and dataset.record_seed(8, 4) != r["seed"]


def test_solve_komos_parallel_gives_the_same_records(serial: list[dict[str, Any]]) -> None:
    seeds = [r["seed"] for r in serial[:3]]
    assert dataset.grasp_records_parallel(seeds, threads=2) == serial[:3]


def test_process_pool_writes_the_serial_records(tmp_path: Path, serial: list[dict[str, Any]]) -> None:
    needs_pyarrow()
    paths = dataset.generate(N, tmp_path, base_seed=7, shard_size=SHARD, backend="process", workers=2, progress=False)
    assert [p.name for p in paths] == [f"shard-{s:05d}.parquet" for s in range(N // SHARD)]
    assert dataset.read(tmp_path) == serial
    # a second run finds every shard and solves nothing
    written: list[int] = []
    dataset.generate(N, tmp_path, base_seed=7, shard_size=SHARD, backend="process", progress=False, on_shard=written.append)
    assert written == []


def test_another_dataset_in_the_directory_is_refused(tmp_path: Path) -> None:
    needs_pyarrow()
    dataset.generate(1, tmp_path, base_seed=1, shard_size=1, backend="serial", progress=False)
    with pytest.raises(ValueError, match="another dataset"):
        dataset.generate(1, tmp_path, base_seed=2, shard_size=1, backend="serial", progress=False)
    with pytest.raises(ValueError, match="backend"):
        dataset.generate(2, tmp_path / "x", backend="dask")


KILLED_RUN = """
import os, signal, sys
from robotic_rs import dataset

def killed_after_one(shard):
    os.kill(os.getpid(), signal.SIGKILL)

address = sys.argv[3] if len(sys.argv) > 3 else None
dataset.generate({n}, sys.argv[1], base_seed=7, shard_size={shard}, backend=sys.argv[2],
                 workers=None if address else 2, address=address, progress=False,
                 on_shard=killed_after_one)
"""


def run_killed(out: Path, backend: str, address: str | None = None) -> None:
    """Runs generate in a new session whose driver kills itself (SIGKILL) once one shard
    is written, then ends what is left of that session (the pool's orphaned workers).
    With `address` the killed driver is a Ray driver connected to that cluster: the
    cluster lives on, as a cluster does when a job's driver dies."""
    script = textwrap.dedent(KILLED_RUN.format(n=N, shard=SHARD))
    args = [sys.executable, "-c", script, str(out), backend] + ([address] if address else [])
    p = subprocess.Popen(args, start_new_session=True)
    try:
        assert p.wait(timeout=120) == -signal.SIGKILL
    finally:
        try:
            os.killpg(p.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass


def test_a_killed_run_resumes_without_loss_or_duplicates(tmp_path: Path, serial: list[dict[str, Any]]) -> None:
    needs_pyarrow()
    run_killed(tmp_path, "process")
    done = sorted(int(p.stem.split("-")[1]) for p in tmp_path.glob("shard-*.parquet"))
    assert len(done) == 1
    # a crash while writing leaves a temporary file only; it does not count
    (tmp_path / ".shard-00002.parquet.1.tmp").write_bytes(b"partial")
    written: list[int] = []
    dataset.generate(N, tmp_path, base_seed=7, shard_size=SHARD, backend="process", workers=2, progress=False, on_shard=written.append)
    assert sorted(written) == [s for s in range(N // SHARD) if s not in done]
    records = dataset.read(tmp_path)
    assert [r["index"] for r in records] == list(range(N))
    assert records == serial


def test_the_progress_line_without_tqdm(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setitem(sys.modules, "tqdm", None)
    monkeypatch.setitem(sys.modules, "tqdm.auto", None)
    bar = dataset._Progress(10, 4, True)
    assert bar.bar is None
    bar.update(3)
    bar.update(3)
    bar.close()
    lines = capsys.readouterr().err.split("\r")
    assert [line.split(" (")[0] for line in lines[1:]] == [f"grasp records: {k}/10" for k in (4, 7, 10, 10)]
    assert lines[-1].endswith("/s)\n")
    dataset._Progress(10, 0, False).close()
    assert capsys.readouterr().err == ""


# ---------------------------------------------------------------------------- Ray


@pytest.fixture(scope="module")
def ray_cluster() -> Any:
    """One local Ray cluster of two CPUs for the module (its start takes seconds)."""
    ray = pytest.importorskip("ray")
    needs_pyarrow()
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield ray
    ray.shutdown()


def test_ray_writes_the_serial_records(ray_cluster: Any, tmp_path: Path, serial: list[dict[str, Any]]) -> None:
    dataset.generate(N, tmp_path, base_seed=7, shard_size=SHARD, backend="ray", progress=False)
    assert dataset.read(tmp_path) == serial


def test_ray_resumes_a_killed_process_pool_run(ray_cluster: Any, tmp_path: Path, serial: list[dict[str, Any]]) -> None:
    run_killed(tmp_path, "process")
    done = {int(p.stem.split("-")[1]) for p in tmp_path.glob("shard-*.parquet")}
    assert len(done) == 1
    written: list[int] = []
    dataset.generate(N, tmp_path, base_seed=7, shard_size=SHARD, backend="ray", progress=False, on_shard=written.append)
    assert sorted(written) == sorted(set(range(N // SHARD)) - done)
    assert dataset.read(tmp_path) == serial


def test_a_killed_ray_run_resumes_without_loss_or_duplicates(
    ray_cluster: Any, tmp_path: Path, serial: list[dict[str, Any]]
) -> None:
    """The killed driver ran its shards as Ray tasks on the shared cluster; shards still in
    flight when it died are lost with it (their results had nowhere to go) and are solved
    again by the resumed run, which is Ray too."""
    run_killed(tmp_path, "ray", ray_cluster.get_runtime_context().gcs_address)
    done = {int(p.stem.split("-")[1]) for p in tmp_path.glob("shard-*.parquet")}
    assert len(done) == 1
    written: list[int] = []
    dataset.generate(N, tmp_path, base_seed=7, shard_size=SHARD, backend="ray", progress=False, on_shard=written.append)
    assert sorted(written) == sorted(set(range(N // SHARD)) - done)
    assert dataset.read(tmp_path) == serial
