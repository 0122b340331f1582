"""The study runner's executors agree bit for bit, and survive faults: the embedded executor,
Dask on a LocalCluster (python -m aerostat.study), and a real deployment (`dask scheduler` and
two `dask worker` processes on 127.0.0.1); a worker killed mid-study; the driver killed
mid-study and resumed. Needs `cargo build --release -p aerostat-master` and `cargo xtask package`."""

import csv
import os
import pathlib
import signal
import socket
import subprocess
import sys
import time

import pytest

from conftest import AEROSTAT, FMU_DIR, ROOT

pytest.importorskip("distributed")

STUDIES = ROOT / "master" / "tests" / "study-files"
PYDIR = ROOT / "python"


def env():
    e = dict(os.environ)
    e["AEROSTAT_FMU_DIR"] = str(FMU_DIR)
    e["AEROSTAT_PYTHON"] = sys.executable
    e["AEROSTAT_PYTHONPATH"] = str(PYDIR)
    e["PYTHONPATH"] = str(PYDIR) + os.pathsep + e.get("PYTHONPATH", "")
    e["DASK_DISTRIBUTED__WORKER__DAEMON"] = "False"
    return e


def table(out):
    """results.csv without the wall-time column (the only one allowed to differ)."""
    with open(pathlib.Path(out) / "results.csv", newline="") as f:
        rows = list(csv.reader(f))
    i = rows[0].index("wall_s")
    return [r[:i] + r[i + 1 :] for r in rows]


def journal_rows(out):
    p = pathlib.Path(out) / "cases.csv"
    if not p.exists():
        return 0
    return max(0, len(p.read_text().splitlines()) - 1)


def run_embedded(study, out, *extra, jobs=2):
    r = subprocess.run(
        [str(AEROSTAT), "study", "run", str(study), "--out", str(out), "--jobs", str(jobs), "--quiet", *extra],
        capture_output=True, text=True, env=env(), timeout=600,
    )
    assert r.returncode == 0, r.stderr
    return r


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Deployment:
    """`dask scheduler` and `dask worker` processes on 127.0.0.1, each in its own process group."""

    def __init__(self, workers=2):
        self.port = free_port()
        self.address = f"tcp://127.0.0.1:{self.port}"
        dask = [sys.executable, "-m", "distributed.cli.dask_scheduler"]
        self.scheduler = subprocess.Popen(
            [*dask, "--host", "127.0.0.1", "--port", str(self.port), "--dashboard-address", ":0", "--no-show"],
            env=env(), start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        )
        self.workers = [self.start_worker() for _ in range(workers)]
        self.wait_for_workers(workers)

    def start_worker(self):
        return subprocess.Popen(
            [sys.executable, "-m", "distributed.cli.dask_worker", self.address, "--nthreads", "1", "--nworkers", "1",
             "--host", "127.0.0.1", "--dashboard-address", ":0", "--no-dashboard"],
            env=env(), start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        )

    def wait_for_workers(self, n, timeout=60):
        from distributed import Client

        with Client(self.address, timeout="30s") as c:
            c.wait_for_workers(n, timeout=timeout)

    def kill(self, p):
        try:
            os.killpg(p.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        p.wait(timeout=30)

    def close(self):
        for p in self.workers + [self.scheduler]:
            self.kill(p)


@pytest.fixture
def deployment():
    d = Deployment(2)
    try:
        yield d
    finally:
        d.close()


def test_embedded_localcluster_and_deployment_give_the_same_table(tmp_path, deployment):
    study = STUDIES / "short-sweep.toml"
    run_embedded(study, tmp_path / "embedded")
    r = subprocess.run(
        [sys.executable, "-m", "aerostat.study", "run", str(study), "--workers", "2", "--aerostat", str(AEROSTAT),
         "--out", str(tmp_path / "local"), "--quiet"],
        capture_output=True, text=True, env=env(), timeout=600,
    )
    assert r.returncode == 0, r.stderr
    r = subprocess.run(
        [str(AEROSTAT), "study", "run", str(study), "--dask", deployment.address, "--out", str(tmp_path / "deployed"), "--quiet"],
        capture_output=True, text=True, env=env(), timeout=600,
    )
    assert r.returncode == 0, r.stderr
    embedded = table(tmp_path / "embedded")
    assert len(embedded) == 13 and all(row[1] == "ok" for row in embedded[1:])
    assert table(tmp_path / "local") == embedded
    assert table(tmp_path / "deployed") == embedded
    assert "dask" in (tmp_path / "deployed" / "manifest.json").read_text()
    # The Parquet table holds the same values as the CSV, bit for bit.
    import pyarrow.parquet as pq

    t = pq.read_table(tmp_path / "embedded" / "results.parquet").to_pydict()
    header = embedded[0]
    full = [h for h in t.keys() if h != "wall_s"]
    assert full == header
    for k, name in enumerate(header):
        col = t[name]
        for row, v in zip(embedded[1:], col):
            if isinstance(v, float):
                assert v == float(row[k]) or (v != v and row[k] == "NaN"), (name, v, row[k])
            else:
                assert str(v) == row[k], (name, v, row[k])


def test_a_worker_killed_mid_study_loses_no_case(tmp_path, deployment):
    study = STUDIES / "dask-sweep.toml"
    out = tmp_path / "deployed"
    driver = subprocess.Popen(
        [str(AEROSTAT), "study", "run", str(study), "--dask", deployment.address, "--out", str(out), "--quiet"],
        env=env(), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
    )
    deadline = time.monotonic() + 300
    while journal_rows(out) < 3 and driver.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    done_at_kill = journal_rows(out)
    assert driver.poll() is None and done_at_kill < 24, "the study ended before a worker could be killed"
    deployment.kill(deployment.workers[0])
    _, err = driver.communicate(timeout=600)
    assert driver.returncode == 0, err
    run_embedded(study, tmp_path / "embedded")
    deployed = table(out)
    assert len(deployed) == 25 and all(row[1] == "ok" for row in deployed[1:]), deployed
    assert deployed == table(tmp_path / "embedded")


def test_a_killed_driver_resumes_only_the_missing_cases(tmp_path):
    study = STUDIES / "dask-sweep.toml"
    out = tmp_path / "killed"
    driver = subprocess.Popen(
        [str(AEROSTAT), "study", "run", str(study), "--out", str(out), "--jobs", "1", "--quiet"],
        env=env(), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True,
    )
    deadline = time.monotonic() + 300
    while journal_rows(out) < 4 and driver.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    assert driver.poll() is None, "the study ended before the driver could be killed"
    os.killpg(driver.pid, signal.SIGKILL)
    driver.wait(timeout=30)
    before = journal_rows(out)
    assert 4 <= before < 24
    assert not (out / "results.csv").exists()
    r = run_embedded(study, out, "--resume")
    assert f"({24 - before} run now, {before} from before)" in r.stderr, r.stderr
    run_embedded(study, tmp_path / "whole")
    assert table(out) == table(tmp_path / "whole")
