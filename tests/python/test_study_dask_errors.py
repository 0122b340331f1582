"""`aerostat study run --dask` says what failed before any case is submitted: a driver Python
without `dask.distributed`, a scheduler nobody answers at, workers that cannot import the
`aerostat` package (which used to fail every case with Dask's "Error during deserialization of
the task graph"). Real `dask scheduler` / `dask worker` processes on 127.0.0.1; every step has a
timeout. Needs `cargo build --release -p aerostat-master` and `cargo xtask package`."""

import os
import subprocess
import sys

import pytest

from conftest import AEROSTAT
from test_study import STUDIES, Deployment, env, free_port

pytest.importorskip("distributed")


def study_run(tmp_path, address, driver_env, timeout=120):
    out = tmp_path / "out"
    r = subprocess.run(
        [str(AEROSTAT), "study", "run", str(STUDIES / "short-sweep.toml"), "--dask", address, "--out", str(out), "--quiet"],
        capture_output=True, text=True, env=driver_env, timeout=timeout,
    )
    return r, out


def test_a_driver_python_without_dask_is_named(tmp_path):
    # The same interpreter without site-packages (-S): the standard library and the aerostat
    # package (on PYTHONPATH) but no dask.
    python = tmp_path / "python-without-dask"
    python.write_text(f'#!/bin/sh\nexec "{sys.executable}" -S "$@"\n')
    python.chmod(0o755)
    probe = subprocess.run([str(python), "-c", "import distributed"], capture_output=True, text=True, timeout=60)
    assert probe.returncode != 0, "dask is importable without site-packages: cannot test its absence here"
    e = env()
    e["AEROSTAT_PYTHON"] = str(python)
    r, out = study_run(tmp_path, f"tcp://127.0.0.1:{free_port()}", e, timeout=60)
    assert r.returncode == 1, r.stderr
    assert "no `dask.distributed` in the Python" in r.stderr, r.stderr
    assert "AEROSTAT_PYTHON" in r.stderr, r.stderr
    assert "could not reach the scheduler" not in r.stderr, r.stderr
    assert not (out / "results.csv").exists()


def test_an_unreachable_scheduler_is_named(tmp_path):
    address = f"tcp://127.0.0.1:{free_port()}"  # nothing listens there
    # the wait shortened from its 30 s default (AEROSTAT_DASK_CONNECT_TIMEOUT, seconds)
    r, out = study_run(tmp_path, address, {**env(), "AEROSTAT_DASK_CONNECT_TIMEOUT": "3"}, timeout=120)
    assert r.returncode == 1, r.stderr
    assert f"could not reach the Dask scheduler {address} within 3 s" in r.stderr, r.stderr
    assert not (out / "results.csv").exists()


def worker_env_without_aerostat(tmp_path):
    """The workers' environment without the project's python/ folder; should the package be
    installed in this Python anyway, a stand-in that cannot be imported shadows it."""
    e = env()
    e.pop("AEROSTAT_PYTHONPATH", None)
    e["PYTHONPATH"] = ""
    check = subprocess.run(
        [sys.executable, "-c", "import aerostat.worker"], env=e, cwd=tmp_path, capture_output=True, timeout=60
    )
    if check.returncode == 0:
        shadow = tmp_path / "shadow" / "aerostat"
        shadow.mkdir(parents=True)
        (shadow / "__init__.py").write_text('raise ModuleNotFoundError("No module named \'aerostat\'")\n')
        e["PYTHONPATH"] = str(shadow.parent)
    return e


class WorkersWithoutAerostat(Deployment):
    def __init__(self, tmp_path, workers=1):
        self.worker_env = worker_env_without_aerostat(tmp_path)
        self.cwd = tmp_path
        super().__init__(workers)

    def start_worker(self):
        return subprocess.Popen(
            [sys.executable, "-m", "distributed.cli.dask_worker", self.address, "--nthreads", "1", "--nworkers", "1",
             "--host", "127.0.0.1", "--no-dashboard", "--local-directory", str(self.cwd)],
            env=self.worker_env, cwd=self.cwd, start_new_session=True,
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        )


def test_workers_that_cannot_import_aerostat_are_found_before_any_case(tmp_path):
    d = WorkersWithoutAerostat(tmp_path, 1)
    try:
        r, out = study_run(tmp_path, d.address, env(), timeout=180)
    finally:
        d.close()
    assert r.returncode == 1, r.stderr
    assert "cannot import the `aerostat` Python package" in r.stderr, r.stderr
    assert "No module named 'aerostat'" in r.stderr, r.stderr
    assert "deserialization" not in r.stderr, r.stderr
    # Found before submitting: no case was run or recorded.
    assert not (out / "results.csv").exists()
    assert not (out / "cases.csv").exists() or len((out / "cases.csv").read_text().splitlines()) <= 1


def test_a_study_with_failed_cases_on_dask_exits_3_with_every_result(tmp_path):
    d = Deployment(1)
    try:
        out = tmp_path / "out"
        r = subprocess.run(
            [str(AEROSTAT), "study", "run", str(STUDIES / "bad-month.toml"), "--dask", d.address, "--out", str(out),
             "--quiet"],
            capture_output=True, text=True, env=env(), timeout=300,
        )
    finally:
        d.close()
    assert r.returncode == 3, r.stderr
    rows = (out / "results.csv").read_text().splitlines()
    assert len(rows) == 4, rows
    assert sum(",failed," in row for row in rows) == 1, rows
