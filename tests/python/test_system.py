"""Whole-aerostat systems (issue 8) in fmpy's SSP loop against `aerostat` (Jacobi, same step).

Each scenario's packaged `target/ssp/<name>.ssp` runs in `fmpy.ssp.simulation.simulate_ssp` with
one step size over a short window (CI) and is compared with `aerostat run --algorithm jacobi`.

fmpy differs from the master in three documented ways, handled here:
* it ignores the SSD's ParameterBindings: they are passed as `parameter_set` (`interop.parameter_set`,
  typed values: fmpy would set the string "false" as true);
* it does not propagate connections during initialization and starts every connector at 0 (which
  Thermal refuses: air pressure >= 100 Pa, temperatures >= 100 K; a zero tether vector is
  degenerate). The connected inputs' initialized values (the producers' outputs in the master's
  first CSV row) are therefore added to `parameter_set` as start values, and each component's
  connectors start from its FMU's values after instantiation (a wrapper of fmpy's
  `instantiate_fmu`; fmpy's Jacobi loop itself is unchanged);
* its row i is labelled t_i but holds the outputs after the step to t_i + h.
The Thermal mesh is coarsened to 120 target elements in both runs to keep the window cheap. (The
same systems run unmodified, without these adjustments, in test_interop.py.)
"""
import csv

import numpy as np
import pytest
import fmpy.ssp.simulation as fsim
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd

import interop
from conftest import SSP_DIR, run_aerostat

H = 0.05
MESH = 120
# scenario: (start, stop) of the window (s after the scenario's start time)
WINDOWS = {
    "aerostat-midsummer": (1650.0, 1800.0),   # 03:57:30-04:00:00 UTC: sunrise (03:58:16), tracking starts, acquisition
    "aerostat-limit": (1650.0, 1800.0),       # same window, tether fixed at 27.47 deg S
    "aerostat-gust": (0.0, 120.0),            # 11:37:25 UTC, drives started at the demands, dynamic tether
}
COMPARED = ["Controller.pointing_error_deg", "Controller.azimuth_torque_demand", "Controller.elevation_voltage",
            "AzimuthDrive.azimuth", "AzimuthDrive.wheel_speed", "ElevationDrive.angle", "SolarArray.total_power",
            "Tether.inclination_deg", "Tether.tension_top", "Thermal.gas_temperature", "Thermal.superpressure",
            "Thermal.cell_temperature_max", "Thermal.net_buoyancy"]
# Tolerances on the largest difference over the window, relative to max(|value|) over the window
# (absolute for the pointing error, deg). Measured (2026-12-12): gust window <= 4e-11 relative; sunrise
# windows (tracking switches on, saturated slews): pointing error 5.8e-6 deg, azimuth torque demand
# 5.2e-5 relative (3.7 N m), everything else <= 7e-7 relative.
REL_TOL = 2e-4
POINTING_TOL = 1e-4


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def run_both(name, tmp_path, monkeypatch):
    start, stop = WINDOWS[name]
    ssp = SSP_DIR / f"{name}.ssp"
    assert ssp.exists(), f"{ssp} missing: run `cargo xtask package`"
    out = tmp_path / f"{name}.csv"
    p = run_aerostat(["run", ssp, "--start", start, "--stop", stop, "--step", H, "--algorithm", "jacobi",
                      "--set", f"Thermal.n_elements={MESH}", "--output", out])
    assert p.returncode == 0, p.stderr
    ours = read_csv(out)

    ssd = read_ssd(str(ssp))
    start_values = {f"{c.endElement}.{c.endConnector}": float(ours[f"{c.startElement}.{c.startConnector}"][0])
                    for c in ssd.system.connections}
    params = interop.parameter_set(ssd, {"Thermal.n_elements": MESH, **start_values})

    original = fsim.instantiate_fmu

    def instantiate_from_fmu_values(component, *args, **kwargs):
        original(component, *args, **kwargs)
        for connector in component.connectors:
            connector.value = fsim.get_value(component, connector.name)

    monkeypatch.setattr(fsim, "instantiate_fmu", instantiate_from_fmu_values)
    ref = simulate_ssp(str(ssp), start_time=start, stop_time=stop, step_size=H, parameter_set=params)
    return ref, ours


@pytest.mark.parametrize("name", list(WINDOWS))
def test_fmpy_ssp_loop_agrees_with_aerostat_jacobi(name, tmp_path, monkeypatch, aerostat):
    ref, ours = run_both(name, tmp_path, monkeypatch)
    start, stop = WINDOWS[name]
    n = min(len(ref), len(ours["time"]) - 1)
    assert n >= int(round((stop - start) / H)) - 1
    np.testing.assert_allclose(ref["time"][:n] + H, ours["time"][1:n + 1], atol=1e-9)
    worst = {}
    for col in COMPARED:
        a, b = ref[col][:n], ours[col][1:n + 1]
        d = float(np.max(np.abs(a - b)))
        scale = float(np.max(np.abs(b))) or 1.0
        worst[col] = (d, d / scale)
    print(f"\n{name}, {start:g}-{stop:g} s, h = {H}: largest fmpy - aerostat differences (absolute, relative to max):")
    for col, (d, r) in worst.items():
        print(f"  {col}: {d:.3e} ({r:.2e})")
    assert worst["Controller.pointing_error_deg"][0] <= POINTING_TOL, worst
    for col, (d, r) in worst.items():
        assert r <= REL_TOL, (col, worst)
    # the window is not trivial: the Sun is tracked (pointing error small at the end)
    assert ours["Controller.pointing_error_deg"][-1] < 1.81
