"""The installed wheel: README snippets verbatim, the in-process run against the CLI's CSV bit
for bit, the packaged FMUs in fmpy, studies against the CLI's table, errors."""
import math
import os
import pathlib
import re
import shutil
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

import aerostat
from conftest import ROOT, run_cli


def readme_python_blocks():
    """The ```python blocks of README.md's `## Python` section, in order."""
    text = (ROOT / "README.md").read_text()
    start = text.index("\n## Python\n")
    end = text.index("\n## ", start + 1)
    blocks = re.findall(r"```python\n(.*?)```", text[start:end], re.S)
    assert len(blocks) >= 3, "the README's Python section lost its snippets"
    return blocks


def csv_table(path):
    """A CSV written by `aerostat run`: header, and each value parsed as Python parses the
    shortest round-trip text (exact)."""
    with open(path) as f:
        header = f.readline().strip().split(",")
        rows = [[float(x) for x in line.split(",")] for line in f if line.strip()]
    return header, np.array(rows)


def assert_bitwise_equal(df, csv_path):
    header, m = csv_table(csv_path)
    assert header == ["time", *df.columns], "same columns in the same order"
    got = np.column_stack([df.index.to_numpy(), df.to_numpy()])
    assert got.shape == m.shape
    same = (got.view(np.uint64) == m.view(np.uint64)) | (np.isnan(got) & np.isnan(m))
    bad = np.argwhere(~same)
    assert bad.size == 0, f"{len(bad)} values differ, first at row {bad[0][0]} column {header[bad[0][1]]}: {got[tuple(bad[0])]!r} vs {m[tuple(bad[0])]!r}"


def test_the_wheel_carries_the_seven_fmus_every_system_and_the_binary(cli):
    assert aerostat.fmus() == sorted(
        ["AzimuthDrive", "Atmosphere", "Controller", "ElevationDrive", "SolarArray", "Tether", "Thermal"]
    )
    shipped = {p.stem for p in (ROOT / "examples").glob("*.ssd")}
    assert set(aerostat.ssps()) == shipped
    for name in aerostat.fmus():
        p = aerostat.fmu(name)
        assert isinstance(p, str) and os.path.isfile(p) and p.endswith(f"{name}.fmu")
    r = subprocess.run([cli, "--version"], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.startswith("aerostat "), r


def test_readme_python_snippets_run_verbatim(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    ns = {}
    for block in readme_python_blocks():
        exec(compile(block, "README.md (Python section)", "exec"), ns)
    df, day, r, sweep, fm = ns["df"], ns["day"], ns["r"], ns["sweep"], ns["fm"]
    # Elevation step with the gain 1000 V/rad: the drive reaches the 90 deg demand (1.81 deg tolerance).
    assert df.index[0] == 0.0 and df.index[-1] == 20.0 and len(df) == 2001
    assert df.attrs["units"]["ElevationDrive.angle"] == "rad"
    # Midsummer: rows every 1 s over 600 s; power and super-pressure physical.
    assert len(day) == 601 and day.index[-1] == 600.0
    assert day["SolarArray.total_power"].max() > 0 and day.attrs["units"]["Thermal.superpressure"] == "Pa"
    # fmpy on the packaged FMU: eq 4.43's steady rate at 24 V (see tests/python/test_fmpy.py).
    kg, km, ke, res, b1 = 1686.0, 1.268, 1.268, 0.1, 0.156
    assert r["rate"][-1] == pytest.approx(24.0 / (kg * ke + res * b1 * kg**2 / (2 * kg * km)), rel=1e-6)
    # The coupled day through fmpy's FMU objects (Jacobi) against the master's Gauss-Seidel run of the
    # same day: 43.0 kW at 600 s (03:40 UTC, tracking) within the two schemes' 1 %.
    assert fm["time"][-1] == 600.0 and fm["SolarArray.total_power"][-1] > 40e3
    assert fm["SolarArray.total_power"][-1] == pytest.approx(day["SolarArray.total_power"].iloc[-1], rel=1e-2)
    # The sweep gives the README's table-3.1 figures for the cap: 6693 kWh at 0 deg, 6277 kWh at 20 deg.
    assert list(sweep["status"]) == ["ok"] * 3
    e = dict(zip(sweep["pointing_error_deg"], sweep["daily_energy_kwh"]))
    assert round(e[0]) == 6693 and round(e[20]) == 6277 and e[0] > e[10] > e[20]
    assert sweep.attrs["units"]["daily_energy_kwh"] == "kWh"


@pytest.mark.parametrize(
    "system, opts",
    [
        ("elevation-step", dict(stop=30, step=0.01, set={"Controller.elevation_gain": 1000}, output_interval=0.5)),
        ("elevation-step", dict(stop=5.005, step=0.01, algorithm="jacobi")),
        (
            "aerostat-midsummer",
            dict(stop=300, step=0.05, output_interval=1, component_steps={"SolarArray": 1, "Tether": 1, "Thermal": 20}),
        ),
    ],
    ids=["gain-interval", "jacobi-short-last-step", "midsummer-multirate"],
)
def test_run_equals_the_cli_csv_bit_for_bit(cli, tmp_path, system, opts):
    df = aerostat.run(system, progress=False, **opts)
    args = ["run", aerostat.ssp(system), "--stop", repr(float(opts["stop"])), "--step", repr(opts["step"])]
    args += ["--algorithm", opts.get("algorithm", "gauss-seidel"), "--output", tmp_path / "x.csv"]
    for k, v in opts.get("set", {}).items():
        args += ["--set", f"{k}={v}"]
    for k, v in opts.get("component_steps", {}).items():
        args += ["--component-step", f"{k}={v}"]
    if "output_interval" in opts:
        args += ["--output-interval", repr(float(opts["output_interval"]))]
    run_cli(cli, *args)
    assert_bitwise_equal(df, tmp_path / "x.csv")
    assert df.index[-1] == pytest.approx(float(opts["stop"]), abs=1e-9)


def test_an_ssd_runs_with_the_packaged_fmus(cli, tmp_path):
    ssd = ROOT / "examples" / "elevation-step.ssd"
    df = aerostat.run(ssd, stop=2, step=0.01, progress=False)
    run_cli(cli, "run", ssd, "--stop", "2", "--step", "0.01", "--fmu-dir", pathlib.Path(aerostat.fmu("Thermal")).parent, "--output", tmp_path / "y.csv")
    assert_bitwise_equal(df, tmp_path / "y.csv")


@pytest.mark.parametrize("system, opts", [
    ("aerostat-midsummer", dict(stop_time=120, step_size=0.05, output_interval=1,
                                component_steps={"SolarArray": 1, "Tether": 1, "Thermal": 20})),
    ("elevation-step", dict(stop_time=5.005, step_size=0.01)),
], ids=["midsummer-multirate", "short-last-step"])
def test_the_fmpy_driver_equals_the_in_process_jacobi_run_bit_for_bit(system, opts):
    """aerostat.fmpy.simulate_ssp (fmpy's FMU2Slave objects) against aerostat.run(algorithm="jacobi")
    on the same packaged system: the same FMI calls with the same values give the same bits."""
    import aerostat.fmpy

    fm = aerostat.fmpy.simulate_ssp(system, **opts)
    df = aerostat.run(system, stop=opts["stop_time"], step=opts["step_size"], algorithm="jacobi",
                      component_steps=opts.get("component_steps", {}), output_interval=opts.get("output_interval"),
                      progress=False)
    assert list(fm.dtype.names) == ["time", *df.columns]
    got = np.column_stack([fm[c].astype(float) for c in fm.dtype.names])
    want = np.column_stack([df.index.to_numpy(), df.to_numpy(dtype=float)])
    assert got.shape == want.shape
    assert np.array_equal(got.view(np.uint64), want.view(np.uint64))


def test_fmpy_reads_every_packaged_fmu_as_fmi2_cosimulation():
    from fmpy import read_model_description

    for name in aerostat.fmus():
        md = read_model_description(aerostat.fmu(name))
        assert md.fmiVersion == "2.0" and md.coSimulation.modelIdentifier == name


def test_a_bad_set_name_raises_with_the_variable_named():
    with pytest.raises(aerostat.AerostatError, match="Controller has no variable `no_such_gain`"):
        aerostat.run("elevation-step", stop=1, set={"Controller.no_such_gain": 1.0}, progress=False)
    with pytest.raises(aerostat.AerostatError, match="not a valid Real value"):
        aerostat.run("elevation-step", stop=1, set={"Controller.elevation_gain": "fast"}, progress=False)
    with pytest.raises(aerostat.AerostatError, match="unknown algorithm `gs2`"):
        aerostat.run("elevation-step", stop=1, algorithm="gs2", progress=False)


def test_unknown_names_list_the_known_ones():
    with pytest.raises(KeyError, match="known: .*ElevationDrive.*Thermal"):
        aerostat.fmu("Thermals")
    with pytest.raises(KeyError, match="known: .*aerostat-midsummer"):
        aerostat.ssp("midsummer")
    with pytest.raises(KeyError, match="known: .*aerostat-midsummer"):
        aerostat.run("midsummer", stop=1)


def test_an_error_in_a_run_names_the_fmu_the_call_and_the_time():
    # The Thermal FMU refuses a helium mass below its declared minimum (1 kg): the master's message.
    with pytest.raises(aerostat.AerostatError) as e:
        aerostat.run("aerostat-midsummer", stop=10, step=0.05, set={"Thermal.helium_mass": -5.0}, progress=False)
    msg = str(e.value)
    assert "Thermal.helium_mass" in msg and "fmi2SetReal returned fmi2Error at t = 0 s" in msg, msg
    assert "rejected helium_mass = -5.0: below min = 1" in msg, msg
    with pytest.raises(aerostat.AerostatError, match="component step Thermal=0.07: must be a positive integer multiple of the base step 0.05"):
        aerostat.run("aerostat-midsummer", stop=10, step=0.05, component_steps={"Thermal": 0.07}, progress=False)


def test_a_progress_callback_error_stops_the_run_and_is_raised_as_itself():
    calls = []

    def progress(done, total, t):
        calls.append(done)
        if done > 0:
            raise KeyboardInterrupt  # what Ctrl-C raises in the callback's place

    with pytest.raises(KeyboardInterrupt):
        aerostat.run("elevation-step", stop=150, step=0.01, progress=progress)
    assert calls[0] == 0 and len(calls) == 2, calls


STUDY_TOML = """name = "gain-sweep"
[system]
path = "{ssp}"
stop = 120.0
step = 0.01
[[factor]]
name = "gain"
set = "Controller.elevation_gain"
values = [400, 1000, 1630]
[metrics]
final_angle_deg = {{ expr = "deg(final(ElevationDrive.angle))", unit = "deg" }}
settle_s = {{ expr = "first_time(abs(deg(ElevationDrive.angle) - 90) < 1.81)", unit = "s" }}
"""


def study_dict(ssp):
    return {
        "name": "gain-sweep",
        "system": {"path": ssp, "stop": 120.0, "step": 0.01},
        "factor": [{"name": "gain", "set": "Controller.elevation_gain", "values": [400, 1000, 1630]}],
        "metrics": {
            "final_angle_deg": {"expr": "deg(final(ElevationDrive.angle))", "unit": "deg"},
            "settle_s": {"expr": "first_time(abs(deg(ElevationDrive.angle) - 90) < 1.81)", "unit": "s"},
        },
    }


def without_wall(df):
    return df.drop(columns=["wall_s"]).reset_index(drop=True)


def test_study_equals_the_cli_table_and_resumes(cli, tmp_path):
    ssp = aerostat.ssp("elevation-step")
    toml = tmp_path / "gain-sweep.toml"
    toml.write_text(STUDY_TOML.format(ssp=ssp))
    run_cli(cli, "study", "run", toml, "--out", tmp_path / "cli", "--quiet")
    expected = aerostat.read_results(tmp_path / "cli")
    from_file = aerostat.study(toml, jobs=2, out=tmp_path / "file", progress=False)
    from_dict = aerostat.study(study_dict(ssp), jobs=1, out=tmp_path / "dict", progress=False)
    pd.testing.assert_frame_equal(without_wall(from_file), without_wall(expected), check_exact=True)
    pd.testing.assert_frame_equal(without_wall(from_dict), without_wall(expected), check_exact=True)
    assert list(expected["gain"]) == [400, 1000, 1630] and (expected["status"] == "ok").all()
    assert from_dict.attrs["units"] == {"gain": "", "final_angle_deg": "deg", "settle_s": "s"}
    # The 90 deg step (48 V saturation) ends within the 1.81 deg tolerance at every gain, sooner
    # at a higher gain (thesis 4.6-4.7, Fig 4.18).
    assert np.all(np.abs(expected["final_angle_deg"] - 90.0) < 1.81)
    assert expected["settle_s"].is_monotonic_decreasing and expected["settle_s"].iloc[-1] < expected["settle_s"].iloc[0]
    # Resume: nothing left to run, the same table.
    again = aerostat.study(study_dict(ssp), out=tmp_path / "dict", resume=True, progress=False)
    assert "0 run now, 3 from before" in again.attrs["summary"]
    pd.testing.assert_frame_equal(again, from_dict, check_exact=True)
    with pytest.raises(aerostat.AerostatError, match="already holds results"):
        aerostat.study(study_dict(ssp), out=tmp_path / "dict", progress=False)


def test_a_study_dict_with_an_unknown_or_bad_key_is_refused_by_name(tmp_path):
    bad = study_dict(aerostat.ssp("elevation-step"))
    bad["system"]["step"] = -0.01
    with pytest.raises(aerostat.AerostatError, match="system.step"):
        aerostat.study(bad, out=tmp_path / "bad", progress=False)
    bad = study_dict(aerostat.ssp("elevation-step"))
    bad["factor"][0]["valuez"] = [1]
    with pytest.raises(aerostat.AerostatError, match="valuez"):
        aerostat.study(bad, out=tmp_path / "bad2", progress=False)


def test_a_study_on_dask_equals_the_embedded_table(tmp_path):
    pytest.importorskip("distributed")
    from distributed import LocalCluster

    ssp = aerostat.ssp("elevation-step")
    embedded = aerostat.study(study_dict(ssp), out=tmp_path / "embedded", progress=False)
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None) as c:
        on_dask = aerostat.study(study_dict(ssp), dask=c.scheduler_address, out=tmp_path / "dask")
    assert on_dask.attrs["executor"].startswith("dask")
    pd.testing.assert_frame_equal(without_wall(on_dask), without_wall(embedded), check_exact=True)


def test_the_notebook_runs_and_plots(tmp_path):
    import nbformat
    from nbclient import NotebookClient

    path = ROOT / "examples" / "notebooks" / "midsummer.ipynb"
    nb = nbformat.read(path, as_version=4)
    NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
    images = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", []) if "image/png" in o.get("data", {})]
    assert len(images) >= 4, f"{len(images)} figures"
    text = "".join(o.get("text", "") for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", []))
    checks = dict(re.findall(r"CHECK (\w+) = (\S+)", text))
    # Tracking holds the 1.81 deg tolerance once the Sun is acquired (thesis 4.9); the sweep's cap energy
    # at 0 deg is the README's table-3.1 figure.
    assert float(checks["tracking_error_max_deg"]) < 1.81, checks
    assert round(float(checks["energy_0deg_kwh"])) == 6693, checks


def test_ctrl_c_interrupts_a_run_with_keyboard_interrupt():
    import signal

    code = """
import sys, aerostat
def progress(done, total, t):
    if done == 0:
        print("started", flush=True)
try:
    aerostat.run("aerostat-midsummer", step=0.05, progress=progress)
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(3)
print("not interrupted", flush=True)
"""
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline().strip() == "started"
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=300)
    finally:
        p.kill()
    assert p.returncode == 3 and out.strip() == "interrupted", (p.returncode, out, err)


def test_ctrl_c_stops_a_study_and_resume_completes_it(tmp_path):
    import signal

    spec = study_dict(aerostat.ssp("elevation-step"))
    spec["factor"][0]["values"] = list(range(400, 2000, 40))  # 40 cases
    code = f"""
import sys, aerostat
def progress(done, total):
    print("case", done, flush=True)
try:
    aerostat.study({spec!r}, out={str(tmp_path / "s")!r}, progress=progress)
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(3)
"""
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline().strip() == "case 1"
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=300)
    finally:
        p.kill()
    assert p.returncode == 3 and out.strip().endswith("interrupted"), (p.returncode, out, err)
    journal = pd.read_csv(tmp_path / "s" / "cases.csv")
    assert 1 <= len(journal) < 40, len(journal)
    done = aerostat.study(spec, out=tmp_path / "s", resume=True, progress=False)
    assert len(done) == 40 and (done["status"] == "ok").all()
    assert f"{40 - len(journal)} run now, {len(journal)} from before" in done.attrs["summary"]
    assert list(done["gain"]) == spec["factor"][0]["values"]
