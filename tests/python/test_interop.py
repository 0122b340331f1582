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

# What each cell must meet (interop.TOLERANCE per comparison kind) and the differences accepted
# with their reasons (known_differences.toml) are interop.verdict's; the figures are in the matrix.
ECOS = "linux64 ecos"
FMPY = "linux64 fmpy simulate_ssp"


def require_ecos(kind, row):
    """ecospy loads Debian's libtbb12; without it the ecos cells say so and the test is skipped."""
    try:
        import ecospy  # noqa: F401
    except (ImportError, OSError) as e:
        I.note(kind, row, ECOS, f"not run: ecospy cannot load ({e})")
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
        I.note("system", name, ECOS, f"FAILS: {e}")
        raise
    for k, (v, _) in bound.items():
        assert ec["after_init"][k] == v, (k, ec["after_init"][k], v)
    master = master_runs(name)
    a = I.compare_ecos(ssd, ec, master)
    print(f"\n{name}: ecos vs aerostat {I.describe(a)}; {len(bound)} bound parameters applied")
    assert a.rows == int(round((stop - start) / h)) + 1
    I.check("system", name, ECOS, a.worst_rel, I.describe(a) + f"; {len(bound)} bound parameters applied")


# Systems with Thermal: fmpy's first step sets Thermal's air temperature, pressure and ground
# temperature to 0 (unpropagated connectors); Thermal holds its initialisation's inputs for that
# one step with a warning, so these systems run in fmpy as shipped.
FMPY_SYSTEMS = SYSTEMS


@pytest.mark.parametrize("name", FMPY_SYSTEMS)
def test_fmpy_runs_the_packaged_system_as_shipped(name, master_runs):
    """fmpy's own SSP loop (`fmpy.ssp.simulation.simulate_ssp`, the bindings given as
    `parameter_set`) against the master, over every row after fmpy's first. The supported call,
    `aerostat.fmpy.simulate_ssp`, is test_fmpy_driver.py's column."""
    ssp = I.ssp_path(name)
    ssd = read_ssd(str(ssp))
    start, stop, h = I.WINDOWS[name]
    try:
        fm = I.run_fmpy(ssp, start, stop, h)
    except Exception as e:
        I.note("system", name, FMPY, f"FAILS: {type(e).__name__}: {e}")
        raise
    master = master_runs(name)
    n = len(fm["time"])
    assert n == int(round((stop - start) / h))
    a = I.compare_fmpy(ssd, fm, master)
    late = I.compare_fmpy(ssd, fm, master, first_row=n - n // 4)
    print(f"\n{name}: fmpy vs aerostat {I.describe(a)}; last quarter {late.worst_rel:.1e} ({late.worst_column})")
    for col in fm:
        assert np.all(np.isfinite(fm[col])), col
    I.check("system", name, FMPY, a.worst_rel, I.describe(a) + f"; last quarter {late.worst_rel:.1e} ({late.worst_column})")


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
    print(f"\n{fmu}: {tool} vs {fmu}_ref.csv {I.describe(a)}")
    I.check("fmu", fmu, tool, a.worst_rel, I.describe(a))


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
    compare_to_reference("linux64 aerostat", fmu, out["time"], out)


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
    compare_to_reference("linux64 fmpy", fmu, ref["time"], s)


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
    compare_to_reference(ECOS, fmu, ref["time"], s)


def test_fmi_crate_results_are_in_the_matrix_when_it_ran():
    """`tests/fmi-crate` (the Rust `fmi` crate, run by scripts/test-all.sh where libclang is
    available) writes its figures to target/interop/fmi-crate.json; they join the matrix."""
    path = TARGET / "interop" / "fmi-crate.json"
    if not path.exists():
        for fmu in FMUS:
            I.note("fmu", fmu, "linux64 fmi crate", "not run (tests/fmi-crate needs libclang; see scripts/test-all.sh)")
        pytest.skip(f"{path} not written: the fmi-crate test did not run")
    results = json.loads(path.read_text())
    assert set(results) == set(FMUS), set(results) ^ set(FMUS)
    failures = [why for fmu, r in results.items()
                if (why := I.verdict("fmu", fmu, "linux64 fmi crate", r["worst_rel"], r["cell"].removeprefix("ok, ")))]
    assert not failures, failures
