"""A study whose system is an .ssp runs on Dask workers that cannot see the driver's files: the
driver ships the study file and the .ssp to the workers (a worker plugin), each worker unpacks
them into a folder of its own once. A real `dask scheduler` and `dask worker` processes on
127.0.0.1, each worker with its cwd and local directory in a fresh temporary folder and without
the repository's FMU folder in its environment; only the aerostat binary (target/release) and
the aerostat Python package are found on a shared path.

Proof that the workers do not read the driver's copy: once the driver has shipped the study (its
results folder exists), the driver's folder is renamed away, two new workers are started and the
two original ones killed, so the remaining cases run on workers that were born after the driver's
folder had gone. The table must equal the embedded executor's bit for bit. Needs
`cargo build --release -p aerostat-master` and `cargo xtask package`."""

import os
import shutil
import subprocess
import sys
import time

import pytest

from conftest import AEROSTAT, SSP_DIR
from test_study import Deployment, env, journal_rows, run_embedded, table

pytest.importorskip("distributed")

CASES = 24

STUDY = """# 24 whole days of the solar array alone (configuration x pointing error), system shipped as an .ssp
name = "shipped-sweep"

[system]
path = "system.ssp"
start = 0.0
stop = 86400.0
step = 1.0

[[factor]]
name = "configuration"
set = "SolarArray.configuration"
values = [0, 1, 2]

[[factor]]
name = "pointing_error_deg"
set = "SolarArray.pointing_error_offset"
linspace = [0.0, 35.0, 8]
scale = 0.017453292519943295
unit = "deg"

[metrics]
peak_power_w = { expr = "max(SolarArray.total_power)", unit = "W" }
energy_kwh = { expr = "final(SolarArray.energy) / 3.6e6", unit = "kWh" }
sunlit_h = { expr = "time_above(SolarArray.total_power, 1000) / 3600", unit = "h" }
"""


def study_dir(path):
    path.mkdir()
    shutil.copy(SSP_DIR / "solar-midsummer.ssp", path / "system.ssp")
    (path / "study.toml").write_text(STUDY)
    return path / "study.toml"


def worker_env():
    e = env()
    e.pop("AEROSTAT_FMU_DIR", None)
    return e


class IsolatedDeployment(Deployment):
    """Workers each in a fresh folder (cwd and Dask local directory)."""

    def __init__(self, root, workers=2):
        self.root = root
        self.count = 0
        super().__init__(workers)

    def start_worker(self):
        self.count += 1
        d = self.root / f"worker-{self.count}"
        d.mkdir()
        return subprocess.Popen(
            [sys.executable, "-m", "distributed.cli.dask_worker", self.address, "--nthreads", "1", "--nworkers", "1",
             "--host", "127.0.0.1", "--no-dashboard", "--local-directory", str(d)],
            env=worker_env(), cwd=d, start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        )


def test_an_ssp_study_runs_on_workers_that_cannot_see_the_driver_files(tmp_path):
    reference = study_dir(tmp_path / "reference")
    run_embedded(reference, tmp_path / "embedded")
    embedded = table(tmp_path / "embedded")
    assert len(embedded) == CASES + 1 and all(row[1] == "ok" for row in embedded[1:]), embedded

    driver_dir = tmp_path / "driver"
    study = study_dir(driver_dir)
    out = tmp_path / "deployed"
    workers_root = tmp_path / "workers"
    workers_root.mkdir()
    d = IsolatedDeployment(workers_root, 2)
    try:
        driver = subprocess.Popen(
            [str(AEROSTAT), "study", "run", str(study), "--dask", d.address, "--out", str(out), "--quiet"],
            env=env(), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
        )
        # The results folder appears once the bridge has shipped the study to the workers.
        deadline = time.monotonic() + 120
        while not (out / "cases.csv").exists() and driver.poll() is None and time.monotonic() < deadline:
            time.sleep(0.02)
        assert (out / "cases.csv").exists(), driver.stderr.read() if driver.poll() is not None else "timeout"
        driver_dir.rename(tmp_path / "driver-gone")
        assert not study.exists()
        # Replace every worker by one born after the driver's folder went away.
        old = list(d.workers)
        d.workers += [d.start_worker() for _ in range(2)]
        d.wait_for_workers(4)
        for p in old:
            d.kill(p)
        done_when_replaced = journal_rows(out)
        assert driver.poll() is None and done_when_replaced < CASES, "the study ended before the workers were replaced"
        _, err = driver.communicate(timeout=600)
        assert driver.returncode == 0, err
        deployed = table(out)
        assert deployed == embedded
        # The new workers unpacked their own copies (study file and .ssp) in their own folders.
        for n in (3, 4):
            copies = list((workers_root / f"worker-{n}").rglob("aerostat-study-*/system.ssp"))
            assert len(copies) == 1, list((workers_root / f"worker-{n}").rglob("*"))
            assert copies[0].read_bytes() == (SSP_DIR / "solar-midsummer.ssp").read_bytes()
        print(f"{done_when_replaced} of {CASES} cases done when the workers were replaced")
    finally:
        d.close()
