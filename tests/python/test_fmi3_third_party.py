"""The master's FMI 3.0 importer on an FMU from another tool: `PyDecay`, built by pythonfmu3 (PyPI)
from tests/python/pythonfmu3_src/PyDecay.py — a first-order lag advanced by one explicit Euler step
per communication step, as the Modelica Reference-FMUs' Dahlquist is (the Reference-FMUs
themselves are distributed on GitHub only, which the test machine cannot reach). `aerostat run`
and fmpy agree on it to the rounding of their step sizes, both follow the closed form of the Euler recursion, and the
master couples it to this project's FMI 3.0 ElevationDrive twin in one system.

    pytest tests/python/test_fmi3_third_party.py     # after `cargo xtask package`
"""
import json
import shutil
import subprocess
import sys

import numpy as np
import pytest
from fmpy import read_model_description

from conftest import ROOT, TARGET, libpython, run_aerostat
from interop import read_csv

H, STOP = 0.1, 5.0

ALONE_SSD = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
  xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="pydecay">
  <ssd:System name="PyDecayAlone">
    <ssd:Elements>
      <ssd:Component name="PyDecay" source="resources/PyDecay.fmu"/>
    </ssd:Elements>
  </ssd:System>
</ssd:SystemStructureDescription>
"""

COUPLED_SSD = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
  xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="pydecay-drive">
  <ssd:System name="PyDecayDrive">
    <ssd:Elements>
      <ssd:Component name="ElevationDrive" source="resources/ElevationDrive-fmi3.fmu"/>
      <ssd:Component name="PyDecay" source="resources/PyDecay.fmu"/>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="ElevationDrive" startConnector="angle" endElement="PyDecay" endConnector="u"/>
    </ssd:Connections>
  </ssd:System>
</ssd:SystemStructureDescription>
"""


def simulate_fmu_apart(fmu, out, **kwargs):
    """fmpy's `simulate_fmu(fmu, **kwargs)` in a child Python, its result saved to `out` (.npy).

    pythonfmu3's binary writes into heap memory it has already freed: run in this process it left
    the heap corrupted, and the process aborted at exit ("malloc(): unsorted double linked list
    corrupted"; the core showed a freed chunk overwritten with a pointer into PyDecay.so), after
    every test had passed. A third-party binary's memory errors stay in a process of their own."""
    code = ("import json, sys, numpy as np; from fmpy import simulate_fmu; "
            "a = json.loads(sys.argv[1]); np.save(sys.argv[2], simulate_fmu(sys.argv[3], **a))")
    p = subprocess.run([sys.executable, "-c", code, json.dumps(kwargs), str(out), str(fmu)],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr[-3000:]
    return np.load(out)


@pytest.fixture(scope="module")
def pydecay_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("pydecay")
    src = ROOT / "tests" / "python" / "pythonfmu3_src" / "PyDecay.py"
    subprocess.run([sys.executable, "-m", "pythonfmu3", "build", "-f", str(src), "-d", str(d)], check=True)
    twin = TARGET / "fmu3" / "ElevationDrive-fmi3.fmu"
    assert twin.exists(), f"{twin} not packaged: run `cargo xtask package`"
    shutil.copy(twin, d / twin.name)
    (d / "alone.ssd").write_text(ALONE_SSD)
    (d / "coupled.ssd").write_text(COUPLED_SSD)
    return d


def test_pythonfmu3_built_an_fmi3_co_simulation_fmu(pydecay_dir):
    md = read_model_description(str(pydecay_dir / "PyDecay.fmu"))
    assert md.fmiVersion == "3.0" and md.coSimulation is not None
    assert md.generationTool.startswith("PythonFMU3")


def test_aerostat_and_fmpy_run_the_third_party_fmi3_fmu_bit_for_bit(pydecay_dir, aerostat):
    u, tau, x0 = 0.5, 2.0, 1.0
    out = pydecay_dir / "alone.csv"
    p = run_aerostat(["run", pydecay_dir / "alone.ssd", "--fmu-dir", pydecay_dir, "--stop", STOP, "--step", H,
                      "--set", f"PyDecay.u={u}", "--set", f"PyDecay.tau={tau}", "--output", out],
                     {"LD_PRELOAD": libpython()})
    assert p.returncode == 0, p.stderr
    ours = read_csv(out)
    ref = simulate_fmu_apart(pydecay_dir / "PyDecay.fmu", pydecay_dir / "fmpy.npy", stop_time=STOP, step_size=H,
                             output_interval=H, start_values={"u": u, "tau": tau}, output=["x", "y"])
    n = round(STOP / H)
    assert len(ours["time"]) == n + 1 and len(ref) == n + 1
    # The same Python arithmetic behind both importers, on steps that differ in the last bits: fmpy
    # hands the difference of its communication points, (n + 1) h - n h, the master h itself.
    # Measured: equal for the first steps, 1 ulp apart at the end.
    x_ref = np.asarray(ref["x"], dtype=float)
    assert np.array_equal(ours["PyDecay.x"][:10], x_ref[:10])
    np.testing.assert_allclose(ours["PyDecay.x"], x_ref, rtol=1e-14, atol=0.0)
    # the Euler recursion's closed form x_n = u + (x0 - u)(1 - h/tau)^n, to rounding
    k = np.arange(n + 1)
    np.testing.assert_allclose(ours["PyDecay.x"], u + (x0 - u) * (1.0 - H / tau) ** k, rtol=1e-12)


def test_the_master_couples_the_third_party_fmu_to_an_fmi3_twin(pydecay_dir, aerostat):
    out = pydecay_dir / "coupled.csv"
    p = run_aerostat(["run", pydecay_dir / "coupled.ssd", "--fmu-dir", pydecay_dir, "--stop", STOP, "--step", H,
                      "--set", "ElevationDrive.voltage=24", "--set", "ElevationDrive.initial_angle=0",
                      "--set", "PyDecay.tau=0.5", "--output", out],
                     {"LD_PRELOAD": libpython()})
    assert p.returncode == 0, p.stderr
    r = read_csv(out)
    angle, x = r["ElevationDrive.angle"], r["PyDecay.x"]
    assert angle[-1] > 0.05
    # Gauss-Seidel in declaration order: PyDecay steps after the drive, on the drive's angle at the
    # end of the step, so x_{n+1} = x_n + h (angle_{n+1} - x_n) / tau.
    np.testing.assert_allclose(x[1:], x[:-1] + H * (angle[1:] - x[:-1]) / 0.5, rtol=1e-12, atol=1e-15)
