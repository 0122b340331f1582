"""The whole aerostat as one FMU (`cargo xtask package-system examples/aerostat-midsummer.ssd` ->
target/fmu-system/aerostat-midsummer.fmu, master/system-fmu) in independent tools, against
`aerostat run` of the same SSD with the same rates.

Window: 0-400 s from the SSD's start (03:30 UTC, 21 June): parked at night, then sunrise at
03:35:00 (t = 300 s), the array lighting up and the controller starting to track: 8000 base steps
of 0.05 s, the Thermal FMU stepping every 20 s, SolarArray and Tether every 1 s. The full day
(62400 s) is `AEROSTAT_SYSTEM_FMU_FULL=1 pytest tests/python/test_system_fmu.py -k full_day`.

Every comparison is exact (==, bit for bit): the system FMU runs the same `Execution` as
`aerostat run`, and the CSV's shortest round-trip decimals are the doubles themselves.

At the end the "system FMU x tool" table is printed (conftest) and written to
results/system-fmu-matrix.md.
"""
from __future__ import annotations

import csv
import os
import pathlib
import shutil
import subprocess
import sys
import zipfile

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

from conftest import AEROSTAT, FMU_DIR, ROOT, TARGET, libpython

SSD = ROOT / "examples" / "aerostat-midsummer.ssd"
SYSTEM_FMU = TARGET / "fmu-system" / "aerostat-midsummer.fmu"
RATES = ["--step", "0.05", "--component-step", "SolarArray=1", "--component-step", "Tether=1",
         "--component-step", "Thermal=20"]
STOP = 400.0
H = 1.0  # communication step of the importers: 20 base steps per fmi2DoStep
# system output -> the component output it is connected to (the SSD's system interface)
OUTPUTS = {
    "array_power": "SolarArray.total_power",
    "array_energy": "SolarArray.energy",
    "actuator_power": "AzimuthDrive.total_power",
    "actuator_energy": "AzimuthDrive.energy",
    "elevation_power": "ElevationDrive.electrical_power",
    "pointing_error_deg": "Controller.pointing_error_deg",
    "superpressure": "Thermal.superpressure",
    "tension_top": "Tether.tension_top",
    "tether_inclination_deg": "Tether.inclination_deg",
}

MATRIX: dict[str, str] = {}


def matrix_markdown():
    rows = ["| system FMU × tool (aerostat-midsummer 0-400 s unless named) | result |", "|---|---|"]
    rows += [f"| {k} | {v} |" for k, v in MATRIX.items()]
    return "\n".join(rows)


def record(tool, text):
    MATRIX[tool] = text


@pytest.fixture(scope="module")
def system_fmu():
    assert SYSTEM_FMU.exists(), f"{SYSTEM_FMU} missing: run `cargo xtask package-system {SSD.relative_to(ROOT)}`"
    return SYSTEM_FMU


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """`aerostat run` of the SSD, a row every second (row k at t = k s, row 0 after initialisation)."""
    out = tmp_path_factory.mktemp("sysref") / "ref.csv"
    p = subprocess.run([str(AEROSTAT), "run", str(SSD), "--fmu-dir", str(FMU_DIR), *RATES, "--stop", str(STOP),
                        "--output-interval", "1", "--output", str(out)], capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 0, p.stderr
    return read_csv(out)


def assert_bitwise(tool, got, ref, rows):
    """`got[name]` (one value per second from t = 0) equals the reference column exactly."""
    worst = []
    for name, column in OUTPUTS.items():
        a = np.asarray(got[name][:rows], dtype=float)
        b = ref[column][:rows]
        assert a.shape == b.shape, f"{tool}: {name}: {a.shape} rows, reference {b.shape}"
        diff = np.flatnonzero(a != b)
        if diff.size:
            k = diff[0]
            worst.append(f"{name} row {k}: {a[k]!r} != {b[k]!r}")
    assert not worst, f"{tool} differs from aerostat run: " + "; ".join(worst)
    # the window is not trivial: the array lit up and the tether is taut
    assert ref["SolarArray.total_power"][:rows].max() > 1e3
    assert ref["Tether.tension_top"][:rows].min() > 1e5


def test_fmpy_validates_the_system_fmu(system_fmu):
    problems = validate_fmu(str(system_fmu))
    assert problems == [], problems
    md = read_model_description(str(system_fmu))
    names = {v.name: v for v in md.modelVariables}
    assert md.coSimulation.modelIdentifier == "AerostatSystem"
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate
    for o in OUTPUTS:
        assert names[o].causality == "output", o
    assert names["gust_speed"].causality == "input" and names["gust_speed"].unit == "m/s"
    # every component parameter, its start the SSD's binding (Tether.lift_offset is bound to 348288.6 N)
    assert names["Tether.lift_offset"].causality == "parameter"
    assert float(names["Tether.lift_offset"].start) == 348288.6
    assert md.defaultExperiment.stepSize == "0.05"
    record("fmpy validate_fmu", f"valid, {len(md.modelVariables)} variables")


def test_fmpy_simulate_fmu_agrees_bit_for_bit_with_aerostat_run(system_fmu, reference):
    r = simulate_fmu(str(system_fmu), stop_time=STOP, step_size=H, output_interval=H, output=list(OUTPUTS))
    rows = int(STOP / H) + 1
    assert len(r) == rows
    assert_bitwise("fmpy simulate_fmu", {n: r[n] for n in OUTPUTS}, reference, rows)
    record("fmpy simulate_fmu (h = 1 s)", f"bit for bit, {rows} rows x {len(OUTPUTS)} outputs")


def test_a_component_parameter_set_on_the_system_fmu_is_aerostat_runs_set(system_fmu, tmp_path):
    """Tether.lift_offset (fixed) and Controller.elevation_gain (tunable) set before
    initialisation equal `aerostat run --set` of both, bit for bit; the tether changes."""
    sets = {"Tether.lift_offset": 300000.0, "Controller.elevation_gain": 2000.0}
    stop = 60.0
    out = tmp_path / "set.csv"
    p = subprocess.run([str(AEROSTAT), "run", str(SSD), "--fmu-dir", str(FMU_DIR), *RATES, "--stop", str(stop),
                        "--output-interval", "1", "--output", str(out),
                        *[a for k, v in sets.items() for a in ("--set", f"{k}={v!r}")]],
                       capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 0, p.stderr
    ref = read_csv(out)
    r = simulate_fmu(str(system_fmu), stop_time=stop, step_size=H, output_interval=H, output=list(OUTPUTS),
                     start_values=sets)
    for o, c in OUTPUTS.items():
        assert np.array_equal(r[o], ref[c]), f"{o} differs from {c} with {sets}"
    base = simulate_fmu(str(system_fmu), stop_time=stop, step_size=H, output_interval=H, output=["tension_top"])
    assert abs(r["tension_top"][-1] - base["tension_top"][-1]) > 1e3  # 48 kN more net lift pulls harder
    record("fmpy: Tether.lift_offset, Controller.elevation_gain set as start values", "bit for bit with aerostat run --set")


def test_a_tunable_parameter_changed_mid_run_reaches_the_inner_fmu_and_a_fixed_one_is_refused(system_fmu,
                                                                                               reference):
    s, vrs, unzipped = fmpy_slave(system_fmu)
    out = [vrs[n] for n in OUTPUTS]
    try:
        s.instantiate()
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.exitInitializationMode()
        rows = [s.getReal(out)]
        for k in range(int(STOP / H)):
            if k == 200:
                s.setReal([vrs["Controller.elevation_gain"]], [100.0])  # tunable: from 1630 to 100
                with pytest.raises(Exception):
                    s.setReal([vrs["Tether.lift_offset"]], [1.0])  # fixed after initialisation
            s.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
            rows.append(s.getReal(out))
        s.terminate()
    finally:
        s.freeInstance()
        shutil.rmtree(unzipped, ignore_errors=True)
    a = np.array(rows)
    j = list(OUTPUTS).index("elevation_power")
    ref = reference["ElevationDrive.electrical_power"][: len(a)]
    assert np.array_equal(a[:201, j], ref[:201])  # unchanged before
    assert not np.array_equal(a[201:, j], ref[201:])  # the weak gain drives the elevation motor otherwise
    record("fmpy: a tunable parameter set mid-run; a fixed one refused", "takes effect from the next step; fmi2Error")


def test_the_fmi3_twin_is_valid_and_agrees_bit_for_bit(system_fmu, reference):
    fmu3 = system_fmu.with_name("aerostat-midsummer-fmi3.fmu")
    assert fmu3.exists(), f"{fmu3} missing: cargo xtask package-system writes it beside {system_fmu.name}"
    assert validate_fmu(str(fmu3)) == []
    md = read_model_description(str(fmu3))
    assert md.fmiVersion == "3.0" and md.coSimulation.modelIdentifier == "AerostatSystem"
    r = simulate_fmu(str(fmu3), stop_time=STOP, step_size=H, output_interval=H, output=list(OUTPUTS))
    rows = int(STOP / H) + 1
    assert_bitwise("fmpy FMI 3.0", {n: r[n] for n in OUTPUTS}, reference, rows)
    record("fmpy simulate_fmu: the FMI 3.0 twin (h = 1 s)", f"valid; bit for bit, {rows} rows x {len(OUTPUTS)} outputs")


OTHER_RATES = {  # scripts/aerostat-gust.sh, scripts/aerostat-limit.sh
    "aerostat-gust": ["--step", "0.05", "--component-step", "Tether=0.1", "--component-step", "SolarArray=1",
                      "--component-step", "Thermal=20"],
    "aerostat-limit": RATES,
}


@pytest.mark.parametrize("name", sorted(OTHER_RATES))
def test_the_other_coupled_ssds_as_one_fmu_agree_bit_for_bit(name, tmp_path):
    """aerostat-gust (11:37 UTC, dynamic tether, tracking) and aerostat-limit, 60 s each."""
    fmu = TARGET / "fmu-system" / f"{name}.fmu"
    assert fmu.exists(), f"{fmu} missing: run `cargo xtask package-system examples/{name}.ssd`"
    stop = 60.0
    out = tmp_path / "ref.csv"
    p = subprocess.run([str(AEROSTAT), "run", str(ROOT / "examples" / f"{name}.ssd"), "--fmu-dir", str(FMU_DIR),
                        *OTHER_RATES[name], "--stop", str(stop), "--output-interval", "1", "--output", str(out)],
                       capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 0, p.stderr
    ref = read_csv(out)
    assert validate_fmu(str(fmu)) == []
    r = simulate_fmu(str(fmu), stop_time=stop, step_size=H, output_interval=H, output=list(OUTPUTS))
    for o, c in OUTPUTS.items():
        assert np.array_equal(r[o], ref[c]), f"{name}: {o} differs from {c}"
    assert ref["Tether.tension_top"].min() > 1e5
    record(f"fmpy simulate_fmu: {name} as one FMU, 0-60 s", "valid; bit for bit with aerostat run")


def fmpy_slave(fmu, name="sys"):
    md = read_model_description(str(fmu))
    unzipped = extract(str(fmu))
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier=md.coSimulation.modelIdentifier,
                  instanceName=name)
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    return s, vrs, unzipped


def test_save_and_restore_mid_run_reproduces_the_run_bit_for_bit(system_fmu, reference):
    s, vrs, unzipped = fmpy_slave(system_fmu)
    out = [vrs[n] for n in OUTPUTS]
    try:
        s.instantiate()
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.exitInitializationMode()
        rows = [s.getReal(out)]
        t = 0.0
        saved = None
        for k in range(int(STOP / H)):
            if k == 250:  # mid-run, before sunrise: save, serialise
                state = s.getFMUstate()
                saved = s.serializeFMUstate(state)
                s.freeFMUstate(state)
            s.doStep(currentCommunicationPoint=t, communicationStepSize=H)
            t += H
            rows.append(s.getReal(out))
        first = np.array(rows)
        # back to t = 250 s from the bytes, and the same 150 s again
        state = s.deSerializeFMUstate(saved)
        s.setFMUstate(state)
        s.freeFMUstate(state)
        t = 250.0
        again = []
        for _ in range(150):
            s.doStep(currentCommunicationPoint=t, communicationStepSize=H)
            t += H
            again.append(s.getReal(out))
        s.terminate()
    finally:
        s.freeInstance()
        shutil.rmtree(unzipped, ignore_errors=True)
    assert len(saved) > 1000  # seven FMUs' states and the schedule
    assert np.array_equal(np.array(again), first[251:]), "the restored run differs"
    assert_bitwise("fmpy FMU2Slave", {n: first[:, i] for i, n in enumerate(OUTPUTS)}, reference, len(first))
    record("fmpy FMU2Slave: save at 250 s, serialise, restore, rerun", f"bit for bit ({len(saved)} bytes of state)")


def test_a_step_that_is_not_a_multiple_of_the_base_step_is_discarded_with_a_message(system_fmu, capfd):
    from fmpy.fmi2 import fmi2Discard

    s, vrs, unzipped = fmpy_slave(system_fmu)
    try:
        s.instantiate()  # fmpy's default logger prints the FMU's messages
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.exitInitializationMode()
        with pytest.raises(Exception) as e:
            s.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.07)
        assert getattr(e.value, "status", fmi2Discard) == fmi2Discard, e.value
        s.terminate()
    finally:
        s.freeInstance()
        shutil.rmtree(unzipped, ignore_errors=True)
    log = capfd.readouterr().out
    assert "[DISCARD]" in log and "0.07" in log and "base step 0.05" in log, log
    record("fmpy: doStep of 0.07 s", "fmi2Discard, the message names 0.07 s and the 0.05 s base step")


# ---------------------------------------------------------------------------- the system FMU in a system

NESTED_SSD = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
  xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="nested">
  <ssd:System name="Grid">
    <ssd:Elements>
      <ssd:Component name="Aerostat" source="resources/aerostat-midsummer.fmu">
        <ssd:Connectors>
          <ssd:Connector name="array_power" kind="output"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="tension_top" kind="output"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
      <ssd:Component name="PyGain" source="resources/PyGain.fmu">
        <ssd:Connectors>
          <ssd:Connector name="u" kind="input"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="y" kind="output"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="Aerostat" startConnector="array_power" endElement="PyGain" endConnector="u"/>
    </ssd:Connections>
  </ssd:System>
</ssd:SystemStructureDescription>
"""
GAIN = 3.0
PYGAIN_DEFAULT_K = 2.0  # tests/python/pythonfmu_src/PyGain.py


@pytest.fixture(scope="module")
def nested_ssp(system_fmu, tmp_path_factory):
    """The system FMU beside a third-party FMU (pythonfmu's PyGain: y = k u), fed its array power."""
    d = tmp_path_factory.mktemp("nested")
    src = ROOT / "tests" / "python" / "pythonfmu_src" / "PyGain.py"
    subprocess.run([sys.executable, "-m", "pythonfmu", "build", "-f", str(src), "-d", str(d)], check=True,
                   capture_output=True)
    ssp = d / "nested.ssp"
    with zipfile.ZipFile(ssp, "w") as z:
        z.writestr("SystemStructure.ssd", NESTED_SSD)
        z.write(system_fmu, "resources/aerostat-midsummer.fmu")
        z.write(d / "PyGain.fmu", "resources/PyGain.fmu")
    return ssp


def test_aerostat_runs_the_system_fmu_beside_a_pythonfmu_fmu(nested_ssp, reference, tmp_path):
    out = tmp_path / "nested.csv"
    p = subprocess.run([str(AEROSTAT), "run", str(nested_ssp), "--step", str(H), "--stop", str(STOP),
                        "--set", f"PyGain.k={GAIN}", "--output", str(out)],
                       capture_output=True, text=True, cwd=ROOT, env={**os.environ, "LD_PRELOAD": libpython()})
    assert p.returncode == 0, p.stderr[-3000:]
    r = read_csv(out)
    rows = int(STOP / H) + 1
    assert np.array_equal(r["Aerostat.array_power"], reference["SolarArray.total_power"][:rows])
    assert np.array_equal(r["Aerostat.tension_top"], reference["Tether.tension_top"][:rows])
    # PyGain steps after the aerostat (no feedthrough from the system FMU): y = k * power at the step's end
    assert np.array_equal(r["PyGain.y"][1:], GAIN * r["Aerostat.array_power"][1:])
    record("aerostat run: inside an SSP beside pythonfmu's PyGain", "bit for bit with the SSD run; PyGain y = 3 P")


def test_ecos_runs_the_system_fmu_beside_a_pythonfmu_fmu(nested_ssp, reference):
    ecospy = pytest.importorskip("ecospy", reason="ecospy cannot load (Debian's libtbb12 missing?)")
    EcosLib, EcosSimulation = ecospy.EcosLib, ecospy.EcosSimulation

    EcosLib.set_log_level("warn")
    rows = []
    with EcosSimulation(ssp_path=str(nested_ssp), step_size=H) as sim:
        assert sim.init(0.0, None), "ecos init failed"

        def read():
            rows.append([sim.get_real("Aerostat::array_power"), sim.get_real("Aerostat::tension_top"),
                         sim.get_real("PyGain::y")])

        read()
        for _ in range(int(STOP / H)):
            sim.step(1)
            read()
        sim.terminate()
    a = np.array(rows)
    n = len(a)
    assert n == int(STOP / H) + 1
    # outputs without direct feedthrough: ecos's row k is the master's row k
    assert np.array_equal(a[:, 0], reference["SolarArray.total_power"][:n])
    assert np.array_equal(a[:, 1], reference["Tether.tension_top"][:n])
    # ecos steps both from the values transferred after the previous step: y(k) = k_default P(k - 1)
    assert np.array_equal(a[1:, 2], PYGAIN_DEFAULT_K * a[:-1, 0])
    assert a[:, 2].max() > 2e3
    record("ecos 0.7.2: inside an SSP beside pythonfmu's PyGain", "bit for bit with the SSD run; PyGain y = 2 P one step later")


FAILING_SSD = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
  xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="pygain-drive">
  <ssd:System name="PyGainDrive">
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
    <ssd:Annotations>
      <ssc:Annotation type="org.aerostat-fmi.system-interface">
        <sif:SystemInterface xmlns:sif="urn:aerostat-fmi:system-interface">
          <sif:Connectors><sif:Connector name="y" kind="output"><sif:Real/></sif:Connector></sif:Connectors>
          <sif:Connections><sif:Connection startElement="PyGain" startConnector="y" endConnector="y"/></sif:Connections>
        </sif:SystemInterface>
      </ssc:Annotation>
    </ssd:Annotations>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="2"/>
</ssd:SystemStructureDescription>
"""


def test_an_inner_fmu_ending_the_run_is_the_system_fmus_status_with_its_name_call_and_time(tmp_path, capfd):
    """A system FMU holding pythonfmu's PyGain, which ends the simulation (fmi2Discard +
    fmi2Terminated) at its fail_time: the system FMU's doStep says so, naming PyGain, the call and
    the time, and reports fmi2Terminated and the last successful time."""
    from fmpy.fmi2 import fmi2Discard, fmi2LastSuccessfulTime, fmi2Terminated

    fmus = tmp_path / "fmus"
    fmus.mkdir()
    src = ROOT / "tests" / "python" / "pythonfmu_src" / "PyGain.py"
    subprocess.run([sys.executable, "-m", "pythonfmu", "build", "-f", str(src), "-d", str(fmus)], check=True,
                   capture_output=True)
    for f in ["Controller.fmu", "ElevationDrive.fmu"]:
        shutil.copy(FMU_DIR / f, fmus / f)
    ssd = tmp_path / "pygain-drive.ssd"
    ssd.write_text(FAILING_SSD)
    xtask = TARGET / "release" / "xtask"
    assert xtask.exists(), f"{xtask} missing: run `cargo xtask package-system ...` once"
    p = subprocess.run([str(xtask), "package-system", str(ssd), "--step", "0.05", "--fmu-dir", str(fmus)],
                       capture_output=True, text=True, cwd=ROOT, env={**os.environ, "LD_PRELOAD": libpython()})
    assert p.returncode == 0, p.stderr[-3000:]
    fmu = TARGET / "fmu-system" / "pygain-drive.fmu"
    assert validate_fmu(str(fmu)) == []
    s, vrs, unzipped = fmpy_slave(fmu)
    try:
        s.instantiate()
        s.setupExperiment(startTime=0.0)
        s.setReal([vrs["PyGain.fail_time"]], [0.5])
        s.setReal([vrs["Controller.elevation_demand"]], [1.0]) if "Controller.elevation_demand" in vrs else None
        s.enterInitializationMode()
        s.exitInitializationMode()
        s.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.25)
        with pytest.raises(Exception) as e:
            s.doStep(currentCommunicationPoint=0.25, communicationStepSize=0.5)
        assert getattr(e.value, "status", fmi2Discard) == fmi2Discard, e.value
        assert s.getBooleanStatus(fmi2Terminated)
        reached = s.getRealStatus(fmi2LastSuccessfulTime)
        s.terminate()
    finally:
        s.freeInstance()
        shutil.rmtree(unzipped, ignore_errors=True)
    log = capfd.readouterr().out
    assert "PyGain" in log and "fmi2DoStep" in log and "t = 0.5" in log, log
    assert 0.25 < reached <= 0.75, reached
    record("fmpy: an inner FMU (PyGain) ends the run at 0.5 s", f"fmi2Discard + fmi2Terminated, last successful time {reached} s, log names PyGain, fmi2DoStep, t = 0.5")


@pytest.mark.skipif(os.environ.get("AEROSTAT_SYSTEM_FMU_FULL") != "1", reason="the full day: AEROSTAT_SYSTEM_FMU_FULL=1")
def test_full_day_in_fmpy_agrees_bit_for_bit(system_fmu, tmp_path):
    stop = 62400.0
    out = tmp_path / "day.csv"
    p = subprocess.run([str(AEROSTAT), "run", str(SSD), "--fmu-dir", str(FMU_DIR), *RATES, "--stop", str(stop),
                        "--output-interval", "60", "--output", str(out)], capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 0, p.stderr
    ref = read_csv(out)
    r = simulate_fmu(str(system_fmu), stop_time=stop, step_size=60.0, output_interval=60.0, output=list(OUTPUTS))
    assert_bitwise("fmpy full day", {n: r[n] for n in OUTPUTS}, ref, len(r))
    record("fmpy simulate_fmu, the full day (h = 60 s)", "bit for bit")
