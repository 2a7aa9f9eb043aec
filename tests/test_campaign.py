"""`geoslew campaign` (issue 11): a small campaign on 2 workers with its JSON schema, the
wheel-failure class, rows independent of the number of workers, and a run on an existing
cluster started with dask's own command-line tools on the loopback.

Seed 249 draws the two shortest manoeuvres of the first 2000 seeds (T = 67.5 and 70.3 s), so
the whole file takes seconds of simulation."""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

import pyharness
from pyharness import campaign as cp

SEED = 249
GEOSLEW = [sys.executable, "-m", "pyharness"]
DASK = str(Path(sys.executable).parent / "dask")


def _schema():
    return json.loads((Path(pyharness.__file__).parent / "schemas" / "campaign.schema.json").read_text())


def _campaign(*args: str, timeout: float = 240) -> dict:
    p = subprocess.run(GEOSLEW + ["campaign", "--vehicle", "nanosat_A", "--seed", str(SEED), *args, "--json"],
                       capture_output=True, text=True, timeout=timeout)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


def test_small_campaign_two_workers_schema_and_wheel_failure(tmp_path):
    jsonschema = pytest.importorskip("jsonschema")
    doc = _campaign("--controller", "natural", "qf", "--n", "1", "--workers", "2",
                    "--classes", "nominal", "wheel_failure", "--out", str(tmp_path))
    jsonschema.validate(doc, _schema())
    assert doc["timing"]["workers"] == 2
    assert len(doc["runs"]) == 4
    for r in doc["runs"]:
        assert not any("wall" in k or "elapsed" in k for k in r)
        assert r["nonfinite_commands"] == 0 and not r["diverged"]
    fail = doc["summary"]["by_class"]["wheel_failure"]
    assert set(fail) >= {"natural", "qf"}
    for c in ("natural", "qf"):   # reported: what the flight module did with a dead wheel
        assert fail[c]["runs"] == 1 and sum(fail[c]["fallbacks"].values()) == 1
    assert [r["failed_wheel"] for r in doc["runs"] if r["class"] == "wheel_failure"][0] in (0, 1, 2)
    for name in ("runs.parquet", "summary.json", "in_histogram.png", "final_error_vs_T.png", "in_spec_by_class.png"):
        assert (tmp_path / name).stat().st_size > 0
    import pyarrow.parquet as pq
    assert pq.read_table(tmp_path / "runs.parquet").num_rows == 4


def test_same_seed_same_rows_with_one_and_two_workers():
    tasks = cp.tasks_for("nanosat_A", ["qf"], ["nominal", "sensors"], 2, SEED)
    one = cp.run_campaign(tasks, workers=1, progress=False)
    two = cp.run_campaign(tasks, workers=2, progress=False, chunk=1)
    assert one.rows == two.rows and len(one.rows) == 4


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_campaign_on_an_existing_cluster(tmp_path):
    port = _free_port()
    addr = f"tcp://127.0.0.1:{port}"
    env = dict(os.environ, DASK_DISTRIBUTED__WORKER__DAEMON="False")
    sched = subprocess.Popen([DASK, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=tmp_path, env=env)
    worker = None
    try:
        worker = subprocess.Popen([DASK, "worker", addr, "--host", "127.0.0.1", "--nthreads", "1", "--nworkers", "1",
                                   "--no-dashboard", "--local-directory", str(tmp_path)],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=tmp_path, env=env)
        from dask.distributed import Client
        deadline = time.time() + 60
        while True:
            try:
                with Client(addr, timeout=5) as c:
                    if c.scheduler_info()["workers"]:
                        break
            except OSError:
                pass
            assert time.time() < deadline, "the dask worker did not join the scheduler"
            time.sleep(0.5)
        doc = _campaign("--controller", "qf", "--n", "1", "--scheduler", addr)
        assert doc["timing"]["workers"] == 1 and len(doc["runs"]) == 1
        local = cp.run_campaign(cp.tasks_for("nanosat_A", ["qf"], ["nominal"], 1, SEED), workers=1, progress=False)
        assert json.loads(json.dumps(local.rows)) == doc["runs"]
    finally:
        for p in (worker, sched):
            if p is not None:
                p.send_signal(signal.SIGINT)
        for p in (worker, sched):
            if p is not None:
                try:
                    p.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()


def test_campaign_rejects_bad_arguments():
    for args in (["--n", "0"], ["--classes", "bogus"], ["--controller", "pd"], ["--vehicle", "sail_A"],
                 ["--workers", "2", "--scheduler", "tcp://127.0.0.1:1"]):
        p = subprocess.run(GEOSLEW + ["campaign", *args], capture_output=True, text=True, timeout=60)
        assert p.returncode == 2 and p.stderr.count("\n") == 1 and "Traceback" not in p.stderr, (args, p.stderr)
