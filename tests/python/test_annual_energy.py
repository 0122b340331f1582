"""The annual-energy scenario (thesis 4.2, Fig 4.1): fmpy's SSP simulation of the packaged
target/ssp/annual-energy.ssp against `aerostat` on a short window, 21 June 2026 09:00-15:00 UTC
at 60 s, single step size.

Alignment (see README "Running an FMU or a system from fmpy"): fmpy starts every connector at 0, steps all
components from the previous step's connector values, and labels row k with the step's start
time t_k while holding the outputs after the step. So fmpy's Atmosphere row k is aerostat's row
k+1 (outputs at t_{k+1}); the arrays in fmpy row k have the Atmosphere values of t_k as inputs,
which is what aerostat's Gauss-Seidel row k shows (rows k >= 1; row 0 had zero inputs). The
energy integral starts from the power of each run's first step: 0 W in fmpy (zero inputs), P(t_1)
in aerostat (Gauss-Seidel hands the arrays the Atmosphere's values at t_1): fmpy's energy is
aerostat's minus h/2 P(t_1).

Tolerance: relative 1e-9 (of each column's largest magnitude) on every compared column; the same
FMU code on the same inputs in practice agrees to the last bit or to rounding.

    pytest -s tests/python/test_annual_energy.py     # -s prints the largest differences
"""
import csv

import numpy as np
import pytest
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd

import interop
from conftest import SSP_DIR, run_aerostat

SSP = SSP_DIR / "annual-energy.ssp"
START, STOP, H = 9 * 3600.0, 15 * 3600.0, 60.0
REL_TOL = 1e-9
ATMOSPHERE = ["sun_elevation", "sun_azimuth", "direct_normal_irradiance", "diffuse_irradiance",
              "reflected_irradiance"]
ARRAY = ["total_power", "direct_power", "diffuse_reflected_power", "applied_pointing_error",
         "applied_ground_angle", "lit_area"]


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


@pytest.fixture(scope="module")
def runs(tmp_path_factory, aerostat):
    assert SSP.exists(), f"{SSP} not built (run `cargo xtask package`)"
    ssd = read_ssd(str(SSP))
    bound = {k: v for k, (_, v) in interop.bindings(ssd).items()}
    assert bound["Vertical.axis_mode"] == 2 and bound["Tracking.axis_mode"] == 1
    # fmpy does not apply the SSD's bindings itself: pass them, with the window's date
    params = interop.parameter_set(ssd, {"Atmosphere.start_month": 6, "Atmosphere.start_day": 21})
    ref = simulate_ssp(str(SSP), start_time=START, stop_time=STOP, step_size=H, parameter_set=params)
    out = tmp_path_factory.mktemp("annual") / "aerostat.csv"
    p = run_aerostat(["run", SSP, "--start", START, "--stop", STOP, "--step", H, "--output", out,
                      "--set", "Atmosphere.start_month=6", "--set", "Atmosphere.start_day=21"])
    assert p.returncode == 0, p.stderr
    return ref, read_csv(out)


def test_ssp_structure():
    ssd = read_ssd(str(SSP), validate=True)
    assert {c.name for c in ssd.system.elements} == {"Atmosphere", "Tracking", "Vertical"}
    ends = {(c.startElement, c.startConnector, c.endElement, c.endConnector) for c in ssd.system.connections}
    for arr in ("Tracking", "Vertical"):
        for a, b in [("direct_normal_irradiance", "direct_irradiance"), ("diffuse_irradiance", "diffuse_irradiance"),
                     ("reflected_irradiance", "reflected_irradiance"), ("sun_elevation", "sun_elevation"),
                     ("sun_azimuth", "sun_azimuth")]:
            assert ("Atmosphere", a, arr, b) in ends


def test_fmpy_ssp_agrees_with_aerostat_on_the_midsummer_window(runs):
    ref, ours = runs
    n = len(ref)
    assert n == round((STOP - START) / H)
    assert ours["time"][0] == START and ours["time"][-1] == STOP and len(ours["time"]) == n + 1
    np.testing.assert_array_equal(ref["time"], ours["time"][:n])
    worst = {}

    def compare(name, a, b):
        scale = max(np.max(np.abs(b)), 1e-300)
        d = float(np.max(np.abs(a - b)))
        worst[name] = (d, d / scale)
        assert d <= REL_TOL * scale, (name, d, scale)

    for v in ATMOSPHERE:
        compare(f"Atmosphere.{v}", ref[f"Atmosphere.{v}"][: n - 1], ours[f"Atmosphere.{v}"][1:n])
    for arr in ("Tracking", "Vertical"):
        for v in ARRAY:
            compare(f"{arr}.{v}", ref[f"{arr}.{v}"][1:n], ours[f"{arr}.{v}"][1:n])
        # fmpy's first step saw zero inputs: power 0, energy from 0 W; aerostat's from P(t_1)
        assert ref[f"{arr}.total_power"][0] == 0.0
        offset = 0.5 * H * ours[f"{arr}.total_power"][1]
        compare(f"{arr}.energy (+ h/2 P(t1))", ref[f"{arr}.energy"][1:n] + offset, ours[f"{arr}.energy"][1:n])
    print("\nlargest |fmpy - aerostat| (absolute, relative to the column's max):")
    for k, (d, r) in worst.items():
        print(f"  {k}: {d:.3e} ({r:.1e})")
    # the window's physics: tracking above vertical, both near their midsummer noon peaks
    pt, pv = ours["Tracking.total_power"], ours["Vertical.total_power"]
    assert np.all(pt >= pv) and 400e3 < pt.max() < 520e3 and 250e3 < pv.max() < pt.max()
    e_t, e_v = ours["Tracking.energy"][-1], ours["Vertical.energy"][-1]
    print(f"  window energy: tracking {e_t / 3.6e6:.1f} kWh, vertical {e_v / 3.6e6:.1f} kWh, ratio {e_t / e_v:.4f}")
