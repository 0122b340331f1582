"""The FMI 3.0 twins (`target/fmu3/<Id>-fmi3.fmu`, written by `cargo xtask package` from the same
declarations and the same shared library as the FMI 2.0 FMUs): valid for fmpy, and the same run as
the FMI 2.0 twin in fmpy, bit for bit; FMU state saved and restored in FMI 3.0 reproduces the run;
the instantiation token and the FMI 3.0 boolean are checked at the C boundary.

    pytest tests/python/test_fmi3.py     # after `cargo xtask package`
"""
import ctypes
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from conftest import FMU_DIR, TARGET, all_fmus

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
