"""fmpy interop: validation, standalone simulation, SSP run against the master, and
the master driving an FMU made by another tool (pythonfmu)."""
import csv
import math
import shutil
import subprocess
import sys

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd
from fmpy.validation import validate_fmu

import interop
from conftest import FMU_DIR, ROOT, SSP_DIR, all_fmus, libpython, run_aerostat

FMUS = all_fmus()


def test_the_foundation_fmus_are_packaged():
    names = {f.stem for f in FMUS}
    assert {"ElevationDrive", "Controller"} <= names, names


@pytest.mark.parametrize("fmu", FMUS, ids=[f.stem for f in FMUS])
def test_fmpy_validate_finds_no_problem(fmu):
    problems = validate_fmu(str(fmu))
    assert problems == [], problems


@pytest.mark.parametrize("fmu", FMUS, ids=[f.stem for f in FMUS])
def test_fmpy_simulates_each_fmu_standalone_with_its_default_experiment(fmu):
    md = read_model_description(str(fmu))
    result = simulate_fmu(str(fmu))
    de = md.defaultExperiment
    assert result["time"][0] == pytest.approx(float(de.startTime))
    assert result["time"][-1] == pytest.approx(float(de.stopTime))
    for name in result.dtype.names:
        assert np.all(np.isfinite(result[name].astype(float))), name


def elevation_steady_rate(voltage):
    """Steady load rate of eq 4.43 at constant voltage (Table 4.4 motor, K_G = 1686, J_2 = 3.21e7,
    b_2 = 0): K_G K_e w + R i = v and 2 K_G K_m i = b_1 K_G^2 w."""
    kg, km, ke, r, b1 = 1686.0, 1.268, 1.268, 0.1, 0.156
    return voltage / (kg * ke + r * b1 * kg**2 / (2 * kg * km))


def test_fmpy_drive_at_constant_voltage_reaches_the_analytic_steady_rate():
    fmu = str(FMU_DIR / "ElevationDrive.fmu")
    r = simulate_fmu(fmu, start_values={"voltage": 24.0}, stop_time=60.0, output_interval=0.5)
    assert r["rate"][-1] == pytest.approx(elevation_steady_rate(24.0), rel=1e-6)
    assert r["electrical_power"][-1] == pytest.approx(2 * 24.0 * r["current"][-1], rel=1e-12)


def test_fmpy_controller_applies_gain_and_saturation():
    fmu = str(FMU_DIR / "Controller.fmu")
    manual = {"pointing_mode": 0, "elevation_measured": 0.0}  # the demand from the input, from 0
    r = simulate_fmu(fmu, start_values={**manual, "elevation_demand": 0.01}, stop_time=1.0)
    assert r["elevation_voltage"][-1] == pytest.approx(16.3)
    r = simulate_fmu(fmu, start_values={**manual, "elevation_demand": 0.5}, stop_time=1.0)
    assert r["elevation_voltage"][-1] == 48.0 and r["elevation_saturated"][-1]


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def test_fmpy_ssp_run_matches_aerostat_jacobi(tmp_path, aerostat):
    ssp = SSP_DIR / "elevation-step.ssp"
    params = interop.parameter_set(read_ssd(str(ssp)))
    h, stop = 0.01, 150.0
    ref = simulate_ssp(str(ssp), stop_time=stop, step_size=h, parameter_set=params)
    out = tmp_path / "jacobi.csv"
    p = run_aerostat(["run", ssp, "--stop", stop, "--step", h, "--algorithm", "jacobi", "--output", out])
    assert p.returncode == 0, p.stderr
    ours = read_csv(out)
    # fmpy's row i is labelled t_i but holds the outputs after the step to t_{i+1}.
    n = min(len(ref), len(ours["time"]) - 1)
    worst = {}
    for name in ["ElevationDrive.angle", "ElevationDrive.rate", "Controller.elevation_voltage"]:
        a = ref[name][:n]
        b = ours[name][1 : n + 1]
        worst[name] = float(np.max(np.abs(a - b)))
    print("largest fmpy - aerostat differences:", worst)
    # fmpy starts every connector at 0 (the drive's first step sees 0 V), the master starts from
    # the initialized outputs (48 V): one 0.01 s step of full voltage, i.e. at most
    # w_max * h = 0.0224 rad/s * 0.01 s in angle.
    bound = elevation_steady_rate(48.0) * h
    assert worst["ElevationDrive.angle"] <= 1.05 * bound, (worst, bound)
    # After the first second the runs are in step: the late voltages agree closely.
    late = slice(int(100 / h), n)
    assert np.max(np.abs(ref["ElevationDrive.angle"][late] - ours["ElevationDrive.angle"][1:][late])) <= 1.05 * bound


PYGAIN_SSD = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
  xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="pygain">
  <ssd:System name="PyGainSystem">
    <ssd:Elements>
      <ssd:Component name="Controller" source="resources/Controller.fmu"/>
      <ssd:Component name="ElevationDrive" source="resources/ElevationDrive.fmu"/>
      <ssd:Component name="PyGain" source="resources/PyGain.fmu"/>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="ElevationDrive" startConnector="angle" endElement="Controller" endConnector="elevation_measured"/>
      <ssd:Connection startElement="Controller" startConnector="elevation_voltage" endElement="ElevationDrive" endConnector="voltage"/>
      <ssd:Connection startElement="ElevationDrive" startConnector="angle" endElement="PyGain" endConnector="u"/>
    </ssd:Connections>
  </ssd:System>
</ssd:SystemStructureDescription>
"""


@pytest.fixture(scope="module")
def pygain_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("pygain")
    src = ROOT / "tests" / "python" / "pythonfmu_src" / "PyGain.py"
    subprocess.run([sys.executable, "-m", "pythonfmu", "build", "-f", str(src), "-d", str(d)], check=True)
    for f in ["ElevationDrive.fmu", "Controller.fmu"]:
        shutil.copy(FMU_DIR / f, d / f)
    (d / "pygain.ssd").write_text(PYGAIN_SSD)
    return d


def test_master_runs_an_fmu_exported_by_pythonfmu(pygain_dir, aerostat):
    out = pygain_dir / "ok.csv"
    p = run_aerostat(
        ["run", pygain_dir / "pygain.ssd", "--fmu-dir", pygain_dir, "--stop", 5, "--step", 0.1,
         "--set", "Controller.elevation_demand=1", "--set", "PyGain.k=3", "--output", out],
        {"LD_PRELOAD": libpython()},
    )
    assert p.returncode == 0, p.stderr
    r = read_csv(out)
    assert len(r["time"]) == 51
    # PyGain steps after the drive (declaration order; the drive has no feedthrough), so its
    # output is k times the drive's angle at the same communication point.
    np.testing.assert_allclose(r["PyGain.y"][1:], 3.0 * r["ElevationDrive.angle"][1:], rtol=1e-12)
    assert r["ElevationDrive.angle"][-1] > 0.05


def test_master_ends_cleanly_when_a_foreign_fmu_asks_to_terminate_and_keeps_the_rows(pygain_dir, aerostat):
    # pythonfmu answers the failing step with fmi2Discard and fmi2Terminated = true: the FMI 2.0
    # early end, which the master (like fmpy) takes as the end of the run at that time.
    out = pygain_dir / "fail.csv"
    p = run_aerostat(
        ["run", pygain_dir / "pygain.ssd", "--fmu-dir", pygain_dir, "--stop", 5, "--step", 0.1,
         "--set", "Controller.elevation_demand=1", "--set", "PyGain.fail_time=0.5", "--output", out],
        {"LD_PRELOAD": libpython()},
    )
    assert p.returncode == 0, p.stderr
    said = p.stdout + p.stderr
    print(said)
    for needle in ["PyGain", "end the simulation", "t = 0.5"]:
        assert needle in said, said
    r = read_csv(out)
    # rows 0 ... 0.5, none repeated
    np.testing.assert_allclose(r["time"], np.arange(0, 0.55, 0.1), atol=1e-12)


def test_master_rejects_a_bad_parameter_with_a_message_and_nonzero_exit(tmp_path, aerostat):
    p = run_aerostat(["run", ROOT / "examples" / "elevation-step.ssd", "--set", "ElevationDrive.gear_ratio=nan",
                      "--output", tmp_path / "x.csv"])
    assert p.returncode != 0
    assert "gear_ratio" in p.stderr and "fmi2SetReal" in p.stderr and "not finite" in p.stderr, p.stderr


def test_master_reports_a_missing_fmu(tmp_path, aerostat):
    p = run_aerostat(["run", ROOT / "examples" / "elevation-step.ssd", "--fmu-dir", tmp_path, "--output", tmp_path / "x.csv"])
    assert p.returncode != 0
    assert "Controller" in p.stderr and "cannot open" in p.stderr, p.stderr
