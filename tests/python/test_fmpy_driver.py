"""`aerostat.fmpy.simulate_ssp` (python/aerostat/fmpy.py): every packaged system run through fmpy's
own FMU2Slave objects agrees with `aerostat run --algorithm jacobi` on the same file, and the defect
it removes — plain `fmpy.ssp.simulation.simulate_ssp` gives another aerostat — is shown first.

Windows: CI (env CI=true) and the default command run each system over interop.WINDOWS (at most
60 s of the coupled aerostat); `AEROSTAT_FMPY_FULL=1` runs each system over its whole
DefaultExperiment (hours of Python stepping for the 0.05 s systems).

    .venv/bin/python -m pytest -s tests/python/test_fmpy_driver.py     # after `cargo xtask package`
"""
import os
import sys

import numpy as np
import pytest

import interop as I
from conftest import ROOT

sys.path.insert(0, str(ROOT / "python"))
from aerostat import fmpy as afmpy  # noqa: E402 - the package from the source tree

SYSTEMS = I.packaged_systems()
FULL = os.environ.get("AEROSTAT_FMPY_FULL") == "1"

# The agreement asserted: largest |driver - master| relative to the column's largest magnitude
# (floored at SCALE_FLOOR). Both make the same FMI calls with the same values in the same order,
# so the measured figure is 0 (bit for bit) on every system; the bound is the issue's.
AGREEMENT_TOL = 1e-6

# Multirate as the systems' scripts run them (scripts/aerostat-*.sh), as multiples of the
# windows' steps; the others run single-rate.
COMPONENT_STEPS = {
    "aerostat-midsummer": {"SolarArray": 1.0, "Tether": 1.0, "Thermal": 20.0},
    "aerostat-midsummer-uncoupled": {"SolarArray": 1.0, "Tether": 1.0},
    "aerostat-limit": {"SolarArray": 1.0, "Tether": 1.0, "Thermal": 20.0},
    "aerostat-gust": {"Tether": 0.125, "SolarArray": 1.0, "Thermal": 20.0},
}
# A run that is not a whole number of steps (the last step ends at the stop time).
STOP_OVERRIDE = {"thermal-midsummer": 1210.0}


def window(name):
    start, stop, h = I.WINDOWS[name]
    stop = STOP_OVERRIDE.get(name, stop)
    if FULL:
        from fmpy.ssp.ssd import read_ssd

        de = read_ssd(str(I.ssp_path(name))).defaultExperiment
        stop = float(de.stopTime) if de is not None and de.stopTime is not None else stop
    return start, stop, h


def run_master(name, start, stop, h, out):
    extra = [a for c, hc in COMPONENT_STEPS.get(name, {}).items() for a in ("--component-step", f"{c}={hc}")]
    return I.run_master(I.ssp_path(name), start, stop, h, out, extra)


def worst_difference(driver, master):
    """(worst relative difference, its column, columns equal bit for bit) over every column."""
    assert list(driver.dtype.names) == list(master), "the driver's columns are the master's, in its order"
    assert len(driver) == len(master["time"]), (len(driver), len(master["time"]))
    worst, col, exact = 0.0, None, 0
    for k in master:
        a = np.asarray(driver[k], dtype=float)
        b = master[k]
        exact += bool(np.array_equal(a, b))
        d = float(np.max(np.abs(a - b)))
        r = d / max(float(np.max(np.abs(b))), I.SCALE_FLOOR)
        if r > worst or col is None:
            worst, col = r, k
    return worst, col, exact


@pytest.mark.parametrize("name", SYSTEMS)
def test_driver_agrees_with_aerostat_jacobi(name, tmp_path, aerostat):
    start, stop, h = window(name)
    r = afmpy.simulate_ssp(I.ssp_path(name), start_time=start, stop_time=stop, step_size=h,
                           component_steps=COMPONENT_STEPS.get(name))
    m = run_master(name, start, stop, h, tmp_path / "m.csv")
    worst, col, exact = worst_difference(r, m)
    detail = f"{len(m)} cols x {len(r)} rows, max rel {worst:.1e}"
    detail += ", bit for bit" if exact == len(m) else f" ({col}); {exact}/{len(m)} cols bit for bit"
    print(f"\n{name}: aerostat.fmpy vs aerostat jacobi: {detail}")
    assert r["time"][-1] == stop
    assert I.TOLERANCE["system"] == AGREEMENT_TOL
    I.check("system", name, "linux64 aerostat.fmpy", worst, detail)


# The case: the coupled day to 600 s with step 0.05 s.
DEFECT_STOP, DEFECT_STEP = 600.0, 0.05


def figures(r):
    """Array power (W) and tether inclination (deg) and pointing error (deg) at the end; the
    super-pressure's range (Pa) over the run."""
    return {"power": float(r["SolarArray.total_power"][-1]),
            "superpressure": (float(np.min(r["Thermal.superpressure"])), float(np.max(r["Thermal.superpressure"]))),
            "inclination": float(r["Tether.inclination_deg"][-1]),
            "pointing_error": float(r["Controller.pointing_error_deg"][-1])}


def start_value_sets(ssd_name):
    """`--set Component.parameter=start` for every parameter the SSD binds: the master then runs the
    system at the FMUs' own start values, as a tool that applies no binding does."""
    from fmpy import read_model_description

    ssd = I.read_ssd(str(I.ssp_path(ssd_name)))
    sets = []
    for key in I.bindings(ssd):
        component, name = key.split(".", 1)
        md = read_model_description(str(I.FMU_DIR / f"{component}.fmu"))
        v = next(v for v in md.modelVariables if v.name == name)
        if v.causality == "parameter":
            sets += ["--set", f"{key}={v.start}"]
    return sets


@pytest.fixture(scope="module")
def defect_runs(tmp_path_factory, aerostat):
    from fmpy.ssp.simulation import simulate_ssp as plain

    ssp = I.ssp_path("aerostat-midsummer")
    d = tmp_path_factory.mktemp("defect")
    return {"plain": plain(str(ssp), stop_time=DEFECT_STOP, step_size=DEFECT_STEP),
            "driver": afmpy.simulate_ssp(ssp, stop_time=DEFECT_STOP, step_size=DEFECT_STEP),
            "master": I.run_master(ssp, 0.0, DEFECT_STOP, DEFECT_STEP, d / "m.csv"),
            "master at the start values": I.run_master(ssp, 0.0, DEFECT_STOP, DEFECT_STEP, d / "s.csv",
                                                       extra=start_value_sets("aerostat-midsummer"))}


def test_plain_fmpy_simulate_ssp_runs_the_aerostat_of_the_start_values(defect_runs):
    """fmpy applies no binding and starts every connected input at 0; the FMUs' start values are one
    operating point (midsummer noon, physics_core::operating_point), so it runs the coupled aerostat
    of that point: the master's run of the same file with every bound parameter at its start value,
    after the first step's transient. It is not the file's own day (03:30 UTC, its trim and gains)."""
    plain, at_start = figures(defect_runs["plain"]), figures(defect_runs["master at the start values"])
    master = figures(defect_runs["master"])
    print(f"\nplain fmpy.simulate_ssp: {plain}\naerostat run --algorithm jacobi, bindings at the start "
          f"values: {at_start}\naerostat run --algorithm jacobi (the file's day): {master}")
    # fmpy's last row is labelled 599.95 s but holds the values after the step to 600 s.
    assert defect_runs["plain"]["time"][-1] == pytest.approx(DEFECT_STOP - DEFECT_STEP, abs=1e-9)
    end = {k: float(defect_runs["plain"][c][-1]) for k, c in [("superpressure", "Thermal.superpressure")]}
    end_master = float(defect_runs["master at the start values"]["Thermal.superpressure"][-1])
    # Measured 2026-12-24: 473 014 W, 1430.13 Pa, 13.856 deg, 0.0210 deg in both.
    assert plain["power"] == pytest.approx(at_start["power"], rel=1e-4) and plain["power"] > 4.5e5
    assert end["superpressure"] == pytest.approx(end_master, abs=0.5)
    assert plain["inclination"] == pytest.approx(at_start["inclination"], abs=0.01)
    assert plain["pointing_error"] == pytest.approx(at_start["pointing_error"], abs=0.005)
    # ... and not the file's day, which needs the bindings (the supported call below).
    assert abs(plain["power"] - master["power"]) > 10e3


def test_the_supported_call_gives_the_master_s_aerostat(defect_runs):
    driver, master = defect_runs["driver"], defect_runs["master"]
    worst, col, exact = worst_difference(driver, master)
    print(f"\naerostat.fmpy.simulate_ssp: {figures(driver)}; vs the master: max rel {worst:.1e}, {exact}/{len(master)} bit for bit")
    assert worst <= AGREEMENT_TOL, (col, worst)
    f = figures(driver)
    # The master's day at 600 s (03:40 UTC, the Sun just up, tracking): 43.1 kW, 1430-1433 Pa,
    # a 15.6 deg tether, 0.07 deg pointing error.
    assert f["power"] == pytest.approx(43.06e3, rel=1e-3)
    assert 1429.0 < f["superpressure"][0] < f["superpressure"][1] < 1434.0
    assert f["inclination"] == pytest.approx(15.55, abs=0.01)
    assert f["pointing_error"] < 0.1


@pytest.mark.parametrize("kwargs, needle", [
    ({"step_size": 0.0}, "step_size = 0.0"),
    ({"step_size": "x"}, "step_size = 'x'"),
    ({"stop_time": -1.0}, "stop time -1.0"),
    ({"component_steps": {"Tether": 0.03}}, "component step Tether=0.03"),
    ({"component_steps": {"Nobody": 1.0}}, "no component `Nobody`"),
    ({"parameters": {"Tether.no_such": 1.0}}, "Tether has no variable `no_such`"),
    ({"parameters": {"Atmosphere.start_year": "soon"}}, "`Atmosphere.start_year=soon`: not a valid Integer"),
    ({"output_interval": -1.0}, "output_interval = -1.0"),
])
def test_bad_arguments_are_named(kwargs, needle):
    args = {"stop_time": 1.0, "step_size": 0.05, **kwargs}
    with pytest.raises(afmpy.SimulationError) as e:
        afmpy.simulate_ssp(I.ssp_path("aerostat-midsummer"), **args)
    assert needle in str(e.value), str(e.value)


def test_files_that_are_not_systems_are_named(tmp_path):
    with pytest.raises(afmpy.SimulationError, match="no such file"):
        afmpy.simulate_ssp(tmp_path / "missing.ssp")
    bad = tmp_path / "bad.ssp"
    bad.write_bytes(b"not a zip")
    with pytest.raises(afmpy.SimulationError, match="bad.ssp: cannot unpack"):
        afmpy.simulate_ssp(bad)
    html = tmp_path / "page.ssd"
    html.write_text("<html/>")
    with pytest.raises(afmpy.SimulationError, match="root element is <html>"):
        afmpy.simulate_ssp(html)


def test_a_failing_fmi_call_names_the_component_and_time():
    # ElevationDrive rejects a non-finite gear ratio in fmi2SetReal (the master's message test).
    with pytest.raises(afmpy.SimulationError) as e:
        afmpy.simulate_ssp(I.ssp_path("elevation-step"), stop_time=1.0, step_size=0.1,
                           parameters={"ElevationDrive.gear_ratio": float("nan")})
    assert "ElevationDrive" in str(e.value) and "gear_ratio" in str(e.value), str(e.value)


def test_the_initialisation_constants_are_the_master_s():
    """The driver's sweep count and tolerance are the master's (read from its source, wherever under
    master/ the execution module lives)."""
    import re

    src = "\n".join(p.read_text() for p in sorted((ROOT / "master").rglob("*.rs")))
    sweeps = re.search(r"pub const INIT_SWEEPS: usize = (\d+);", src)
    tol = re.search(r"pub const INIT_TOLERANCE: f64 = ([0-9.eE+-]+);", src)
    assert sweeps and tol, "INIT_SWEEPS / INIT_TOLERANCE not found under master/"
    assert (afmpy.INIT_SWEEPS, afmpy.INIT_TOLERANCE) == (int(sweeps.group(1)), float(tol.group(1)))
