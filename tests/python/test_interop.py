"""Interop suite: every packaged system (`target/ssp/*.ssp`) and every FMU (`target/fmu/*.fmu`) run
unmodified in fmpy and in ecos, compared with `aerostat run` (systems) and with the FMU's reference
CSV `fmus/<name>/<Id>_ref.csv` (FMUs, which `aerostat` also reruns). No tool is patched: fmpy gets
the SSD's bindings as `parameter_set` (it applies none itself), ecos gets the parameter set's name.
The row alignments are described in `interop.py`. Results go into the interop matrix, printed at
the end of the session and written to `results/interop-matrix.md`.

    pytest -s tests/python/test_interop.py     # after `cargo xtask package`
"""
import json

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.ssp.ssd import read_ssd

import interop as I
from conftest import FMU_DIR, ROOT, TARGET, all_fmus

SYSTEMS = I.packaged_systems()
FMUS = [f.stem for f in all_fmus()]

# ecos against the master (largest difference relative to the column's largest magnitude). ecos
# and the master make the same FMI calls with the same values, so they agree bit for bit, except
# where ecos's initialisation ends before the connected values have settled: it makes one
# propagation sweep per FMU (7), the master sweeps until they no longer change. In the gust case
# the loop Tether -> Controller (tether vector) -> Thermal (attitude) -> Tether (net buoyancy)
# is still 0.014 N / 6e-7 apart after 7 sweeps, which moves the Controller's demands by ~1 %; at
# night (aerostat-midsummer) the same loop leaves 0.0075 N of net lift, 6e-7 relative at most.
# The gust case starts with the azimuth torque demand close to the fans' switch-on threshold
# (`fans_only_above`): that ~1 % is enough for ecos's run to switch the fans on at t = 3.9 s and the
# master's not, so the fans' on/off columns are compared only for staying within the range of
# the other run (relative difference ≤ 1: no sign flip, no runaway), the continuous columns at 2 %.
ECOS_TOL = {"aerostat-gust": 2e-2, "aerostat-midsummer": 2e-6}
ECOS_COLUMN_TOL = {
    "aerostat-gust": {"AzimuthDrive.total_power": 1.0, "AzimuthDrive.fan1_speed": 1.0, "AzimuthDrive.fan2_speed": 1.0},
}
ECOS_DEFAULT_TOL = 1e-12

# fmpy against the master, over the last quarter of the window. fmpy steps once with every
# connected input at 0 before its first propagation; where that step leaves no trace (algebraic
# components, or one that the closed loop has forgotten) the runs agree to rounding. Where it does:
# integrals keep the first step's missing energy, and a switching law (wheel/fans) whose switch
# times moved by a step keeps a shifted history.
FMPY_LATE_TOL = {
    "annual-energy": 3e-2,         # array energies miss the first 120 s step of power
    "azimuth-fans-wheel": 1.0,     # fan/wheel switching shifted by the lost first step: runs, finite
    "azimuth-pure-torque": 1e-2,   # the lost first step of torque still shows in the settling demand (1.4e-3)
    "elevation-step": 5e-3,        # angle offset = one step at the no-load rate, 0.0224 rad/s x 0.0625 s
    # Thermal systems: fmpy's first step also gives Thermal zero irradiance and zero Sun vectors (a
    # dark step; its unusable zero air inputs are held from initialisation with a warning), which
    # leaves a thermal trace with time constants of hours: the gas temperature keeps 0.6 K of it,
    # and the super-pressure (a small difference of large pressures) and the net lift that feeds
    # the Tether keep it relatively larger over these short windows.
    # thermal-midsummer: superpressure 385 Pa (0.27), ballonet 6.2 K, gas 0.61 K apart, and the valve
    # opens in one run and not the other (mass flow 0.71 kg/s vs ~0): runs, finite, no agreement asserted.
    "thermal-midsummer": None,
    "aerostat-midsummer": 1.0,     # measured 0.56 (Thermal.superpressure), net lift 3.0e-2
    "aerostat-limit": 1.0,         # measured 0.56 (Thermal.superpressure), net lift 3.0e-2
    # The dynamic Tether is also released from zero net lift for fmpy's first step: the tether
    # swings from there, and the fans switch on that swing, so the gust window is another run.
    # It must run to the end with finite outputs; no agreement is asserted.
    "aerostat-gust": None,
}
FMPY_DEFAULT_TOL = 1e-9

# FMUs against their reference CSV (same binary, same calls: rounding of the CSV text only).
REFERENCE_TOL = 1e-9


def require_ecos(kind, row):
    """ecospy loads Debian's libtbb12; without it the ecos cells say so and the test is skipped."""
    try:
        import ecospy  # noqa: F401
    except (ImportError, OSError) as e:
        I.note(kind, row, "ecos", f"not run: ecospy cannot load ({e})")
        pytest.skip(f"ecospy cannot load: {e}")


@pytest.fixture(scope="module")
def master_runs(tmp_path_factory, aerostat):
    cache = {}
    d = tmp_path_factory.mktemp("master")

    def get(name):
        if name not in cache:
            start, stop, h = I.WINDOWS[name]
            cache[name] = I.run_master(I.ssp_path(name), start, stop, h, d / f"{name}.csv")
        return cache[name]

    return get


def test_every_packaged_system_has_a_window():
    assert len(SYSTEMS) == 14, SYSTEMS
    assert set(SYSTEMS) == set(I.WINDOWS), set(SYSTEMS) ^ set(I.WINDOWS)


@pytest.mark.parametrize("name", SYSTEMS)
def test_ssd_binds_parameters_on_components_and_declares_only_connected_inputs(name):
    ssd = read_ssd(str(I.ssp_path(name)))
    assert not ssd.system.parameterBindings, "bindings on the system are not read by ecos"
    fed = set(I.connections(ssd))
    for c in I.connectors(ssd):
        if c.kind == "input":
            assert c.path in fed, f"{c.path} is declared but not connected (fmpy holds it at 0)"
    names = I.parameter_set_names(ssd)
    assert names in ([], [ssd.name]), names


def bound_parameters(ssd):
    """{Component.variable: (SSD value, FMI type)} of the bindings that nothing else drives (the
    bound start of a connected input is replaced by the propagated value)."""
    fed = set(I.connections(ssd))
    types = {}
    for c in ssd.system.elements:
        md = I.model_description(c.source.split("/")[-1])
        types.update({f"{c.name}.{v.name}": v.type for v in md.modelVariables})
    return {k: (v, types[k]) for k, (_, v) in I.bindings(ssd).items() if k not in fed}


@pytest.mark.parametrize("name", SYSTEMS)
def test_ecos_runs_the_packaged_system_as_shipped(name, master_runs):
    """ecos applies the bindings on the components (every bound parameter holds the SSD's value
    after initialisation) and runs the window as the master does."""
    require_ecos("system", name)
    ssp = I.ssp_path(name)
    ssd = read_ssd(str(ssp))
    start, stop, h = I.WINDOWS[name]
    bound = bound_parameters(ssd)
    try:
        ec = I.run_ecos(ssp, start, stop, h, after_init=[(k, t) for k, (_, t) in bound.items()])
    except Exception as e:
        I.note("system", name, "ecos", f"FAILS: {e}")
        raise
    for k, (v, _) in bound.items():
        assert ec["after_init"][k] == v, (k, ec["after_init"][k], v)
    master = master_runs(name)
    a = I.compare_ecos(ssd, ec, master)
    I.note("system", name, "ecos", I.describe(a) + f"; {len(bound)} bound parameters applied")
    print(f"\n{name}: ecos vs aerostat {I.describe(a)}; {len(bound)} bound parameters applied")
    assert a.rows == int(round((stop - start) / h)) + 1
    for col, (d, r) in a.per_column.items():
        assert r <= ECOS_COLUMN_TOL.get(name, {}).get(col, ECOS_TOL.get(name, ECOS_DEFAULT_TOL)), (col, d, r)


# Systems with Thermal: fmpy's first step sets Thermal's air temperature, pressure and ground
# temperature to 0 (unpropagated connectors); Thermal holds its initialisation's inputs for that
# one step with a warning, so these systems run in fmpy as shipped.
FMPY_SYSTEMS = SYSTEMS


@pytest.mark.parametrize("name", FMPY_SYSTEMS)
def test_fmpy_runs_the_packaged_system_as_shipped(name, master_runs):
    ssp = I.ssp_path(name)
    ssd = read_ssd(str(ssp))
    start, stop, h = I.WINDOWS[name]
    try:
        fm = I.run_fmpy(ssp, start, stop, h)
    except Exception as e:
        I.note("system", name, "fmpy", f"FAILS: {type(e).__name__}: {e}")
        raise
    master = master_runs(name)
    n = len(fm["time"])
    assert n == int(round((stop - start) / h))
    a = I.compare_fmpy(ssd, fm, master)
    late = I.compare_fmpy(ssd, fm, master, first_row=n - n // 4)
    I.note("system", name, "fmpy", I.describe(a) + f"; last quarter {late.worst_rel:.1e}")
    print(f"\n{name}: fmpy vs aerostat {I.describe(a)}; last quarter {late.worst_rel:.1e} ({late.worst_column})")
    for col in fm:
        assert np.all(np.isfinite(fm[col])), col
    tol = FMPY_LATE_TOL.get(name, FMPY_DEFAULT_TOL)
    if tol is None:
        return
    for col, (d, r) in late.per_column.items():
        assert r <= tol, (col, d, r)


# ---------------------------------------------------------------------------- FMUs

def reference(fmu):
    path = next(ROOT.glob(f"fmus/*/{fmu}_ref.csv"), None)
    assert path is not None, f"no fmus/*/{fmu}_ref.csv: run `cargo xtask reference`"
    return I.read_csv(path)


def compare_to_reference(tool, fmu, times, cols):
    """`cols` {variable: array at `times`}; notes and asserts the agreement."""
    ref = reference(fmu)
    assert len(times) == len(ref["time"]), (len(times), len(ref["time"]))
    np.testing.assert_allclose(times, ref["time"], rtol=0, atol=1e-9)
    pairs = [(k, k) for k in ref if k != "time"]
    missing = [k for k, _ in pairs if k not in cols]
    assert not missing, missing
    a = I.agreement(cols, ref, pairs, (np.arange(len(times)), np.arange(len(times))))
    I.note("fmu", fmu, tool, I.describe(a))
    print(f"\n{fmu}: {tool} vs {fmu}_ref.csv {I.describe(a)}")
    for col, (d, r) in a.per_column.items():
        assert r <= REFERENCE_TOL, (col, d, r)


def default_experiment(fmu):
    de = read_model_description(str(FMU_DIR / f"{fmu}.fmu")).defaultExperiment
    return float(de.startTime), float(de.stopTime), float(de.stepSize)


@pytest.mark.parametrize("fmu", FMUS)
def test_aerostat_reruns_the_reference_csv(fmu, tmp_path, aerostat):
    """The master's run of the FMU alone at its start values (the command that wrote the CSV)."""
    start, stop, h = default_experiment(fmu)
    ref = reference(fmu)
    interval = ref["time"][1] - ref["time"][0]
    ssd = I.single_fmu_ssd(tmp_path / f"{fmu}.ssd", fmu)
    out = I.run_master(ssd, start, stop, h, tmp_path / "out.csv", ["--fmu-dir", FMU_DIR, "--output-interval", interval])
    out = {k.split(".", 1)[-1]: v for k, v in out.items()}
    compare_to_reference("aerostat", fmu, out["time"], out)


def sample(times, cols, at):
    idx = np.searchsorted(times, at - 1e-9)
    assert np.allclose(times[idx], at, atol=1e-6), "reference times are communication points"
    return {k: np.asarray(v, dtype=float)[idx] for k, v in cols.items()}


@pytest.mark.parametrize("fmu", FMUS)
def test_fmpy_simulate_fmu_matches_the_reference_csv(fmu):
    start, stop, h = default_experiment(fmu)
    ref = reference(fmu)
    outputs = [k for k in ref if k != "time"]
    r = simulate_fmu(str(FMU_DIR / f"{fmu}.fmu"), start_time=start, stop_time=stop, output_interval=h, output=outputs)
    cols = {k: r[k] for k in r.dtype.names}
    s = sample(np.asarray(r["time"], dtype=float), cols, ref["time"])
    compare_to_reference("fmpy", fmu, ref["time"], s)


@pytest.mark.parametrize("fmu", FMUS)
def test_ecos_runs_each_fmu_at_its_start_values_as_the_reference_csv(fmu):
    """Every FMU initialises and steps without error at its own start values (ecos sets no input:
    they stay at their start values) and reproduces its reference CSV."""
    require_ecos("fmu", fmu)
    from ecospy import EcosLib, EcosSimulation, EcosSimulationStructure

    EcosLib.set_log_level("warn")
    start, stop, h = default_experiment(fmu)
    assert start == 0.0, "ecos 0.7.2 always starts at 0"
    ref = reference(fmu)
    md = read_model_description(str(FMU_DIR / f"{fmu}.fmu"))
    types = {v.name: v.type for v in md.modelVariables}
    outputs = [k for k in ref if k != "time"]
    ss = EcosSimulationStructure()
    ss.add_model(fmu, str(FMU_DIR / f"{fmu}.fmu"))
    rows = []
    with EcosSimulation(structure=ss, step_size=h) as sim:
        get = {"Real": sim.get_real, "Integer": sim.get_integer, "Enumeration": sim.get_integer, "Boolean": sim.get_bool}
        assert sim.init(start)
        n = int(round((stop - start) / h))
        for k in range(n + 1):
            if k:
                sim.step(1)
            rows.append([start + k * h] + [float(get[types[o]](f"{fmu}::{o}")) for o in outputs])
        sim.terminate()
    a = np.array(rows)
    cols = {o: a[:, i + 1] for i, o in enumerate(outputs)}
    s = sample(a[:, 0], cols, ref["time"])
    compare_to_reference("ecos", fmu, ref["time"], s)


def test_fmi_crate_results_are_in_the_matrix_when_it_ran():
    """`tests/fmi-crate` (the Rust `fmi` crate, run by scripts/test-all.sh where libclang is
    available) writes its figures to target/interop/fmi-crate.json; they join the matrix."""
    path = TARGET / "interop" / "fmi-crate.json"
    if not path.exists():
        for fmu in FMUS:
            I.note("fmu", fmu, "fmi crate", "not run (tests/fmi-crate needs libclang; see scripts/test-all.sh)")
        pytest.skip(f"{path} not written: the fmi-crate test did not run")
    results = json.loads(path.read_text())
    for fmu, r in results.items():
        I.note("fmu", fmu, "fmi crate", r["cell"])
    assert set(results) == set(FMUS), set(results) ^ set(FMUS)
    for fmu, r in results.items():
        assert r["ok"] and r["worst_rel"] <= REFERENCE_TOL, (fmu, r)
