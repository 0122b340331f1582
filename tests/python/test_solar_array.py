"""Tests of the SolarArray FMU with fmpy and of the coupled solar-midsummer system with `aerostat`.

Run from the repository root after `cargo xtask package` and
`cargo build --release -p aerostat-master`:

    pytest -s tests/python/test_solar_array.py

`-s` shows the measured figures (areas, powers, daily energies).
"""

import csv
import math

import numpy as np
import pytest

import fmpy
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from conftest import FMU_DIR, SSP_DIR, run_aerostat

FMU = FMU_DIR / "SolarArray.fmu"
SSP = SSP_DIR / "solar-midsummer.ssp"

R = 32.5
A = math.radians(60.0)
ETA0 = 0.20 * 0.76  # 0.152 at 298.15 K
CAP, AGLIETTI, REDI = 0, 1, 2

INPUTS = ["direct_irradiance", "diffuse_irradiance", "reflected_irradiance", "pointing_error",
          "ground_angle", "sun_elevation", "cell_temperature", "sun_azimuth"]
# the interface before axis_mode/axis_azimuth/axis_elevation/sun_azimuth were appended
ORIGINAL_VARIABLES = [
    "configuration", "sphere_radius", "cap_half_angle", "central_cap_angle", "step_count", "step_layout",
    "cell_efficiency", "cover_transmittance", "temperature_coefficient", "reference_temperature",
    "diffuse_model", "cap_method", "perfect_tracking", "pointing_error_offset", "direct_irradiance",
    "diffuse_irradiance", "reflected_irradiance", "pointing_error", "ground_angle", "sun_elevation",
    "cell_temperature", "array_area", "direct_power", "diffuse_reflected_power", "total_power", "lit_area",
    "efficiency", "energy", "applied_pointing_error", "applied_ground_angle"]
APPENDED_VARIABLES = ["axis_mode", "axis_azimuth", "axis_elevation", "sun_azimuth"]
OUTPUTS = ["direct_power", "diffuse_reflected_power", "total_power", "lit_area", "efficiency",
           "energy", "applied_pointing_error", "applied_ground_angle"]


@pytest.fixture(scope="module")
def fmu():
    assert FMU.exists(), f"{FMU} not built (run `cargo xtask package`)"
    return str(FMU)


# No Sun, the array axis vertical, the cells at 25 °C: what these tests set inputs from (the start
# values are the coupled midsummer-noon operating point instead).
IN_THE_DARK = dict(direct_irradiance=0.0, diffuse_irradiance=0.0, reflected_irradiance=0.0, ground_angle=math.pi,
                   sun_elevation=0.0, cell_temperature=298.15, sun_azimuth=0.0)


def one_step(fmu, stop=60.0, **start):
    """Simulate one 60 s step with the given start values; returns the last row as a dict."""
    r = simulate_fmu(fmu, start_values={**IN_THE_DARK, **start}, stop_time=stop, step_size=60.0, output_interval=60.0,
                     output=OUTPUTS + ["array_area"])
    return {n: float(r[n][-1]) for n in r.dtype.names}


def test_validate(fmu):
    problems = validate_fmu(fmu)
    assert problems == [], problems


def test_model_description(fmu):
    md = fmpy.read_model_description(fmu)
    assert md.coSimulation.modelIdentifier == "SolarArray"
    by_name = {v.name: v for v in md.modelVariables}
    for n in INPUTS:
        assert by_name[n].causality == "input", n
    for n in OUTPUTS:
        assert by_name[n].causality == "output", n
    assert by_name["array_area"].causality == "calculatedParameter"
    assert by_name["configuration"].type == "Integer"
    assert by_name["perfect_tracking"].type == "Boolean"
    assert float(by_name["cell_temperature"].start) == pytest.approx(273.66, abs=0.01)  # the operating point's
    assert by_name["direct_irradiance"].declaredType.name == "Irradiance"
    assert by_name["total_power"].declaredType.name == "Power"
    deps = {u.variable.name: sorted(d.name for d in (u.dependencies or [])) for u in md.outputs}
    # direct feedthrough from the inputs; the energy integral has none
    assert deps["total_power"] == sorted(INPUTS)
    # sun_elevation and sun_azimuth set beta_s with a fixed axis (axis_mode = 2)
    assert deps["direct_power"] == sorted(["direct_irradiance", "pointing_error", "cell_temperature",
                                           "sun_elevation", "sun_azimuth"])
    assert "sun_elevation" in deps["diffuse_reflected_power"]
    assert deps["efficiency"] == ["cell_temperature"]
    assert deps["energy"] == []
    de = md.defaultExperiment
    assert float(de.startTime) == 0.0 and float(de.stopTime) == 86400.0


def test_simulate_default_experiment(fmu):
    # 0..86400 s, 60 s, in the dark
    r = simulate_fmu(fmu, start_values=IN_THE_DARK, output=OUTPUTS + ["array_area"])
    assert r["time"][0] == 0.0
    assert r["time"][-1] == pytest.approx(86400.0)
    assert len(r) > 100 and np.all(np.diff(r["time"]) > 0.0)
    assert np.all(r["total_power"] == 0.0)  # no light by default
    assert np.all(r["energy"] == 0.0)
    assert np.all(r["efficiency"] == pytest.approx(ETA0, rel=1e-15))
    assert round(float(r["array_area"][-1])) == 3318
    # default ground_angle = pi (axis up), no pointing error: whole cap lit
    assert np.all(r["lit_area"] == pytest.approx(float(r["array_area"][-1]), rel=1e-12))


@pytest.mark.parametrize("configuration", [CAP, AGLIETTI, REDI])
def test_zero_pointing_error_is_projected_rim_disc(fmu, configuration):
    """Eqs 3.9 / 3.19: with beta_s = 0 the direct power is I eta pi r^2 sin^2 a for every array."""
    v = one_step(fmu, configuration=configuration, direct_irradiance=1000.0, pointing_error=0.0)
    expected = 1000.0 * ETA0 * math.pi * R**2 * math.sin(A) ** 2
    print(f"\nconfiguration {configuration}: direct power at 0 deg {v['direct_power']:.6f} W "
          f"(I eta pi r^2 sin^2 a = {expected:.6f} W)")
    assert v["direct_power"] == pytest.approx(expected, rel=1e-13, abs=0.0)
    assert v["total_power"] == v["direct_power"]
    assert v["efficiency"] == pytest.approx(ETA0, rel=1e-15)
    assert v["lit_area"] == pytest.approx(v["array_area"], rel=1e-12)


def test_array_areas(fmu):
    cap = one_step(fmu, configuration=CAP)["array_area"]
    redi = one_step(fmu, configuration=REDI)["array_area"]
    agl = one_step(fmu, configuration=AGLIETTI)["array_area"]
    print(f"\nareas: cap {cap:.3f} m2 (eq 3.28: 3318), Redi {redi:.3f} m2 (eq 3.29: 2493), "
          f"Aglietti {agl:.3f} m2; difference cap - Redi {cap - redi:.2f} m2")
    assert round(cap) == 3318
    assert round(redi) == 2493
    assert cap == pytest.approx(2 * math.pi * R**2 * (1 - math.cos(A)), rel=1e-14)
    ac = math.radians(15.0)
    assert redi == pytest.approx(2 * math.pi * R**2 * (1 - math.cos(ac))
                                 + math.pi * R**2 * (math.sin(A) ** 2 - math.sin(ac) ** 2), rel=1e-13)
    # custom stepped configuration with Redi's a_c and N is Redi's array
    custom = one_step(fmu, configuration=3, central_cap_angle=ac, step_count=10)["array_area"]
    assert custom == redi


@pytest.mark.parametrize("configuration", [CAP, REDI])
def test_temperature_dependence_eq_5_42(fmu, configuration):
    """eta = eta0 (1 - C_t (T - T0)), eta0 = 0.152 at T0 = 298.15 K, C_t = 1e-3 /K, on all light."""
    light = dict(configuration=configuration, direct_irradiance=1000.0, diffuse_irradiance=60.0,
                 reflected_irradiance=40.0, pointing_error=math.radians(8.0), ground_angle=math.radians(140.0))
    p0 = one_step(fmu, **light)["total_power"]
    for t in (248.15, 298.15, 323.15, 348.15, 373.15):
        v = one_step(fmu, cell_temperature=t, **light)
        f = 1.0 - 1e-3 * (t - 298.15)
        assert v["efficiency"] == pytest.approx(ETA0 * f, rel=1e-14), t
        assert v["total_power"] == pytest.approx(p0 * f, rel=1e-13), t
    # a different coefficient and reference temperature are parameters
    v = one_step(fmu, cell_temperature=320.0, temperature_coefficient=4e-3, reference_temperature=300.0, **light)
    assert v["efficiency"] == pytest.approx(ETA0 * (1 - 4e-3 * 20.0), rel=1e-14)


def test_pointing_error_fig_3_7(fmu):
    """Cap = cosine law while the whole cap is lit (beta_s <= 30 deg), above it beyond; stepped
    arrays below the cosine law, Redi's below Aglietti's."""
    p0 = 1000.0 * ETA0 * math.pi * R**2 * math.sin(A) ** 2
    for deg in (5.0, 20.0, 45.0):
        b = math.radians(deg)
        p = {c: one_step(fmu, configuration=c, direct_irradiance=1000.0, pointing_error=b)["direct_power"]
             for c in (CAP, AGLIETTI, REDI)}
        cosine = p0 * math.cos(b)
        print(f"\n{deg} deg: cap {p[CAP] / p0:.6f}, Aglietti {p[AGLIETTI] / p0:.6f}, "
              f"Redi {p[REDI] / p0:.6f}, cosine {math.cos(b):.6f}")
        if deg <= 30.0:
            assert p[CAP] == pytest.approx(cosine, rel=1e-12)
        else:
            assert p[CAP] > cosine
        assert p[REDI] < p[AGLIETTI] < cosine


def test_perfect_tracking(fmu):
    el = math.radians(50.0)
    v = one_step(fmu, perfect_tracking=True, sun_elevation=el, direct_irradiance=1000.0,
                 pointing_error=1.0, ground_angle=0.2)  # the last two are ignored
    assert v["applied_pointing_error"] == 0.0
    assert v["applied_ground_angle"] == pytest.approx(math.pi / 2 + el, rel=1e-15)
    assert v["direct_power"] == pytest.approx(1000.0 * ETA0 * math.pi * R**2 * math.sin(A) ** 2, rel=1e-13)
    err = math.radians(10.0)
    v = one_step(fmu, perfect_tracking=True, pointing_error_offset=err, sun_elevation=el)
    assert v["applied_pointing_error"] == pytest.approx(err, rel=1e-15)
    assert v["applied_ground_angle"] == pytest.approx(math.pi / 2 + el + err, rel=1e-15)


def test_appended_interface_keeps_value_references(fmu):
    md = fmpy.read_model_description(fmu)
    names = [v.name for v in md.modelVariables]
    assert names == ORIGINAL_VARIABLES + APPENDED_VARIABLES
    for i, v in enumerate(md.modelVariables):
        assert v.valueReference == i, v.name
    by_name = {v.name: v for v in md.modelVariables}
    assert by_name["axis_mode"].type == "Integer" and by_name["axis_mode"].start == "0"
    assert by_name["axis_elevation"].causality == "parameter"
    assert by_name["sun_azimuth"].causality == "input"


def test_axis_mode_1_equals_perfect_tracking(fmu):
    light = dict(sun_elevation=math.radians(35.0), direct_irradiance=1000.0, diffuse_irradiance=40.0,
                 reflected_irradiance=150.0, pointing_error_offset=math.radians(5.0), configuration=REDI)
    a = one_step(fmu, perfect_tracking=True, **light)
    b = one_step(fmu, axis_mode=1, **light)
    for n in OUTPUTS:
        assert a[n] == b[n], n


def test_fixed_vertical_axis(fmu):
    """Thesis 4.2: the array always facing vertical: beta_s = zenith angle of the Sun, beta_g = pi."""
    for el_deg, az_deg in [(62.5, 180.0), (20.0, 100.0), (-5.0, 30.0)]:
        el = math.radians(el_deg)
        light = dict(direct_irradiance=1000.0, diffuse_irradiance=40.0, reflected_irradiance=150.0)
        v = one_step(fmu, axis_mode=2, axis_elevation=math.pi / 2, sun_elevation=el,
                     sun_azimuth=math.radians(az_deg), pointing_error=0.4, ground_angle=0.4, **light)
        assert v["applied_pointing_error"] == pytest.approx(math.pi / 2 - el, abs=1e-14)
        assert v["applied_ground_angle"] == math.pi
        ref = one_step(fmu, pointing_error=v["applied_pointing_error"], ground_angle=math.pi, **light)
        assert v["total_power"] == ref["total_power"]
    # a tilted axis facing the Sun is perfect tracking for the direct beam
    v = one_step(fmu, axis_mode=2, axis_azimuth=math.radians(135.0), axis_elevation=math.radians(40.0),
                 sun_azimuth=math.radians(135.0), sun_elevation=math.radians(40.0), direct_irradiance=1000.0)
    assert v["applied_pointing_error"] == pytest.approx(0.0, abs=1e-12)
    assert v["applied_ground_angle"] == pytest.approx(math.radians(130.0), rel=1e-15)
    assert v["direct_power"] == pytest.approx(1000.0 * ETA0 * math.pi * R**2 * math.sin(A) ** 2, rel=1e-12)


def test_energy_integral(fmu):
    """Constant light for one hour: energy = P * 3600 s; rises linearly."""
    r = simulate_fmu(fmu, start_values={**IN_THE_DARK, **dict(configuration=REDI, direct_irradiance=900.0, diffuse_irradiance=50.0,
                                                              reflected_irradiance=30.0, pointing_error=0.05, ground_angle=2.0)},
                     stop_time=3600.0, step_size=60.0, output=["total_power", "energy"])
    p = float(r["total_power"][-1])
    assert p > 0
    assert r["energy"][0] == 0.0
    assert float(r["energy"][-1]) == pytest.approx(p * 3600.0, rel=1e-13)
    assert np.allclose(r["energy"], p * r["time"], rtol=1e-12, atol=0.0)


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    head = rows[0]
    data = np.array([[float(x) for x in row] for row in rows[1:]])
    return {h: data[:, i] for i, h in enumerate(head)}


def run_midsummer(aerostat, tmp_path, configuration):
    out = tmp_path / f"solar-midsummer-{configuration}.csv"
    p = run_aerostat(["run", SSP, "--step", "60", "--output", out,
                      "--set", f"SolarArray.configuration={configuration}"])
    assert p.returncode == 0, p.stderr
    return read_csv(out)


def test_ssp_valid():
    assert SSP.exists(), f"{SSP} not built (run `cargo xtask package`)"
    from fmpy.ssp.ssd import read_ssd
    ssd = read_ssd(str(SSP), validate=True)
    names = {c.name for c in ssd.system.elements}
    assert names == {"Atmosphere", "SolarArray"}
    ends = {(c.startElement, c.startConnector, c.endElement, c.endConnector) for c in ssd.system.connections}
    assert ("Atmosphere", "direct_normal_irradiance", "SolarArray", "direct_irradiance") in ends
    assert ("Atmosphere", "sun_elevation", "SolarArray", "sun_elevation") in ends


def test_midsummer_coupled(aerostat, tmp_path):
    """The coupled Atmosphere -> SolarArray day with perfect tracking, by `aerostat`, cap and Redi."""
    assert SSP.exists(), f"{SSP} not built (run `cargo xtask package`)"
    res = {}
    for cfg, name in ((CAP, "cap"), (REDI, "Redi stepped")):
        d = run_midsummer(aerostat, tmp_path, cfg)
        t = d["time"]
        assert t[-1] == pytest.approx(86400.0)
        el = d["Atmosphere.sun_elevation"]
        p = d["SolarArray.total_power"]
        pdir = d["SolarArray.direct_power"]
        pdif = d["SolarArray.diffuse_reflected_power"]
        e = d["SolarArray.energy"]
        i = int(np.argmax(p))
        # below the 6 km horizon (dip 2.486 deg + solar radius): no beam (Atmosphere airmass_model = 1)
        night = el < -math.radians(2.486 + 959.63 / 3600.0 + 0.01)
        e_trapz = float(np.sum(0.5 * np.diff(t) * (p[1:] + p[:-1])))
        res[cfg] = dict(peak=p[i], t_peak=t[i], energy=e[-1], el_peak=el[i],
                        e_diffuse=float(np.sum(0.5 * np.diff(t) * (pdif[1:] + pdif[:-1]))))
        print(f"\nmidsummer {name}: peak {p[i] / 1e3:.2f} kW at {t[i] / 3600:.3f} h UTC "
              f"(elevation {math.degrees(el[i]):.2f} deg), daily energy {e[-1] / 3.6e6:.1f} kWh, "
              f"of which diffuse+reflected {res[cfg]['e_diffuse'] / 3.6e6:.1f} kWh; peak diffuse+reflected "
              f"{pdif.max() / 1e3:.3f} kW; night samples {night.sum()}")
        # midday peak: within 10 minutes of the highest Sun (~12:06 UTC at 1.4 W)
        assert abs(t[i] - t[int(np.argmax(el))]) <= 600.0
        assert 11.8 * 3600 < t[i] < 12.4 * 3600
        # perfect tracking: the direct part is I_D eta pi r^2 sin^2 a at every instant
        i_d = d["SolarArray.applied_pointing_error"]
        assert np.all(i_d == 0.0)
        assert np.allclose(pdir, ETA0 * math.pi * R**2 * math.sin(A) ** 2 * d["Atmosphere.direct_normal_irradiance"],
                           rtol=1e-12, atol=1e-9)
        # zero power at night
        assert night.sum() > 300
        assert np.all(p[night] == 0.0)
        assert np.all(p >= 0.0)
        # energy output = trapezium of the recorded power (Gauss-Seidel: SolarArray after Atmosphere)
        assert e[-1] == pytest.approx(e_trapz, rel=1e-12)
        assert np.all(np.diff(e) >= 0.0)
        assert 400e3 < p[i] < 520e3 and p[i] > pdir[i]
    # the same direct power at zero error (eq 3.19), more diffuse/reflected light on the cap
    assert res[CAP]["peak"] > res[REDI]["peak"]
    assert res[CAP]["energy"] > res[REDI]["energy"]
    assert res[CAP]["e_diffuse"] > res[REDI]["e_diffuse"]
    print(f"\ndaily energy cap {res[CAP]['energy'] / 3.6e6:.1f} kWh, Redi {res[REDI]['energy'] / 3.6e6:.1f} kWh "
          f"(ratio {res[REDI]['energy'] / res[CAP]['energy']:.4f})")
