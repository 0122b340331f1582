"""Tests of the Atmosphere FMU with fmpy, against pvlib oracles.

Run from the repository root after `cargo xtask package`:

    FMU_DIR=target/fmu pytest -s tests/python/test_atmosphere.py

Needs fmpy, pvlib (>= 0.10), numpy, pandas, pytest. `-s` shows the measured figures.
"""

import os
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import fmpy  # noqa: E402
import pvlib  # noqa: E402
from fmpy import simulate_fmu  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

from conftest import FMU_DIR, SSP_DIR  # noqa: E402

FMU = FMU_DIR / "Atmosphere.fmu"
SSP = SSP_DIR / "atmosphere-midsummer.ssp"

LAT, LON, ALT = 50.93, -1.40, 6000.0
# Delta T = TT - UT1 for SPA's ephemeris time: the FMU's `delta_t` parameter defaults to 69.2 s
# (the 2025-2026 IERS value) and the same value is given to pvlib, so both evaluate the same
# ephemeris instant. (It only moves the Sun's longitude by ~1e-5 deg/s: 67 vs 69.2 s changes the
# PSA comparison by < 1e-4 deg; PSA works in UT and has no Delta T.)
DELTA_T = 69.2

OUTPUTS = [
    "sun_azimuth", "sun_elevation", "sun_vector_x", "sun_vector_y", "sun_vector_z",
    "direct_normal_irradiance", "diffuse_irradiance", "reflected_irradiance",
    "extraterrestrial_irradiance", "air_temperature", "air_pressure", "air_density",
    "relative_humidity", "wind_speed", "wind_direction", "dynamic_pressure",
    "ground_temperature", "ground_ir_flux", "sky_temperature",
]


@pytest.fixture(scope="module")
def fmu():
    assert FMU.exists(), f"{FMU} not built (run `cargo xtask package`)"
    return str(FMU)


def start_values(ts, **extra):
    """FMU start parameters for a UTC pandas Timestamp."""
    v = dict(start_year=ts.year, start_month=ts.month, start_day=ts.day, start_hour=ts.hour,
             start_minute=ts.minute, start_second=float(ts.second), air_model=0)
    v.update(extra)
    return v


def test_validate(fmu):
    problems = validate_fmu(fmu)
    assert problems == [], problems


def test_model_description(fmu):
    md = fmpy.read_model_description(fmu)
    by_name = {v.name: v for v in md.modelVariables}
    for name in OUTPUTS:
        assert by_name[name].causality == "output", name
    assert by_name["sun_elevation"].declaredType.name == "Angle"
    assert by_name["gust_speed"].causality == "input"
    # only the wind outputs depend on the gust input
    deps = {u.variable.name: [d.name for d in (u.dependencies or [])] for u in md.outputs}
    for name in OUTPUTS:
        expected = ["gust_speed"] if name in ("wind_speed", "dynamic_pressure") else []
        assert deps[name] == expected, (name, deps[name])


def test_simulate_default_experiment(fmu):
    # the default experiment (21 June 2026, 24 h, 60 s step, 6 km) from midnight in ISA air
    r = simulate_fmu(fmu, start_values={"start_hour": 0, "air_model": 0})
    assert r["time"][-1] == pytest.approx(86400.0)
    el = np.degrees(r["sun_elevation"])
    i = int(np.argmax(el))
    print(f"\n6 km, 2026-06-21: max elevation {el[i]:.3f} deg at {r['time'][i] / 3600:.3f} h UTC: "
          f"I_D {r['direct_normal_irradiance'][i]:.1f}, I_S {r['diffuse_irradiance'][i]:.1f}, "
          f"I_R {r['reflected_irradiance'][i]:.1f}, I_0 {r['extraterrestrial_irradiance'][i]:.1f} W/m2")
    assert 62.2 < el[i] < 62.8
    assert 1100 < r["direct_normal_irradiance"][i] < 1200
    # From 6 km the beam reaches the aerostat until the Sun's upper limb meets the dipped horizon
    # (dip 2.486 deg + solar radius 0.267 deg; airmass_model = 1, the default).
    night = el < -(2.486 + 959.63 / 3600.0) - 0.01
    assert np.all(r["direct_normal_irradiance"][night] == 0.0)
    assert np.all(r["diffuse_irradiance"][el < 0] == 0.0)
    assert np.all(r["air_temperature"] == pytest.approx(249.15))  # ISA at 6 km (eq 2.65)
    assert np.all(r["air_density"] == pytest.approx(0.6597, abs=1e-4))
    vec = np.stack([r["sun_vector_x"], r["sun_vector_y"], r["sun_vector_z"]])
    assert np.allclose(np.linalg.norm(vec, axis=0), 1.0)
    assert np.allclose(vec[2], np.sin(r["sun_elevation"]))


def test_ssp_valid():
    assert SSP.exists(), f"{SSP} not built (run `cargo xtask package`)"
    from fmpy.ssp.ssd import read_ssd
    ssd = read_ssd(str(SSP), validate=True)
    comp = ssd.system.elements[0]
    assert comp.name == "Atmosphere"
    assert {c.name for c in comp.connectors} >= set(OUTPUTS)


def sun_vector(az, el):
    """Eqs 4.1-4.2: global axes x North, y West, z up; azimuth clockwise from North."""
    return np.stack([np.cos(el) * np.cos(az), -np.cos(el) * np.sin(az), np.sin(el)])


def sun_errors(fmu, **extra):
    """FMU Sun position vs pvlib's spa_python, hourly over 2026 at the default site and 6 km,
    Sun above the horizon. refraction = false: the FMU gives the true topocentric elevation,
    compared with pvlib's unrefracted `elevation` column (not `apparent_elevation`)."""
    t0 = pd.Timestamp("2026-01-01 00:00", tz="UTC")
    r = simulate_fmu(fmu, start_values=start_values(t0, refraction=False, delta_t=DELTA_T, **extra),
                     start_time=0.0, stop_time=365 * 86400.0, step_size=3600.0, output_interval=3600.0,
                     output=["sun_azimuth", "sun_elevation", "sun_vector_x", "sun_vector_y",
                             "sun_vector_z"])
    times = t0 + pd.to_timedelta(r["time"], unit="s")
    assert len(times) == 8761
    spa = pvlib.solarposition.spa_python(times, LAT, LON, altitude=ALT, delta_t=DELTA_T, how="numpy")
    up = spa["elevation"].to_numpy() > 0.0
    el_spa = np.radians(spa["elevation"].to_numpy()[up])
    az_spa = np.radians(spa["azimuth"].to_numpy()[up])
    zen_spa = np.radians(spa["zenith"].to_numpy()[up])
    el = r["sun_elevation"][up]
    az = r["sun_azimuth"][up]
    d_el = np.degrees(np.abs(el - el_spa))
    d_az = np.abs((np.degrees(az - az_spa) + 180.0) % 360.0 - 180.0)
    d_az_sin = d_az * np.sin(zen_spa)
    v_fmu = np.stack([r["sun_vector_x"][up], r["sun_vector_y"][up], r["sun_vector_z"][up]])
    v_spa = sun_vector(az_spa, el_spa)
    # angle between unit vectors via the chord (arccos loses precision near 0)
    sep = np.degrees(2.0 * np.arcsin(np.clip(np.linalg.norm(v_fmu - v_spa, axis=0) / 2.0, 0.0, 1.0)))
    return up.sum(), d_el, d_az, d_az_sin, sep


@pytest.mark.parametrize("algorithm,label", [(1, "NREL SPA (default)"), (2, "corrected PSA"),
                                             (0, "PSA (thesis)")])
def test_sun_position_vs_spa(fmu, algorithm, label):
    """Hourly over 2026 at the default site and 6 km, Sun above the horizon, vs NREL SPA.

    The must-show (0.01 deg) is asserted for the default algorithm (sun_algorithm = 1, NREL SPA)
    and for the corrected PSA (2), which meets it in 2026 (but not in every year to 2050, see the
    README); the thesis' plain PSA (0) is only checked against its known accuracy.
    """
    n_up, d_el, d_az, d_az_sin, sep = sun_errors(fmu, sun_algorithm=algorithm)
    print(f"\nSPA comparison, {label} (sun_algorithm = {algorithm}), 2026 hourly, {n_up} Sun-up "
          f"samples (delta_t = {DELTA_T} s): elevation max {d_el.max():.3g} deg "
          f"(rms {np.sqrt(np.mean(d_el**2)):.3g}), azimuth max {d_az.max():.3g} deg "
          f"(rms {np.sqrt(np.mean(d_az**2)):.3g}), azimuth*sin(zenith) max {d_az_sin.max():.3g} deg, "
          f"Sun-vector angle max {sep.max():.3g} deg")
    assert n_up > 4300
    if algorithm == 0:
        # PSA's hour angle is off by up to 0.0067 deg (1.6 s of time), which 1/sin(zenith)
        # amplifies to ~0.0116 deg in azimuth at the highest Suns; see the README.
        assert d_el.max() < 0.01 and sep.max() < 0.01 and d_az.max() < 0.015
        return
    assert d_el.max() < 0.01
    assert sep.max() < 0.01
    assert d_az_sin.max() < 0.01
    assert d_az.max() < 0.01
    if algorithm == 1:
        # the FMU's SPA (hourly-node interpolation of the geocentric part) reproduces pvlib's
        assert d_el.max() < 1e-6 and d_az.max() < 1e-6 and sep.max() < 1e-6


# Sea-level clear-sky conditions: (UTC time, label). The FMU's own true zenith is passed to
# SPECTRL2 so that only the radiative transfer is compared.
SEA_LEVEL_CASES = [
    ("2026-06-21 12:00", "midsummer noon"),
    ("2026-06-21 16:00", "midsummer afternoon"),
    ("2026-03-20 12:00", "equinox noon"),
    ("2026-12-21 12:00", "midwinter noon"),
]


def table_2_5_tropospheric(rh_percent):
    """Angstrom exponents (lambda < 500 nm, lambda >= 500 nm) of thesis Table 2.5, tropospheric."""
    rh = [0.0, 50.0, 70.0, 80.0, 90.0, 95.0, 98.0, 99.0]
    lo = [1.010, 1.008, 1.005, 0.980, 0.911, 0.864, 0.797, 0.736]
    hi = [2.389, 2.379, 2.357, 2.262, 2.130, 2.058, 1.962, 1.881]
    return np.interp(rh_percent, rh, lo), np.interp(rh_percent, rh, hi)


@pytest.mark.parametrize("when,label", SEA_LEVEL_CASES)
def test_sea_level_dni_vs_spectrl2(fmu, when, label):
    """Broadband direct normal at sea level vs pvlib's SPECTRL2 (Bird & Riordan 1986), 5 %.

    Matched: pressure 101325 Pa (ISA at 0 m), precipitable water 1.4164 cm, ozone 0.3438 atm-cm,
    aerosol optical depth at 500 nm of the library (eq 2.63 at 0 km converted with eq 2.64:
    1.1^n2 * exp(-3.2755) = 0.0474), day of year. Not matchable: the FMU uses the two Table 2.5
    Angstrom exponents (1.008 below / 2.381 above 500 nm) where pvlib has one (alpha = 2.381 is
    used, the exponent of the band holding ~85 % of the direct energy); the FMU integrates the
    ASTM G173 spectrum over 280-4000 nm (2002 lines) scaled to 1367.1 W/m2, SPECTRL2 its own
    122-line spectrum; the FMU uses the Table 2.4 airmass of each extinction type, pvlib one
    relative airmass (Kasten & Young 1989 here) plus its own ozone airmass.
    """
    ts = pd.Timestamp(when, tz="UTC")
    rh = 40.77
    n1, n2 = table_2_5_tropospheric(rh)
    tau500 = 1.1**n2 * np.exp(-3.2755)
    r = simulate_fmu(fmu, start_values=start_values(ts, altitude=0.0, ground_altitude=0.0,
                                                    site_relative_humidity=rh / 100.0,
                                                    precipitable_water=0.014164,
                                                    ozone_column=0.003438, albedo=0.2),
                     stop_time=60.0, step_size=60.0, output_interval=60.0,
                     output=["sun_elevation", "direct_normal_irradiance", "air_pressure"])
    zen = 90.0 - np.degrees(r["sun_elevation"][0])
    dni_fmu = r["direct_normal_irradiance"][0]
    assert r["air_pressure"][0] == pytest.approx(101325.0)
    am = pvlib.atmosphere.get_relative_airmass(zen, model="kastenyoung1989")
    doy = ts.day_of_year
    s = pvlib.spectrum.spectrl2(
        apparent_zenith=np.array([zen]), aoi=np.array([zen]), surface_tilt=0.0, ground_albedo=0.2,
        surface_pressure=101325.0, relative_airmass=np.array([am]), precipitable_water=1.4164,
        ozone=0.3438, aerosol_turbidity_500nm=tau500, dayofyear=np.array([doy]), alpha=n2)
    wl = s["wavelength"]
    dni_ref = float(np.trapezoid(s["dni"][:, 0], wl) if hasattr(np, "trapezoid")
                    else np.trapz(s["dni"][:, 0], wl))
    err = dni_fmu / dni_ref - 1.0
    print(f"\nsea level, {label} ({when} UTC, zenith {zen:.2f} deg, airmass {am:.3f}): "
          f"FMU I_D {dni_fmu:.1f} W/m2, SPECTRL2 {dni_ref:.1f} W/m2, difference {100 * err:+.2f} %")
    assert abs(err) < 0.05
