"""Tests of the Tether FMU with fmpy and the aerostat master, against the thesis
figures (Greenhalgh 2017, 2.2.6, 2.3, 4.5) and independent Python oracles.

Run from the repository root after `cargo xtask package` and
`cargo build --release -p aerostat-master`:

    pytest -s tests/python/test_tether.py          # -s shows the measured figures

The FMU is always the release build (`cargo xtask package`), so the hour-long checks run here
at full speed instead of being skipped or ignored in debug Rust tests.
"""
import csv
import math
import time

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

from conftest import FMU_DIR, ROOT, run_aerostat

FMU = FMU_DIR / "Tether.fmu"
G0 = 9.80665

OUTPUTS = [
    "top_vector_x", "top_vector_y", "top_vector_z", "inclination", "inclination_deg",
    "tension_top", "tension_ground", "along_track", "lateral", "altitude",
    "position_x", "position_y", "position_z", "gust_total", "internal_step",
]


@pytest.fixture(scope="module")
def fmu():
    assert FMU.exists(), f"{FMU} not built (run `cargo xtask package`)"
    return str(FMU)


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def col(d, comp, var):
    return d[f"{comp}{var}"]


def isa_density(h):
    t = 288.15 - 6.5e-3 * h
    p = 101325.0 * (t / 288.15) ** (G0 / (287.053 * 6.5e-3))
    return p / (287.053 * t)


# Table 2.1's mean-wind case: 319.2 kN net lift as the input, wind from the South (the start
# values are the coupled midsummer-noon operating point instead).
TABLE_2_1 = {"net_lift": 319200.0, "wind_direction": math.pi, "lift_offset": 0.0}


def static_outputs(fmu, **start):
    r = simulate_fmu(fmu, start_values={"mode": 0, **TABLE_2_1, **start}, stop_time=1.0, step_size=0.5)
    return {k: float(r[k][-1]) for k in r.dtype.names}


def test_validate(fmu):
    problems = validate_fmu(fmu)
    assert problems == [], problems


def test_interface(fmu):
    md = read_model_description(fmu)
    v = {x.name: x for x in md.modelVariables}
    for p in ["mode", "element_count", "length", "diameter", "youngs_modulus", "linear_density",
              "aerostat_radius", "aerostat_drag_coefficient", "aerostat_mass",
              "wind_reference_altitude", "wind_profile"]:
        assert v[p].causality == "parameter", p
    assert v["mode"].type == "Integer" and v["element_count"].start == "50"
    assert float(v["length"].start) == 6000.0 and float(v["aerostat_drag_coefficient"].start) == 0.2
    for i, unit in [("net_lift", "N"), ("wind_speed", "m/s"), ("wind_direction", "rad"), ("gust_speed", "m/s")]:
        assert v[i].causality == "input" and v[i].unit == unit, i
    for o in OUTPUTS:
        assert v[o].causality == "output", o
    assert v["tension_top"].unit == "N" and v["inclination"].unit == "rad"


def test_default_experiment_holds_the_mean_wind_state(fmu):
    md = read_model_description(fmu)
    r = simulate_fmu(fmu)
    assert r["time"][-1] == pytest.approx(float(md.defaultExperiment.stopTime))
    for name in r.dtype.names:
        assert np.all(np.isfinite(r[name].astype(float))), name
    incl = r["inclination_deg"]
    print(f"\ndefault experiment (dynamic, {r['time'][-1]:.0f} s): inclination {incl[0]:.4f} .. "
          f"{incl.min():.4f}-{incl.max():.4f} deg, internal step {r['internal_step'][-1] * 1e3:.2f} ms")
    assert np.ptp(incl) < 0.01
    assert 1e-3 < r["internal_step"][-1] < 0.02


def test_baseline_in_mean_wind(fmu):
    """4.5.1: 15.25 deg +- 2; 2.2.6.2.2: 336 kN +- 10 %; shape offset; profile sensitivity."""
    rows = {}
    for profile, name in [(0, "shared atmosphere, power 0.3"), (1, "tether crate, power 1/7"), (2, "uniform")]:
        o = static_outputs(fmu, wind_profile=profile)
        rows[profile] = o
        print(f"\n  wind_profile {profile} ({name}): inclination {o['inclination_deg']:.3f} deg, "
              f"T_top {o['tension_top'] / 1e3:.2f} kN, T_ground {o['tension_ground'] / 1e3:.2f} kN, "
              f"along-track {o['along_track']:.1f} m, altitude {o['altitude']:.1f} m", end="")
    print()
    for o in rows.values():
        assert abs(o["inclination_deg"] - 15.25) < 2.0
        assert abs(o["tension_top"] - 336e3) < 0.1 * 336e3
        assert 1500.0 < o["along_track"] < 2200.0
        assert abs(o["lateral"]) < 1e-6 and o["position_x"] == pytest.approx(o["along_track"])
        a = np.array([o["top_vector_x"], o["top_vector_y"], o["top_vector_z"]])
        assert np.linalg.norm(a) == pytest.approx(1.0, abs=1e-12)
        assert math.degrees(math.acos(a[2])) == pytest.approx(o["inclination_deg"], abs=1e-9)
        assert a[0] > 0.2  # wind from the South blows the aerostat North (+x)
    # the default is the shared atmosphere profile; more shear -> slightly less inclined
    d = rows[1]["inclination_deg"] - rows[0]["inclination_deg"]
    assert 0.05 < d < 1.0, d
    assert rows[0]["along_track"] < rows[1]["along_track"] < rows[2]["along_track"]


def test_static_mode_without_aero_and_stretch_is_the_catenary(fmu):
    """Eq 2.11 through the FMU: independent parametric catenary, aerostat drag at its own altitude."""
    o = static_outputs(fmu, tether_aerodynamics=False, stretching=False, static_tolerance=1e-9)
    md = {x.name: x for x in read_model_description(fmu).modelVariables}
    l, r, cd = 6000.0, 32.5, 0.2
    w = float(md["linear_density"].start) * G0
    lift = 319.2e3
    z = 5000.0
    for _ in range(100):
        u = 20.1 * (max(z, 10.0) / 6000.0) ** 0.3
        h = 0.5 * isa_density(z) * cd * math.pi * r * r * u * u
        vt, vb = lift, lift - w * l
        x = h / w * (math.asinh(vt / h) - math.asinh(vb / h))
        z = h / w * (math.hypot(1.0, vt / h) - math.hypot(1.0, vb / h))
    print(f"\ncatenary: along {x:.3f} m, altitude {z:.3f} m; FMU {o['along_track']:.3f} m, {o['altitude']:.3f} m")
    assert o["along_track"] == pytest.approx(x, rel=1e-3)
    assert o["altitude"] == pytest.approx(z, rel=1e-3)
    assert o["tension_top"] == pytest.approx(math.hypot(h, lift), rel=1e-3)
    assert o["tension_ground"] == pytest.approx(math.hypot(h, lift - w * l), rel=1e-3)


def test_dynamic_at_rest_stays_on_the_static_solution_for_an_hour(tmp_path, aerostat):
    out = tmp_path / "mean.csv"
    t0 = time.perf_counter()
    p = run_aerostat(["run", ROOT / "examples/tether-mean-wind.ssd", "--fmu-dir", FMU_DIR,
                      "--stop", 3600, "--step", 0.1, "--output-interval", 1, "--output", out])
    wall = time.perf_counter() - t0
    assert p.returncode == 0, p.stderr
    d = read_csv(out)
    assert d["time"][-1] == pytest.approx(3600.0)
    s = col(d, "TetherStatic.", "inclination_deg")
    y = col(d, "TetherDynamic.", "inclination_deg")
    ts = col(d, "TetherStatic.", "tension_top")
    ty = col(d, "TetherDynamic.", "tension_top")
    dev = np.abs(y - s).max()
    print(f"\nmean wind, 1 h at rest (wall {wall:.2f} s): static {s[0]:.4f} deg, dynamic "
          f"{y.min():.4f}-{y.max():.4f} deg, max |diff| {dev:.5f} deg; T_top static "
          f"{ts[0] / 1e3:.2f} kN, dynamic {ty[-1] / 1e3:.2f} kN")
    assert np.ptp(s) == 0.0  # static mode: inputs constant, solution cached
    assert dev < 0.1
    assert np.abs(ty / ts - 1).max() < 0.01
    assert np.abs(col(d, "TetherDynamic.", "altitude") - col(d, "TetherStatic.", "altitude")).max() < 5.0


def make_slave(fmu, tmp_path, name):
    md = read_model_description(fmu)
    unzipdir = extract(fmu, unzipdir=str(tmp_path / name))
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier="Tether", instanceName=name)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    return s, vr


def outputs_of(s, vr):
    return s.getReal([vr[o] for o in OUTPUTS])


def test_fmu_state_save_restore_bit_for_bit(fmu, tmp_path):
    s, vr = make_slave(fmu, tmp_path, "a")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.setInteger([vr["mode"], vr["element_count"]], [1, 50])
    s.setReal([vr["gust_amplitude"], vr["gust_onset"], vr["gust_rise"], vr["gust_fall"]], [10.5, 5.0, 30.0, 30.0])
    s.enterInitializationMode()
    s.exitInitializationMode()
    h, t = 0.1, 0.0
    for _ in range(200):
        s.doStep(t, h)
        t += h
    t_save = t
    state = s.getFMUstate()
    blob = s.serializeFMUstate(state)

    def run(n, gust):
        nonlocal t
        rows = []
        for k in range(n):
            s.setReal([vr["gust_speed"]], [gust(k)])
            s.doStep(t, h)
            t += h
            rows.append(outputs_of(s, vr))
        return np.array(rows)

    gust = lambda k: 0.5 * math.sin(0.05 * k)  # noqa: E731
    ref = run(300, gust)
    s.setFMUstate(state)
    t = t_save
    again = run(300, gust)
    s.setFMUstate(s.deSerializeFMUstate(blob))
    t = t_save
    from_blob = run(300, gust)
    s.freeFMUstate(state)
    s.terminate()
    s.freeInstance()
    # a fresh instance restored from the serialised bytes (dynamic model rebuilt from the state)
    s2, _ = make_slave(fmu, tmp_path, "b")
    s2.instantiate()
    s2.setupExperiment(startTime=0.0)
    s2.enterInitializationMode()
    s2.exitInitializationMode()
    s2.setFMUstate(s2.deSerializeFMUstate(blob))
    s, t = s2, t_save
    fresh = run(300, gust)
    s2.terminate()
    s2.freeInstance()
    print(f"\nstate restore: inclination at save + 30 s = {ref[-1][4]:.6f} deg, blob {len(blob)} bytes")
    assert np.ptp(ref[:, 4]) > 0.1  # the gust moves the tether: the comparison is not trivial
    assert ref.tobytes() == again.tobytes()
    assert ref.tobytes() == from_blob.tobytes()
    assert ref.tobytes() == fresh.tobytes()


def ideal_axial_spring_period(fmu, altitude):
    """2.3: aerostat (mass + added mass) on the tether as an ideal axial spring, k = Y A / l,
    with a third of the tether mass."""
    v = {x.name: float(x.start) for x in read_model_description(fmu).modelVariables
         if x.start is not None and x.type == "Real"}
    ya = v["youngs_modulus"] * math.pi * v["diameter"] ** 2 / 4
    m = (v["aerostat_mass"] + v["added_mass_coefficient"] * isa_density(altitude) * 4 / 3 * math.pi
         * v["aerostat_radius"] ** 3 + v["linear_density"] * v["length"] / 3)
    return 2 * math.pi * math.sqrt(m / (ya / v["length"]))


def oscillation_period(t, x, window_s):
    dt = t[1] - t[0]
    w = int(round(window_s / dt))
    trend = np.convolve(x, np.ones(w) / w, mode="same")
    r, tt = (x - trend)[w:-w], t[w:-w]
    up = tt[1:][(r[:-1] < 0) & (r[1:] >= 0)]
    return np.diff(up), r


def test_gust_scenario_through_aerostat(tmp_path, aerostat, fmu):
    """4.5.2 / Fig 4.8: 10.5 m/s along-track gust from the mean-wind state, one hour."""
    out = tmp_path / "gust.csv"
    t0 = time.perf_counter()
    p = run_aerostat(["run", ROOT / "examples/tether-gust.ssd", "--fmu-dir", FMU_DIR, "--stop", 3600,
                      "--step", 0.1, "--output-interval", 1, "--output", out])
    wall = time.perf_counter() - t0
    assert p.returncode == 0, p.stderr
    d = read_csv(out)
    t = d["time"]
    incl = col(d, "Tether.", "inclination_deg")
    tt = col(d, "Tether.", "tension_top")
    g = col(d, "Tether.", "gust_total")
    k, kt = incl.argmax(), tt.argmax()
    print(f"\ngust (wall {wall:.2f} s for 3600 s at 0.1 s): inclination {incl[0]:.2f} -> peak "
          f"{incl[k]:.2f} deg at t = {t[k]:.0f} s, end {incl[-1]:.3f} deg; T_top {tt[0] / 1e3:.1f} -> "
          f"peak {tt[kt] / 1e3:.1f} kN (+{(tt[kt] / tt[0] - 1) * 100:.1f} %) at t = {t[kt]:.0f} s; "
          f"along-track max {col(d, 'Tether.', 'along_track').max():.0f} m, altitude min "
          f"{col(d, 'Tether.', 'altitude').min():.0f} m")
    assert t[-1] == pytest.approx(3600.0)
    assert g.max() == pytest.approx(10.5, abs=1e-3) and g[0] == 0.0
    assert abs(incl[0] - 15.25) < 2.0
    assert 26.0 < incl[k] < 31.0  # Fig 4.8: ~15 deg -> ~29 deg
    assert 360.0 < t[k] < 600.0  # after the gust peak at 360 s (lag of the over-damped swing)
    assert 0.05 < tt[kt] / tt[0] - 1 < 0.15  # Redi: +9 % (366 kN)
    assert abs(incl[-1] - incl[0]) < 0.1  # back to the mean-wind state


def test_oscillation_period_is_the_ideal_axial_spring(tmp_path, aerostat, fmu):
    """2.3: the tension oscillation after a sharp-edged gust (5 s rise, held) has the period of
    an ideal axial spring. (The smooth 300 s gust hardly excites it.)"""
    out = tmp_path / "sharp.csv"
    p = run_aerostat(["run", ROOT / "examples/tether-gust.ssd", "--fmu-dir", FMU_DIR, "--stop", 300,
                      "--step", 0.1, "--set", "Tether.gust_rise=5", "--set", "Tether.gust_hold=1000",
                      "--output", out])
    assert p.returncode == 0, p.stderr
    d = read_csv(out)
    t, tt = d["time"], col(d, "Tether.", "tension_top")
    m = t >= 65.0
    periods, resid = oscillation_period(t[m], tt[m], 60.0)
    ideal = ideal_axial_spring_period(fmu, float(col(d, "Tether.", "altitude")[0]))
    print(f"\nsharp gust: tension oscillation periods {np.round(periods, 2)} s (amplitude "
          f"{np.abs(resid).max() / 1e3:.2f} kN), ideal axial spring {ideal:.2f} s")
    assert len(periods) >= 2
    assert periods[0] == pytest.approx(ideal, rel=0.05)
