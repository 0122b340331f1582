"""AzimuthDrive FMU from fmpy: validation, default experiment, the pure-torque mode
against J theta'' = tau, and the fans + wheel mode delivering a 500 N m demand."""
import math

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from conftest import FMU_DIR

FMU = FMU_DIR / "AzimuthDrive.fmu"
J = 3.21e7  # aerostat inertia about the tether axis (thesis 4.5.1)


@pytest.fixture(scope="module")
def fmu():
    assert FMU.exists(), f"{FMU} missing: run `cargo xtask package`"
    return str(FMU)


def test_validate_finds_no_problem(fmu):
    problems = validate_fmu(fmu)
    assert problems == [], problems


def test_interface(fmu):
    md = read_model_description(fmu)
    v = {x.name: x for x in md.modelVariables}
    assert v["torque_demand"].causality == "input" and v["disturbance_torque"].causality == "input"
    assert v["mode"].type == "Integer" and v["mode"].causality == "parameter"
    assert float(v["inertia"].start) == J
    for name in ["azimuth", "azimuth_rate", "applied_torque", "wheel_speed", "wheel_momentum",
                 "wheel_unloading", "fan1_speed", "fan2_speed", "fan1_thrust", "fan2_thrust",
                 "wheel_power", "fan1_power", "fan2_power", "total_power", "energy"]:
        assert v[name].causality == "output", name
    assert v["wheel_unloading"].type == "Boolean"


def test_default_experiment(fmu):
    md = read_model_description(fmu)
    de = md.defaultExperiment
    r = simulate_fmu(fmu)
    assert r["time"][0] == pytest.approx(float(de.startTime))
    assert r["time"][-1] == pytest.approx(float(de.stopTime))
    for name in r.dtype.names:
        assert np.all(np.isfinite(r[name].astype(float))), name
    # no demand, no disturbance: nothing moves from the start value (the operating point's azimuth)
    start = next(float(v.start) for v in md.modelVariables if v.name == "initial_azimuth")
    assert start != 0.0
    assert np.all(r["azimuth"] == start) and np.all(r["total_power"] == 0.0)


def test_pure_torque_mode_is_j_theta_ddot_equals_tau(fmu):
    tau, w0, th0 = 43.2e6, 1e-3, 0.5
    r = simulate_fmu(fmu, start_values={"mode": 0, "torque_demand": tau, "initial_rate": w0,
                                        "initial_azimuth": th0},
                     stop_time=20.0, step_size=0.1, output_interval=0.1)
    t = r["time"]
    th = th0 + w0 * t + 0.5 * tau / J * t**2
    w = w0 + tau / J * t
    np.testing.assert_allclose(r["azimuth"], th, rtol=1e-12, atol=0)
    np.testing.assert_allclose(r["azimuth_rate"], w, rtol=1e-12, atol=0)
    assert np.all(r["applied_torque"] == tau)


def test_fans_and_wheel_deliver_a_500_n_m_step_in_steady_state(fmu):
    r = simulate_fmu(fmu, start_values={"mode": 1, "torque_demand": 500.0}, stop_time=10.0,
                     step_size=0.01, output_interval=0.1)
    late = r["time"] >= 5.0
    # above 220 N m the fans alone act (Fig 4.36): fan 1 pushes, fan 2 is off, the wheel idles
    assert np.allclose(r["applied_torque"][late], 500.0, rtol=1e-3)
    assert np.allclose(r["fan1_thrust"][late] * 32.5, 500.0, rtol=1e-3)
    assert np.all(r["fan2_thrust"][late] == 0.0)
    # 500 N m needs 15.4 N: just above the 119 rpm cut-in speed of eq 4.49
    rpm = r["fan1_speed"][late] * 60 / (2 * math.pi)
    assert np.all((rpm > 119.2) & (rpm < 121.0)), rpm
    assert np.all(np.abs(r["wheel_momentum"][late]) < 1.0)
    # the aerostat accelerates at 500 / J once the fan is up to speed
    t = r["time"]
    i, k = np.searchsorted(t, 6.0), np.searchsorted(t, 9.0)
    acc = (r["azimuth_rate"][k] - r["azimuth_rate"][i]) / (t[k] - t[i])
    assert acc == pytest.approx(500.0 / J, rel=2e-3)
    assert r["total_power"][-1] > 0.0 and r["energy"][-1] > 0.0


def test_fmu_state_save_restore_is_bit_for_bit(fmu, tmp_path):
    from fmpy import extract
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(fmu)
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu, str(tmp_path / "x")),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="az")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    out = [vr[n] for n in ["azimuth", "azimuth_rate", "wheel_speed", "fan1_speed", "energy"]]

    def run(t, n, demand):
        s.setReal([vr["torque_demand"]], [demand])
        for _ in range(n):
            s.doStep(t, 0.1)
            t += 0.1
        return t

    t = run(0.0, 480, 100.0)  # wheel close to saturation
    state = s.serializeFMUstate(s.getFMUstate())
    run(t, 200, 150.0)  # crosses an unloading event
    a = s.getReal(out)
    s.setFMUstate(s.deSerializeFMUstate(state))
    run(t, 200, 150.0)
    b = s.getReal(out)
    assert a == b  # bit for bit
    assert s.getInteger([vr["unload_count"]]) == [1]
    s.terminate()
    s.freeInstance()
