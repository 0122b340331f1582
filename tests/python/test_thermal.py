"""Tests of the Thermal FMU (thesis ch 5) with fmpy.

Run from the repository root after `cargo xtask package`:

    pytest -s tests/python/test_thermal.py          # -s shows the measured figures

The FMU is the release build, so the checks below (coarse meshes, an hour or less of simulated
time) take seconds; the 24 h midsummer day and the convergence / valve studies are release
commands (scripts/thermal-midsummer.sh, `cargo run --release -p thermal-physics --example day|valve|converge`).
"""
import math
import time

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

from conftest import FMU_DIR

FMU = FMU_DIR / "Thermal.fmu"

OUTPUTS = [
    "gas_temperature", "ballonet_temperature", "gas_pressure", "superpressure", "ballonet_volume",
    "ballonet_air_mass", "valve_mass_flow", "net_buoyancy", "envelope_temperature_min",
    "envelope_temperature_mean", "envelope_temperature_max", "cell_temperature_min",
    "cell_temperature_mean", "cell_temperature_max", "electrical_power", "stress_resultant",
    "stress_margin", "energy_residual", "energy_residual_relative", "absorbed_energy",
]

# midsummer noon at 6 km, perfect tracking (Sun elevation 62.5 deg)
NOON = {
    "perfect_tracking": True, "sun_elevation": math.radians(62.5),
    "direct_normal_irradiance": 1000.0, "diffuse_irradiance": 26.0, "reflected_irradiance": 17.0,
    "air_temperature": 255.0, "air_pressure": 47181.0, "relative_humidity": 0.4,
    "wind_speed": 5.0, "ground_temperature": 300.0,
}


@pytest.fixture(scope="module")
def fmu():
    assert FMU.exists(), f"{FMU} not built (run `cargo xtask package`)"
    return str(FMU)


def make_slave(fmu, tmp_path, name):
    md = read_model_description(fmu)
    unzipdir = extract(fmu, unzipdir=str(tmp_path / name))
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier="Thermal", instanceName=name)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    return s, vr


def set_values(s, vr, values):
    for k, v in values.items():
        if isinstance(v, bool):
            s.setBoolean([vr[k]], [v])
        elif isinstance(v, int):
            s.setInteger([vr[k]], [v])
        else:
            s.setReal([vr[k]], [float(v)])


def test_validate(fmu):
    problems = validate_fmu(fmu)
    assert problems == [], problems


def test_interface(fmu):
    md = read_model_description(fmu)
    v = {x.name: x for x in md.modelVariables}
    for p in ["helium_mass", "required_superpressure", "valve_area", "valve_discharge_coefficient",
              "n_elements", "max_substep", "membrane_volume", "perfect_tracking"]:
        assert v[p].causality == "parameter", p
    for i in ["direct_normal_irradiance", "diffuse_irradiance", "reflected_irradiance", "sun_elevation",
              "air_temperature", "air_pressure", "relative_humidity", "wind_speed", "ground_temperature"]:
        assert v[i].causality == "input", i
    for o in OUTPUTS:
        assert v[o].causality == "output", o
    assert v["allowable_superpressure"].causality == "calculatedParameter"


def test_default_experiment_runs_in_seconds(fmu):
    md = read_model_description(fmu)
    de = md.defaultExperiment
    t0 = time.perf_counter()
    r = simulate_fmu(fmu)
    wall = time.perf_counter() - t0
    print(f"\ndefault experiment 0..{de.stopTime} s: {wall:.1f} s wall, T_gas {r['gas_temperature'][-1]:.3f} K")
    assert float(de.stopTime) <= 3600.0
    assert r["time"][-1] == pytest.approx(float(de.stopTime))
    for o in ["gas_temperature", "superpressure", "cell_temperature_max"]:
        assert np.all(np.isfinite(r[o])), o
    assert wall < 60.0


def test_constant_inputs_read_the_equilibrium_at_time_zero(fmu):
    r = simulate_fmu(fmu, start_values={"n_elements": 300, **NOON}, stop_time=1800.0, step_size=60.0,
                     output_interval=60.0)
    tg, sp, cm = r["gas_temperature"], r["superpressure"], r["cell_temperature_max"]
    print(f"\nnoon equilibrium: T_gas {tg[0]:.4f} K, super-pressure {sp[0]:.3f} Pa, max cell {cm[0]:.3f} K, "
          f"drift over 30 min {np.ptp(tg):.2e} K / {np.ptp(sp):.2e} Pa")
    assert tg[0] > NOON["air_temperature"]
    assert np.ptp(tg) < 1e-3
    assert np.ptp(sp) < 0.05
    assert np.ptp(cm) < 1e-3
    assert np.max(np.abs(r["valve_mass_flow"])) < 1e-3


def test_allowable_superpressure_eq_5_66(fmu, tmp_path):
    s, vr = make_slave(fmu, tmp_path, "a")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    set_values(s, vr, {"n_elements": 100})
    s.enterInitializationMode()
    s.exitInitializationMode()
    dp = s.getReal([vr["allowable_superpressure"]])[0]
    s.terminate()
    s.freeInstance()
    print(f"\neq 5.66 allowable super-pressure {dp:.2f} Pa")
    assert dp == pytest.approx(2 * 317600.0 / (4 * 32.5), abs=1e-6)
    assert round(dp) == 4886


def test_fmu_state_save_restore_bit_for_bit(fmu, tmp_path):
    s, vr = make_slave(fmu, tmp_path, "a")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    set_values(s, vr, {"n_elements": 200, "max_substep": 30.0, **NOON})
    s.enterInitializationMode()
    s.exitInitializationMode()
    h, t = 60.0, 0.0
    for _ in range(5):
        s.doStep(t, h)
        t += h
    t_save = t
    state = s.getFMUstate()
    blob = s.serializeFMUstate(state)

    def run(n):
        nonlocal t
        rows = []
        for k in range(n):
            # a cloud passes: the direct irradiance falls and recovers
            s.setReal([vr["direct_normal_irradiance"]], [1000.0 - 600.0 * math.sin(math.pi * k / n)])
            s.doStep(t, h)
            t += h
            rows.append(s.getReal([vr[o] for o in OUTPUTS]))
        return np.array(rows)

    ref = run(10)
    s.setFMUstate(state)
    t = t_save
    again = run(10)
    s.setFMUstate(s.deSerializeFMUstate(blob))
    t = t_save
    from_blob = run(10)
    s.freeFMUstate(state)
    s.terminate()
    s.freeInstance()
    # a fresh instance restored from the bytes (mesh and radiosity operators rebuilt)
    s2, _ = make_slave(fmu, tmp_path, "b")
    s2.instantiate()
    s2.setupExperiment(startTime=0.0)
    set_values(s2, vr, {"n_elements": 60})
    s2.enterInitializationMode()
    s2.exitInitializationMode()
    s2.setFMUstate(s2.deSerializeFMUstate(blob))
    s, t = s2, t_save
    fresh = run(10)
    s2.terminate()
    s2.freeInstance()
    i = OUTPUTS.index("gas_temperature")
    print(f"\nstate restore: T_gas {ref[0, i]:.4f} .. {ref[-1, i]:.4f} K, blob {len(blob)} bytes")
    assert np.ptp(ref[:, OUTPUTS.index("cell_temperature_max")]) > 1.0  # the comparison is not trivial
    assert ref.tobytes() == again.tobytes()
    assert ref.tobytes() == from_blob.tobytes()
    assert ref.tobytes() == fresh.tobytes()
