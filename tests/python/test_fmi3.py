"""The FMI 3.0 twins (`target/fmu3/<Id>-fmi3.fmu`, written by `cargo xtask package` from the same
declarations and the same shared library as the FMI 2.0 FMUs): valid for fmpy, and the same run as
the FMI 2.0 twin in fmpy, bit for bit; FMU state saved and restored in FMI 3.0 reproduces the run;
the instantiation token and the FMI 3.0 boolean are checked at the C boundary. Then the FMI 3.0
table of the interop matrix: each twin's default experiment in every importer and on every
platform against its FMI 2.0 twin's reference CSV (aerostat, fmpy, ecos, the fmi crate on
x86_64-linux bit for bit; aarch64-linux under qemu-user and x86_64-windows under Wine within
interop.TOLERANCE["fmu3-platform"]; darwin noted as not run).

    pytest tests/python/test_fmi3.py     # after `cargo xtask package`
"""
import ctypes
import os
import pathlib
import shutil
import subprocess
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

import interop as I
from conftest import FMU_DIR, ROOT, TARGET, all_fmus

FMU3_DIR = TARGET / "fmu3"
FMUS = [f.stem for f in all_fmus()]


def fmu3(name):
    path = FMU3_DIR / f"{name}-fmi3.fmu"
    assert path.exists(), f"{path} not packaged: run `cargo xtask package`"
    return path


@pytest.mark.parametrize("fmu", FMUS)
def test_fmpy_validates_the_fmi3_twin(fmu):
    assert validate_fmu(str(fmu3(fmu))) == []
    md = read_model_description(str(fmu3(fmu)), validate=True)
    assert md.fmiVersion == "3.0" and md.coSimulation.modelIdentifier == fmu
    md2 = read_model_description(str(FMU_DIR / f"{fmu}.fmu"))
    # the same variables (and `time`), the same value references, the same defaults
    twin = {v.name: (v.valueReference, v.causality, v.start) for v in md2.modelVariables}
    own = {v.name: (v.valueReference, v.causality, v.start) for v in md.modelVariables if v.name != "time"}
    assert own.keys() == twin.keys()
    for name, (vr, causality, start) in own.items():
        assert (vr, causality) == twin[name][:2], name
        if start is not None:
            assert str(start).lower() == str(twin[name][2]).lower(), name
    assert [v.causality for v in md.modelVariables if v.name == "time"] == ["independent"]
    assert md.defaultExperiment.stopTime == md2.defaultExperiment.stopTime


@pytest.mark.parametrize("fmu", FMUS)
def test_the_fmi3_twin_runs_the_fmi2_run_bit_for_bit_in_fmpy(fmu):
    md = read_model_description(str(FMU_DIR / f"{fmu}.fmu"))
    de = md.defaultExperiment
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    kw = dict(start_time=float(de.startTime), stop_time=float(de.stopTime), output_interval=float(de.stepSize),
              output=outputs)
    r2 = simulate_fmu(str(FMU_DIR / f"{fmu}.fmu"), **kw)
    r3 = simulate_fmu(str(fmu3(fmu)), **kw)
    assert len(r3) == len(r2) > 1
    assert np.array_equal(r3["time"], r2["time"])
    for name in outputs:
        a, b = np.asarray(r2[name], dtype=float), np.asarray(r3[name], dtype=float)
        assert np.array_equal(a.view(np.uint64), b.view(np.uint64)), f"{fmu}.{name}: FMI 3.0 differs from FMI 2.0"


# Inputs away from the start values: four FMUs hold their equilibrium at the operating point in their
# default experiments (their reference CSVs are constant), so each twin also runs driven.
DRIVEN = {
    "ElevationDrive": {"voltage": 24.0},
    "AzimuthDrive": {"torque_demand": 2.0e4, "disturbance_torque": -500.0},
    "Controller": {"elevation_demand": 0.5, "sun_elevation": 0.6, "sun_azimuth": 2.0, "azimuth_measured": 1.0},
    "SolarArray": {"direct_irradiance": 950.0, "diffuse_irradiance": 80.0, "reflected_irradiance": 40.0,
                   "pointing_error": 0.05, "sun_elevation": 0.9},
}


@pytest.mark.parametrize("fmu", sorted(DRIVEN))
def test_the_driven_fmi3_twin_runs_the_fmi2_run_bit_for_bit(fmu):
    md = read_model_description(str(FMU_DIR / f"{fmu}.fmu"))
    de = md.defaultExperiment
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    kw = dict(start_time=float(de.startTime), stop_time=float(de.stopTime), output_interval=float(de.stepSize),
              output=outputs, start_values=DRIVEN[fmu])
    r2 = simulate_fmu(str(FMU_DIR / f"{fmu}.fmu"), **kw)
    r3 = simulate_fmu(str(fmu3(fmu)), **kw)
    at_rest = simulate_fmu(str(FMU_DIR / f"{fmu}.fmu"), **{k: v for k, v in kw.items() if k != "start_values"})
    driven = [n for n in outputs if not np.array_equal(np.asarray(r2[n], dtype=float), np.asarray(at_rest[n], dtype=float))]
    assert len(driven) >= 2, f"{fmu}: the inputs should move the outputs ({driven})"
    for name in outputs:
        a, b = np.asarray(r2[name], dtype=float), np.asarray(r3[name], dtype=float)
        assert np.array_equal(a.view(np.uint64), b.view(np.uint64)), f"{fmu}.{name}: FMI 3.0 differs from FMI 2.0"


@pytest.mark.parametrize("fmu", ["ElevationDrive", "Thermal"])
def test_fmi3_state_restored_mid_run_reproduces_the_run(fmu):
    """fmi3GetFMUState / fmi3SerializeFMUState, fmpy's FMU3Slave."""
    from fmpy import extract
    from fmpy.fmi3 import FMU3Slave

    md = read_model_description(str(fmu3(fmu)))
    unzipped = extract(str(fmu3(fmu)))
    f = FMU3Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier=md.coSimulation.modelIdentifier,
                  instanceName="s")
    vr = {v.name: v.valueReference for v in md.modelVariables}
    watched = [vr[v.name] for v in md.modelVariables if v.causality == "output" and v.type == "Float64"]
    h = float(md.defaultExperiment.stepSize)
    f.instantiate()
    f.enterInitializationMode(startTime=0.0)
    f.exitInitializationMode()
    t = 0.0
    for _ in range(3):
        f.doStep(t, h)
        t += h
    state = f.getFMUState()
    blob = f.serializeFMUState(state)
    first = []
    for k in range(3):
        f.doStep(t + k * h, h)
        first.append(f.getFloat64(watched))
    for restore in (lambda: f.setFMUState(state), lambda: f.setFMUState(f.deserializeFMUState(blob))):
        restore()
        again = []
        for k in range(3):
            f.doStep(t + k * h, h)
            again.append(f.getFloat64(watched))
        assert np.array_equal(np.array(again).view(np.uint64), np.array(first).view(np.uint64))
    assert f.getFloat64([1_000_000]) == [(t + 2 * h) + h], "time reads the instance's time (the last step's end)"
    f.freeFMUState(state)
    f.terminate()
    f.freeInstance()


LOGGER = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p)


def library(fmu, tmp_path):
    with zipfile.ZipFile(fmu3(fmu)) as z:
        z.extract(f"binaries/x86_64-linux/{fmu}.so", tmp_path)
    return ctypes.CDLL(str(tmp_path / "binaries" / "x86_64-linux" / f"{fmu}.so"))


def test_a_wrong_instantiation_token_is_refused_naming_both(tmp_path):
    lib = library("ElevationDrive", tmp_path)
    messages = []
    logger = LOGGER(lambda env, status, category, message: messages.append((status, message.decode())))
    inst = lib.fmi3InstantiateCoSimulation
    inst.restype = ctypes.c_void_p
    inst.argtypes = [ctypes.c_char_p, ctypes.c_char_p, ctypes.c_char_p, ctypes.c_bool, ctypes.c_bool, ctypes.c_bool,
                     ctypes.c_bool, ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p, LOGGER, ctypes.c_void_p]
    token = read_model_description(str(fmu3("ElevationDrive"))).guid
    assert inst(b"e", b"{not-the-token}", None, False, False, False, False, None, 0, None, logger, None) is None
    assert messages and messages[-1][0] == 3 and "{not-the-token}" in messages[-1][1] and token in messages[-1][1]
    ok = inst(b"e", token.encode(), None, False, False, False, False, None, 0, None, logger, None)
    assert ok
    lib.fmi3FreeInstance.argtypes = [ctypes.c_void_p]
    lib.fmi3FreeInstance(ok)


def test_a_boolean_byte_other_than_0_or_1_is_refused(tmp_path):
    """fmi3Boolean is C's bool: a foreign byte 2 is no value, refused naming the variable."""
    fmu = "Controller"
    md = read_model_description(str(fmu3(fmu)))
    boolean = next(v for v in md.modelVariables if v.type == "Boolean" and v.causality in ("input", "parameter"))
    lib = library(fmu, tmp_path)
    messages = []
    logger = LOGGER(lambda env, status, category, message: messages.append(message.decode()))
    inst = lib.fmi3InstantiateCoSimulation
    inst.restype = ctypes.c_void_p
    inst.argtypes = [ctypes.c_char_p, ctypes.c_char_p, ctypes.c_char_p, ctypes.c_bool, ctypes.c_bool, ctypes.c_bool,
                     ctypes.c_bool, ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p, LOGGER, ctypes.c_void_p]
    c = inst(b"c", md.guid.encode(), None, False, False, False, False, None, 0, None, logger, None)
    setb = lib.fmi3SetBoolean
    setb.argtypes = [ctypes.c_void_p, ctypes.POINTER(ctypes.c_uint32), ctypes.c_size_t, ctypes.POINTER(ctypes.c_uint8),
                     ctypes.c_size_t]
    vr = (ctypes.c_uint32 * 1)(boolean.valueReference)
    assert setb(c, vr, 1, (ctypes.c_uint8 * 1)(2), 1) == 3
    assert boolean.name in messages[-1] and "2" in messages[-1], messages
    assert setb(c, vr, 1, (ctypes.c_uint8 * 1)(1), 1) == 0
    lib.fmi3FreeInstance.argtypes = [ctypes.c_void_p]
    lib.fmi3FreeInstance(c)


def test_the_fmi3_archives_carry_the_fmi3_platform_folders():
    for fmu in FMUS:
        with zipfile.ZipFile(fmu3(fmu)) as z:
            names = set(z.namelist())
        assert f"binaries/x86_64-linux/{fmu}.so" in names
        with zipfile.ZipFile(FMU_DIR / f"{fmu}.fmu") as z:
            fmi2 = set(z.namelist())
        # every platform the FMI 2.0 twin carries, under its FMI 3.0 name
        if f"binaries/win64/{fmu}.dll" in fmi2:
            assert f"binaries/x86_64-windows/{fmu}.dll" in names
        if f"binaries/darwin64/{fmu}.dylib" in fmi2:
            assert {f"binaries/x86_64-darwin/{fmu}.dylib", f"binaries/aarch64-darwin/{fmu}.dylib"} <= names


# ---------------------------------------------------------------------------- FMI 3.0 x platform x importer
# Each FMI 3.0 twin's default experiment, alone at its start values, against its FMI 2.0 twin's
# reference CSV `fmus/*/<Id>_ref.csv` (written by `aerostat run` of the FMI 2.0 FMU): bit for bit
# on x86_64-linux, within interop.TOLERANCE["fmu3-platform"] elsewhere. Every cell goes into the
# interop matrix's FMI 3.0 table.

# Rows of a reference CSV, about (xtask's REFERENCE_ROWS): the output interval of the run.
REFERENCE_ROWS = 120.0
AARCH64_TRIPLE = "aarch64-unknown-linux-gnu"
AARCH64_RUNNER = TARGET / AARCH64_TRIPLE / "release" / "examples" / "run_ssd"
QEMU = shutil.which("qemu-aarch64")
AARCH64_SYSROOT = pathlib.Path("/usr/aarch64-linux-gnu")


def reference_path(fmu):
    path = next(ROOT.glob(f"fmus/*/{fmu}_ref.csv"), None)
    assert path is not None, f"no fmus/*/{fmu}_ref.csv: run `cargo xtask reference`"
    return path


def reference_window(fmu):
    """(start, stop, step, output interval) of the run that wrote the reference CSV (xtask)."""
    de = read_model_description(str(fmu3(fmu))).defaultExperiment
    start, stop, h = float(de.startTime), float(de.stopTime), float(de.stepSize)
    return start, stop, h, h * max(round((stop - start) / h / REFERENCE_ROWS), 1.0)


def single_fmu3_ssd(path, fmu):
    path.write_text(
        '<?xml version="1.0" encoding="UTF-8"?>\n<ssd:SystemStructureDescription '
        'xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="r">'
        f'<ssd:System name="R"><ssd:Elements><ssd:Component name="{fmu}" source="resources/{fmu}-fmi3.fmu"/>'
        "</ssd:Elements></ssd:System></ssd:SystemStructureDescription>\n")
    return path


def unprefixed(csv_text, fmu):
    """A master CSV with its `Id.` column prefixes dropped (as xtask writes the reference)."""
    header, rest = csv_text.split("\n", 1)
    return ",".join(h.removeprefix(f"{fmu}.") for h in header.split(",")) + "\n" + rest


def bits_against_reference(fmu, times, cols):
    """(values compared, values whose bits differ, the first difference) of `cols` {variable:
    values at `times`} against the reference CSV."""
    ref = I.read_csv(reference_path(fmu))
    assert np.array_equal(np.asarray(times, dtype=float), ref["time"]), f"{fmu}: other times than the reference's"
    compared, differing, first = 0, 0, None
    for k in ref:
        if k == "time":
            continue
        a, b = np.asarray(cols[k], dtype=float), ref[k]
        bad = np.flatnonzero(a.view(np.uint64) != b.view(np.uint64))
        compared += len(b)
        differing += len(bad)
        if len(bad) and first is None:
            i = bad[0]
            first = f"{k} at t = {ref['time'][i]}: {a[i]!r} vs {b[i]!r}"
    return compared, differing, first


def note_bits(fmu, tool, compared, differing, first):
    ncols = len(I.read_csv(reference_path(fmu))) - 1
    if differing == 0:
        I.note("fmu3", fmu, tool, f"bit for bit ({ncols} cols x {compared // ncols} rows)")
    else:
        I.note("fmu3", fmu, tool, f"FAILS: {differing} of {compared} values differ, first {first}")
    assert differing == 0, f"{fmu}-fmi3 in {tool}: {differing} of {compared} values differ, first {first}"


def tolerance_cell(fmu, tool, times, cols):
    """interop.check of `cols` against the reference within TOLERANCE["fmu3-platform"], each
    column's difference measured as test_platforms.py measures the win64 FMUs' (against its
    largest magnitude, at least 1e-9; Thermal's energy-ledger residual, rounding noise itself,
    against the energy it balances)."""
    import test_platforms as P

    ref = I.read_csv(reference_path(fmu))
    assert len(times) == len(ref["time"]) and np.allclose(times, ref["time"], rtol=0, atol=1e-9)
    columns = [k for k in ref if k != "time"]
    d, col = P.worst_relative(ref, cols, columns)
    compared, differing, _ = bits_against_reference(fmu, ref["time"], cols)
    detail = (f"{len(columns)} cols x {len(ref['time'])} rows, "
              + ("bit for bit" if differing == 0 else f"max rel {d:.1e} ({col}), {compared - differing} of {compared} values bit for bit"))
    print(f"\n{fmu}-fmi3: {tool} vs {fmu}_ref.csv {detail}")
    I.check("fmu3-platform", fmu, tool, d, detail)


@pytest.mark.parametrize("fmu", FMUS)
def test_aerostat_runs_the_fmi3_twin_as_the_reference_csv_text(fmu, tmp_path, aerostat):
    """`aerostat run` of the FMI 3.0 twin alone, with the arguments that wrote the reference CSV
    from the FMI 2.0 twin: the same CSV, byte for byte."""
    start, stop, h, interval = reference_window(fmu)
    out = tmp_path / "out.csv"
    p = subprocess.run([str(aerostat), "run", str(single_fmu3_ssd(tmp_path / f"{fmu}.ssd", fmu)),
                        "--fmu-dir", str(FMU3_DIR), "--start", repr(start), "--stop", repr(stop), "--step", repr(h),
                        "--output-interval", repr(interval), "--output", str(out)],
                       capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 0, p.stderr[-2000:]
    got, want = unprefixed(out.read_text(), fmu), reference_path(fmu).read_text()
    rows = want.count("\n") - 1
    if got == want:
        I.note("fmu3", fmu, "x86_64-linux aerostat", f"bit for bit (CSV text identical, {rows} rows)")
    else:
        I.note("fmu3", fmu, "x86_64-linux aerostat", "FAILS: the CSV text differs")
    assert got == want, f"{fmu}-fmi3: aerostat's CSV differs from {fmu}_ref.csv"


@pytest.mark.parametrize("fmu", FMUS)
def test_fmpy_runs_the_fmi3_twin_as_the_reference_csv(fmu):
    """fmpy's FMI 3.0 importer (FMU3Slave) stepped at t = start + k h, as the reference run was
    (fmpy's own loop, simulate_fmu, accumulates `time += h`, which moves the time-dependent
    Tether gust by the last bits of t; that loop is compared with the FMI 2.0 twin's in fmpy
    above, bit for bit)."""
    from fmpy import extract
    from fmpy.fmi3 import FMU3Slave

    start, stop, h, _ = reference_window(fmu)
    ref = I.read_csv(reference_path(fmu))
    md = read_model_description(str(fmu3(fmu)))
    var = {v.name: v for v in md.modelVariables}
    outputs = [k for k in ref if k != "time"]
    f = FMU3Slave(guid=md.guid, unzipDirectory=extract(str(fmu3(fmu))),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="r")
    get = {"Float64": f.getFloat64, "Int32": f.getInt32, "Boolean": f.getBoolean}

    def read():
        return [float(get[var[o].type]([var[o].valueReference])[0]) for o in outputs]

    f.instantiate()
    f.enterInitializationMode(startTime=start, stopTime=stop)
    f.exitInitializationMode()
    n = int(round((stop - start) / h))
    rows = [read()]
    for k in range(n):
        f.doStep(start + k * h, h)
        rows.append(read())
    f.terminate()
    f.freeInstance()
    times = np.array([start + k * h for k in range(n + 1)])
    idx = np.searchsorted(times, ref["time"] - 1e-9)
    a = np.array(rows)
    note_bits(fmu, "x86_64-linux fmpy",
              *bits_against_reference(fmu, times[idx], {o: a[idx, i] for i, o in enumerate(outputs)}))


def ecos_run(fmu_path, fmu, outputs, types, start, stop, h):
    from ecospy import EcosLib, EcosSimulation, EcosSimulationStructure

    EcosLib.set_log_level("warn")
    ss = EcosSimulationStructure()
    ss.add_model(fmu, str(fmu_path))
    rows = []
    with EcosSimulation(structure=ss, step_size=h) as sim:
        get = {"Real": sim.get_real, "Float64": sim.get_real, "Integer": sim.get_integer, "Int32": sim.get_integer,
               "Enumeration": sim.get_integer, "Boolean": sim.get_bool}
        assert sim.init(start)
        n = int(round((stop - start) / h))
        for k in range(n + 1):
            if k:
                sim.step(1)
            rows.append([start + k * h] + [float(get[types[o]](f"{fmu}::{o}")) for o in outputs])
        sim.terminate()
    return np.array(rows)


@pytest.mark.parametrize("fmu", FMUS)
def test_ecos_runs_the_fmi3_twin_as_the_reference_csv(fmu):
    """ecos (ecospy, FMI Library's fmi3 import: the archive has only FMI 3.0 binaries, so nothing
    else can run) against the reference CSV; and against its own run of the FMI 2.0 twin."""
    tool = "x86_64-linux ecos"
    try:
        import ecospy  # noqa: F401
    except (ImportError, OSError) as e:
        I.note("fmu3", fmu, tool, f"skipped: ecospy cannot load ({e})")
        pytest.skip(f"ecospy cannot load: {e}")
    start, stop, h, _ = reference_window(fmu)
    assert start == 0.0, "ecos 0.7.2 always starts at 0"
    ref = I.read_csv(reference_path(fmu))
    outputs = [k for k in ref if k != "time"]
    md = read_model_description(str(fmu3(fmu)))
    assert md.fmiVersion == "3.0"
    types = {v.name: v.type for v in md.modelVariables}
    a3 = ecos_run(fmu3(fmu), fmu, outputs, types, start, stop, h)
    idx = np.searchsorted(a3[:, 0], ref["time"] - 1e-9)
    cols = {o: a3[idx, i + 1] for i, o in enumerate(outputs)}
    note_bits(fmu, tool, *bits_against_reference(fmu, ref["time"], cols))


def test_the_fmi_crate_fmi3_results_are_in_the_matrix_when_it_ran():
    """tests/fmi-crate (run by scripts/test-all.sh where libclang is available) writes
    target/interop/fmi-crate-fmi3.json."""
    tool = "x86_64-linux fmi crate (fmi3)"
    path = TARGET / "interop" / "fmi-crate-fmi3.json"
    if not path.exists():
        for fmu in FMUS:
            I.note("fmu3", fmu, tool, "skipped: tests/fmi-crate did not run (it needs libclang)")
        pytest.skip(f"{path} not written: the fmi-crate test did not run")
    import json

    results = json.loads(path.read_text())
    assert set(results) == set(FMUS), set(results) ^ set(FMUS)
    for fmu, r in results.items():
        I.note("fmu3", fmu, tool, r["cell"])
    assert all(r["ok"] for r in results.values()), results


def aarch64_missing(fmu=None):
    """Why the aarch64-linux run cannot happen here, or None."""
    if QEMU is None:
        return "no qemu-aarch64 (Debian: apt-get install qemu-user, as root; scripts/test-all.sh does)"
    if not (AARCH64_SYSROOT / "lib" / "ld-linux-aarch64.so.1").exists():
        return f"no aarch64 C library in {AARCH64_SYSROOT} (Debian: apt-get install gcc-aarch64-linux-gnu)"
    if not AARCH64_RUNNER.exists():
        return f"{AARCH64_RUNNER.relative_to(TARGET)} not built (scripts/test-all.sh cross-builds it)"
    if fmu is not None:
        with zipfile.ZipFile(fmu3(fmu)) as z:
            if f"binaries/aarch64-linux/{fmu}.so" not in z.namelist():
                return "no binaries/aarch64-linux in the archive (cargo xtask package skipped aarch64-linux)"
    return None


@pytest.mark.parametrize("fmu", FMUS)
def test_aarch64_linux_binary_under_qemu_reproduces_the_reference_csv(fmu, tmp_path):
    """The aarch64-linux FMI 3.0 binary, loaded by the master's importer cross-built for aarch64
    (cosim-ssp's run_ssd example: `aerostat run`'s library call) and run under qemu-user."""
    tool = "aarch64-linux run_ssd (qemu-user)"
    why = aarch64_missing(fmu)
    if why:
        I.note("fmu3", fmu, tool, f"skipped: {why}")
        pytest.skip(why)
    start, stop, h, interval = reference_window(fmu)
    out = tmp_path / "out.csv"
    p = subprocess.run([QEMU, "-L", str(AARCH64_SYSROOT), str(AARCH64_RUNNER),
                        str(single_fmu3_ssd(tmp_path / f"{fmu}.ssd", fmu)), str(FMU3_DIR),
                        repr(start), repr(stop), repr(h), repr(interval), str(out)],
                       capture_output=True, text=True, cwd=ROOT, timeout=900)
    assert p.returncode == 0, p.stderr[-2000:]
    got = I.read_csv(out)
    tolerance_cell(fmu, tool, got["time"], {k.removeprefix(f"{fmu}."): v for k, v in got.items()})


@pytest.mark.parametrize("fmu", FMUS)
def test_x86_64_windows_binary_under_wine_reproduces_the_reference_csv(fmu, tmp_path):
    """The x86_64-windows FMI 3.0 binary in aerostat.exe (its FMI 3.0 importer) under Wine."""
    import test_platforms as P

    tool = "x86_64-windows aerostat.exe (Wine)"
    with zipfile.ZipFile(fmu3(fmu)) as z:
        has_dll = f"binaries/x86_64-windows/{fmu}.dll" in z.namelist()
    why = ("no wine" if P.WINE is None else f"{P.EXE.name} not built" if not P.EXE.exists()
           else "no binaries/x86_64-windows in the archive" if not has_dll else None)
    if why:
        I.note("fmu3", fmu, tool, f"skipped: {why}")
        pytest.skip(why)
    d = tmp_path / "bin"
    d.mkdir()
    shutil.copy(P.EXE, d / "aerostat.exe")
    subprocess.run(["x86_64-w64-mingw32-gcc", "-shared", "-o", str(d / "bcryptprimitives.dll"),
                    str(ROOT / "tests" / "wine" / "bcryptprimitives.c"), "-ladvapi32"], check=True)
    env = dict(os.environ, WINEDEBUG="-all", WINEPREFIX=str(TARGET / "wine-prefix"))
    start, stop, h, interval = reference_window(fmu)
    out = tmp_path / "out.csv"
    r = subprocess.run([P.WINE, str(d / "aerostat.exe"), "run", str(single_fmu3_ssd(tmp_path / f"{fmu}.ssd", fmu)),
                        "--fmu-dir", str(FMU3_DIR), "--start", repr(start), "--stop", repr(stop), "--step", repr(h),
                        "--output-interval", repr(interval), "--output", str(out)],
                       capture_output=True, text=True, env=env, cwd=ROOT, timeout=900)
    assert r.returncode == 0, r.stderr[-2000:]
    got = I.read_csv(out)
    tolerance_cell(fmu, tool, got["time"], {k.removeprefix(f"{fmu}."): v for k, v in got.items()})


@pytest.mark.parametrize("fmu", FMUS)
def test_darwin_binaries_are_noted_as_not_run(fmu):
    """No macOS here: the darwin FMI 3.0 binaries are checked for presence (and the FMI 2.0
    universal file's structure in test_platforms.py), not run."""
    with zipfile.ZipFile(fmu3(fmu)) as z:
        names = set(z.namelist())
    present = [p for p in ("x86_64-darwin", "aarch64-darwin") if f"binaries/{p}/{fmu}.dylib" in names]
    I.note("fmu3", fmu, "x86_64-darwin, aarch64-darwin",
           f"skipped: no macOS to run them ({', '.join(present) or 'none'} packaged)")
    if not present:
        pytest.skip("no darwin binaries packaged (cargo-zigbuild missing)")
    for p in present:
        with zipfile.ZipFile(fmu3(fmu)) as z:
            head = z.read(f"binaries/{p}/{fmu}.dylib")[:8]
        # thin 64-bit Mach-O, little-endian; cputype x86_64 (0x01000007) or arm64 (0x0100000c)
        assert head[:4] == bytes.fromhex("cffaedfe"), p
        assert int.from_bytes(head[4:8], "little") == (0x01000007 if p.startswith("x86_64") else 0x0100000C), p
