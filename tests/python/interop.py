"""Running the packaged systems (`target/ssp/*.ssp`) and FMUs in independent FMI tools — fmpy's
`simulate_ssp`/`simulate_fmu` and the ecos engine (PyPI `ecospy`) — exactly as shipped, and
comparing them with `aerostat run`.

What each tool reads of an SSP (checked in their sources, fmpy 0.3.32 and ecos 0.7.2):
* ecos applies the ParameterBindings of each *component* (inline or `.ssv`) when `init` is given
  the parameter set's name; bindings on the system are not read. Our SSDs therefore bind every
  parameter on its component, in one set named after the SSD.
* fmpy's `read_ssd` reads the same bindings, but `simulate_ssp` applies only the `parameter_set`
  argument (names `Component.variable`); [`parameter_set`] builds it from the SSD's bindings,
  which is fmpy's documented way. fmpy keeps every value as the string of the file and sets a
  Boolean as `value != 0.0` (so "false" would be true); the set built here carries Python values.
* fmpy starts every connector at 0 and sets every declared *input* connector before each step, so
  an SSD declares only connected inputs (an unconnected one is held at 0, and its lookup crashes
  `get_connections`). The first step therefore sees 0 on every connected input.

Row alignment, against the master's Jacobi run with the same step (row k = time t0 + k h):
* fmpy's row k is labelled t0 + k h but holds the values after the step to t0 + (k+1) h, i.e.
  the master's row k + 1 (inputs hold the propagated producer outputs).
* ecos's row after step k is labelled t0 + k h. Its inputs hold the producer outputs transferred
  after the step (the master's row k), and outputs without direct feedthrough equal the master's
  row k; outputs with direct feedthrough are read after the next inputs are set (re-evaluated at
  the new inputs), so they are compared through the inputs they feed, not directly.
"""
from __future__ import annotations

import copy
import csv
import dataclasses
import pathlib
import subprocess

import numpy as np
from fmpy import read_model_description
from fmpy.ssp.ssd import Component, Parameter, ParameterSet, read_ssd

from conftest import AEROSTAT, FMU_DIR, ROOT, SSP_DIR


# Short windows of every packaged system: (start, stop, step) in s, from the SSD's start time (ecos
# 0.7.2 ignores a start time: its clock and doStep's communication point always begin at 0). Steps
# are binary fractions so that fmpy's and ecos's accumulated `time += h` lands exactly on the
# master's `t0 + k h`.
WINDOWS = {
    "aerostat-gust": (0.0, 30.0, 0.0625),           # 11:37 UTC: drives started at the demands, dynamic tether
    "aerostat-limit": (0.0, 60.0, 0.0625),          # 03:30 UTC, parked at night, tether fixed at 27.47 deg S
    "aerostat-midsummer": (0.0, 60.0, 0.0625),      # the same with the tether vector input
    "aerostat-midsummer-uncoupled": (0.0, 60.0, 0.0625),
    "annual-energy": (0.0, 43200.0, 120.0),         # 1 January, night to noon, two array orientations
    "atmosphere-midsummer": (0.0, 86400.0, 600.0),
    "azimuth-fans-wheel": (0.0, 60.0, 0.0625),
    "azimuth-pure-torque": (0.0, 60.0, 0.0625),
    "elevation-step": (0.0, 30.0, 0.0625),          # the 90 deg step response (Fig 4.18)
    "solar-midsummer": (0.0, 43200.0, 300.0),       # midnight to noon
    "tether-gust": (0.0, 120.0, 0.125),             # gust onset and rise
    "tether-mean-wind": (0.0, 60.0, 0.125),
    "thermal-midsummer": (0.0, 1200.0, 20.0),
    "tracking-mean-wind": (0.0, 60.0, 0.0625),
}


def packaged_systems():
    return sorted(p.stem for p in SSP_DIR.glob("*.ssp"))


def ssp_path(name):
    return SSP_DIR / f"{name}.ssp"


# ---------------------------------------------------------------------------- SSD reading

def typed(p):
    """A parameter's value as the Python value it denotes (SSV types are those of XML Schema)."""
    if p.type == "Boolean":
        v = str(p.value).strip().lower()
        assert v in ("true", "false", "1", "0"), (p.name, p.value)
        return v in ("true", "1")
    if p.type in ("Integer", "Enumeration"):
        return int(p.value)
    if p.type == "Real":
        return float(p.value)
    return p.value


def bindings(ssd):
    """{Component.variable: typed value} from every ParameterBinding of the SSD: on components
    (names relative to the component) and, for older files, on the system (dotted names)."""
    out = {}
    for b in ssd.system.parameterBindings:
        for s in b.parameterValues:
            for p in s.parameters:
                out[p.name] = (p, typed(p))
    for c in ssd.system.elements:
        if not isinstance(c, Component):
            continue
        for b in c.parameterBindings:
            prefix = c.name + "." + (b.prefix or "")
            for s in b.parameterValues:
                for p in s.parameters:
                    out[prefix + p.name] = (p, typed(p))
    return out


def parameter_set(ssd, overrides=None):
    """fmpy's `parameter_set` for `simulate_ssp` from the SSD's bindings (fmpy applies no binding
    itself), with typed values; `overrides` {Component.variable: value} replace or add values."""
    values = {k: (p.type, v) for k, (p, v) in bindings(ssd).items()}
    for k, v in (overrides or {}).items():
        values[k] = (values.get(k, ("Real",))[0], v)
    return ParameterSet(name=ssd.name, parameters=[Parameter(name=k, type=t, value=v) for k, (t, v) in values.items()])


def parameter_set_names(ssd):
    """Names of the parameter sets bound on components (ecos applies one by name)."""
    names = set()
    for c in ssd.system.elements:
        for b in getattr(c, "parameterBindings", []):
            for s in b.parameterValues:
                names.add(s.name)
    return sorted(names)


@dataclasses.dataclass
class Connector:
    component: str
    name: str
    kind: str
    type: str          # Real / Integer / Boolean
    feedthrough: bool  # output depending directly on an input of its FMU

    @property
    def path(self):
        return f"{self.component}.{self.name}"


_MD_CACHE = {}


def model_description(fmu_name):
    if fmu_name not in _MD_CACHE:
        _MD_CACHE[fmu_name] = read_model_description(str(FMU_DIR / fmu_name), validate=False)
    return _MD_CACHE[fmu_name]


def output_dependencies(md):
    """{output name: names of the inputs it depends on directly}; no `dependencies` = all."""
    inputs = [v.name for v in md.modelVariables if v.causality == "input"]
    out = {}
    for o in md.outputs:
        deps = o.dependencies
        out[o.variable.name] = set(inputs) if deps is None else {d.name for d in deps if d.causality == "input"}
    return out


def connectors(ssd):
    """Every declared connector with its FMI type; an output counts as feedthrough when it depends
    directly on an input that is connected in this system."""
    fed = set(connections(ssd))
    out = []
    for c in ssd.system.elements:
        md = model_description(pathlib.Path(c.source).name)
        types = {v.name: v.type for v in md.modelVariables}
        deps = output_dependencies(md)
        for k in c.connectors:
            ft = k.kind == "output" and any(f"{c.name}.{d}" in fed for d in deps.get(k.name, ()))
            out.append(Connector(c.name, k.name, k.kind, types[k.name], ft))
    return out


def connections(ssd):
    """{end Component.connector: start Component.connector}."""
    return {f"{c.endElement}.{c.endConnector}": f"{c.startElement}.{c.startConnector}" for c in ssd.system.connections}


# ---------------------------------------------------------------------------- runs

def single_fmu_ssd(path, fmu):
    """Writes an SSD at `path` holding the FMU `fmu` alone (inputs and parameters at their start
    values, as its reference CSV was written); returns the path."""
    path.write_text(
        '<?xml version="1.0" encoding="UTF-8"?>\n<ssd:SystemStructureDescription '
        'xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="r">'
        f'<ssd:System name="R"><ssd:Elements><ssd:Component name="{fmu}" source="resources/{fmu}.fmu"/>'
        "</ssd:Elements></ssd:System></ssd:SystemStructureDescription>\n")
    return path


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def run_master(ssp, start, stop, h, out, extra=()):
    args = [str(AEROSTAT), "run", str(ssp), "--start", str(start), "--stop", str(stop), "--step", str(h),
            "--algorithm", "jacobi", "--output", str(out), *map(str, extra)]
    p = subprocess.run(args, capture_output=True, text=True, cwd=ROOT)
    if p.returncode != 0:
        raise RuntimeError(f"aerostat run failed ({p.returncode}): {p.stderr[-2000:]}")
    return read_csv(out)


def run_fmpy(ssp, start, stop, h):
    """fmpy's SSP loop, unmodified, with the SSD's bindings as `parameter_set`."""
    from fmpy.ssp.simulation import simulate_ssp

    ssd = read_ssd(str(ssp))
    r = simulate_ssp(str(ssp), start_time=start, stop_time=stop, step_size=h, parameter_set=parameter_set(ssd))
    return {name: np.asarray(r[name], dtype=float) for name in r.dtype.names}


def run_ecos(ssp, start, stop, h, after_init=()):
    """ecos's fixed-step engine on the SSP, the SSD's parameter set applied by name; every
    declared connector read after initialisation and after each step. `after_init`
    [(Component.variable, FMI type)] are read once after initialisation, into `out["after_init"]`."""
    from ecospy import EcosLib, EcosSimulation

    EcosLib.set_log_level("warn")
    ssd = read_ssd(str(ssp))
    names = parameter_set_names(ssd)
    assert len(names) <= 1, f"one parameter set per system expected, got {names}"
    conns = connectors(ssd)
    rows = []
    with EcosSimulation(ssp_path=str(ssp), step_size=h) as sim:
        getter = {"Real": sim.get_real, "Integer": sim.get_integer, "Enumeration": sim.get_integer,
                  "Boolean": sim.get_bool}

        def record():
            rows.append([sim.get_time()] + [float(getter[c.type](f"{c.component}::{c.name}")) for c in conns])

        if not sim.init(start, names[0] if names else None):
            raise RuntimeError("ecos init failed")
        initial = {k: getter[t]("::".join(k.split(".", 1))) for k, t in after_init}
        record()
        n = int(round((stop - start) / h))
        for _ in range(n):
            sim.step(1)
            record()
        sim.terminate()
    a = np.array(rows)
    out = {"time": a[:, 0]}
    for i, c in enumerate(conns):
        out[c.path] = a[:, i + 1]
    out["after_init"] = initial
    return out


# ---------------------------------------------------------------------------- comparison

# Smallest column magnitude a difference is measured against (SI units: 1 um, 1 urad, 1 uW...), so
# that a column that is zero up to rounding (1e-27 m) does not turn its noise into 100 %.
SCALE_FLOOR = 1e-6


@dataclasses.dataclass
class Agreement:
    compared: int                # columns compared
    rows: int
    worst_column: str
    worst_abs: float
    worst_rel: float             # largest |a - b| over the compared rows / max(max |b| over the run, SCALE_FLOOR)
    per_column: dict


def agreement(tool_cols, master, pairs, rows):
    """`pairs` [(tool column, master column)], `rows` (tool rows, master rows) index arrays."""
    ti, mi = rows
    per = {}
    for tc, mc in pairs:
        a = tool_cols[tc][ti]
        b = master[mc][mi]
        d = float(np.max(np.abs(a - b))) if len(a) else 0.0
        whole = master[mc]
        scale = max(float(np.max(np.abs(whole))) if len(whole) else 0.0, SCALE_FLOOR)
        per[tc] = (d, d / scale)
    worst = max(per, key=lambda k: per[k][1])
    return Agreement(len(per), len(ti), worst, per[worst][0], per[worst][1], per)


def master_column(path, conns_by_end):
    """The master's CSV column holding a connector's value (an input carries its producer's)."""
    return conns_by_end.get(path, path)


def compare_fmpy(ssd, fm, master, first_row=1):
    """fmpy's rows from `first_row` on (row 0 holds the step with unpropagated zero inputs)."""
    by_end = connections(ssd)
    pairs = [(c.path, master_column(c.path, by_end)) for c in connectors(ssd)]
    pairs = [(a, b) for a, b in pairs if b in master]
    n = min(len(fm["time"]), len(master["time"]) - 1)
    h = master["time"][1] - master["time"][0]
    assert np.allclose(fm["time"][:n] + h, master["time"][1:n + 1], rtol=0, atol=1e-9)
    return agreement(fm, master, pairs, (np.arange(first_row, n), np.arange(first_row + 1, n + 1)))


def compare_ecos(ssd, ec, master):
    by_end = connections(ssd)
    pairs = [(c.path, master_column(c.path, by_end)) for c in connectors(ssd) if not c.feedthrough]
    pairs = [(a, b) for a, b in pairs if b in master]
    n = min(len(ec["time"]), len(master["time"]))
    assert np.allclose(ec["time"][:n], master["time"][:n], atol=1e-9)
    return agreement(ec, master, pairs, (np.arange(n), np.arange(n)))


# ---------------------------------------------------------------------------- the matrix

# What a cell must meet to read "ok", per comparison kind: the largest |tool - reference| over the
# compared rows and columns, relative to the reference column's largest magnitude over the whole
# run (floored at SCALE_FLOOR). Anything else reads "differs (figure)" and fails its test unless
# tests/python/known_differences.toml lists it, with its reason, as a known difference of that tool.
TOLERANCE = {
    # a tool's run of a packaged system against `aerostat run --algorithm jacobi` (same window,
    # same step; the bound for an importer of the coupled systems)
    "system": 1e-6,
    # win64 aerostat.exe under Wine against linux64 aerostat (another C runtime's libm, see
    # test_platforms.py)
    "system-platform": 1e-6,
    # an FMU alone at its start values against its reference CSV on linux64 (the same binary and
    # calls: the CSV text's rounding only)
    "fmu": 1e-9,
    # a win64 FMU under Wine against the reference CSV written on linux64
    "fmu-platform": 1e-6,
    # an FMI 3.0 twin on another platform (aarch64-linux under qemu-user, x86_64-windows under
    # Wine) against its FMI 2.0 twin's reference CSV written on x86_64-linux: other libm
    "fmu3-platform": 1e-6,
}

# Column order of the platform x importer matrix.
COLUMNS = {
    "system": ["linux64 aerostat.fmpy", "linux64 fmpy simulate_ssp", "linux64 ecos", "win64 aerostat.exe (Wine)"],
    "fmu": ["linux64 aerostat", "linux64 fmpy", "linux64 ecos", "linux64 fmi crate", "win64 aerostat.exe (Wine)",
            "darwin64 (structure)"],
    # FMI 3.0 twins against their FMI 2.0 twin's reference CSV (test_fmi3.py): bit for bit on
    # x86_64-linux; other platforms within TOLERANCE["fmu3-platform"]
    "fmu3": ["x86_64-linux aerostat", "x86_64-linux fmpy", "x86_64-linux ecos", "x86_64-linux fmi crate (fmi3)",
             "aarch64-linux run_ssd (qemu-user)", "x86_64-windows aerostat.exe (Wine)", "x86_64-darwin, aarch64-darwin"],
}

KNOWN_DIFFERENCES_FILE = pathlib.Path(__file__).with_name("known_differences.toml")


def known_differences():
    """{(tool, system or FMU): entry} from known_differences.toml; each entry has `reason` and
    `max_rel` (the largest figure accepted: a known difference that grows is a regression)."""
    import tomllib

    data = tomllib.loads(KNOWN_DIFFERENCES_FILE.read_text())
    out = {}
    for e in data.get("difference", []):
        missing = [k for k in ("tool", "row", "reason", "max_rel") if k not in e]
        assert not missing, f"{KNOWN_DIFFERENCES_FILE.name}: entry {e} lacks {missing}"
        key = (e["tool"], e["row"])
        assert key not in out, f"{KNOWN_DIFFERENCES_FILE.name}: {key} listed twice"
        out[key] = e
    return out


KNOWN = known_differences()


def verdict(kind, row, tool, worst_rel, detail):
    """Notes the cell for `row` x `tool` and returns None if it passes, else why it fails. "ok" when
    `worst_rel` is within TOLERANCE[kind]; otherwise "differs (figure)", which passes only as a
    listed known difference within its `max_rel`. A listed difference that now agrees fails too
    (the entry is stale)."""
    tol = TOLERANCE[kind]
    known = KNOWN.get((tool, row))
    if worst_rel <= tol:
        note(kind.split("-")[0], row, tool, f"ok ({detail})")
        if known:
            return f"{tool} x {row} agrees ({worst_rel:.1e} <= {tol:.0e}) but is listed in {KNOWN_DIFFERENCES_FILE.name}: remove the entry"
        return None
    text = f"differs ({worst_rel:.1e}; {detail})"
    if known is None:
        note(kind.split("-")[0], row, tool, text + ", NOT a known difference")
        return f"{tool} x {row}: {worst_rel:.2e} > {tol:.0e} ({detail}); not in {KNOWN_DIFFERENCES_FILE.name}"
    note(kind.split("-")[0], row, tool, text + ", known difference (see below)")
    if worst_rel > known["max_rel"]:
        return f"{tool} x {row}: known difference grew: {worst_rel:.2e} > max_rel {known['max_rel']:.1e} ({detail})"
    return None


def check(kind, row, tool, worst_rel, detail):
    """`verdict`, asserting it."""
    why = verdict(kind, row, tool, worst_rel, detail)
    assert why is None, why


MATRIX = {"system": {}, "fmu": {}, "fmu3": {}}


def note(kind, row, tool, text):
    MATRIX[kind].setdefault(row, {})[tool] = text


def matrix_markdown():
    lines = ["# Interop matrix (FMI version x platform x importer)", "",
             "Produced by `scripts/test-all.sh` (`pytest tests/python`, after `cargo xtask package`): every packaged "
             "system and FMU run unmodified in each tool on each platform. Systems are compared with linux64 "
             "`aerostat run --algorithm jacobi` on the same window and step (interop.WINDOWS); FMUs alone at their "
             "start values with their reference CSV `fmus/<name>/<Id>_ref.csv`; darwin64 binaries cannot run here "
             "and get a structural check (universal x86_64 + arm64 Mach-O, every fmi2* function exported, "
             "system libraries only, install name @rpath/<Id>.dylib).", "",
             "A figure is the largest |tool - reference| over the compared rows and columns relative to the "
             "reference column's largest magnitude over the run (floored at 1e-6; FMU cells on other platforms at "
             "1e-9 and Thermal's valve flow at 1e-6 kg/s, its energy residual against the energy it balances, see "
             "test_platforms.py), with its column. A cell "
             "reads \"ok\" only within the tolerance of its kind; otherwise \"differs\", which fails the test "
             "unless listed with its reason in tests/python/known_differences.toml (listed below).", "",
             "| comparison | tolerance |", "|---|---|",
             f"| system, a tool against linux64 aerostat (Jacobi) | {TOLERANCE['system']:.0e} |",
             f"| system, win64 aerostat.exe (Wine) against linux64 aerostat | {TOLERANCE['system-platform']:.0e} |",
             f"| FMU against its reference CSV, linux64 | {TOLERANCE['fmu']:.0e} |",
             f"| FMU against its reference CSV, win64 (Wine) | {TOLERANCE['fmu-platform']:.0e} |",
             "| FMU, darwin64 | structure as above |",
             "| FMI 3.0 twin against its FMI 2.0 twin's reference CSV, x86_64-linux | bit for bit |",
             f"| FMI 3.0 twin, aarch64-linux (qemu-user) and x86_64-windows (Wine) | {TOLERANCE['fmu3-platform']:.0e} |",
             ""]
    for kind, title in (("system", "Systems (FMI 2.0)"), ("fmu", "FMUs, FMI 2.0 (platform x importer)"),
                        ("fmu3", "FMUs, FMI 3.0 (platform x importer)")):
        rows = MATRIX[kind]
        if not rows:
            continue
        seen = {t for r in rows.values() for t in r}
        tools = [t for t in COLUMNS[kind] if t in seen] + sorted(seen - set(COLUMNS[kind]))
        lines += [f"## {title}", "", "| | " + " | ".join(tools) + " |", "|---|" + "---|" * len(tools)]
        for r in sorted(rows):
            lines.append(f"| {r} | " + " | ".join(rows[r].get(t, "not run") for t in tools) + " |")
        lines.append("")
    lines += ["## Known differences", "", "| tool | system / FMU | accepted up to | reason |", "|---|---|---|---|"]
    for (tool, row), e in sorted(KNOWN.items()):
        lines.append(f"| {tool} | {row} | {e['max_rel']:.1e} | {' '.join(e['reason'].split())} |")
    lines.append("")
    return "\n".join(lines)


def describe(a: Agreement):
    return f"{a.compared} cols x {a.rows} rows, max rel {a.worst_rel:.1e} ({a.worst_column}, abs {a.worst_abs:.3g})"
