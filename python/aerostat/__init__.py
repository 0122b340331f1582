"""The solar-aerostat FMUs, its SSP systems and the ``aerostat`` co-simulation master, from Python.

* :func:`fmu` / :func:`ssp`: paths of the packaged FMUs (FMI 2.0 CS) and SSP systems, for fmpy
  or any other FMI tool;
* :func:`run`: a system run by the master in this process, as a pandas DataFrame;
* :func:`study`: a study file (or dict) run in this process (or on Dask), its results table as
  a DataFrame;
* the ``aerostat`` command (the Rust CLI itself, shipped in the wheel).

The Dask bridge of ``aerostat study run --dask`` (:mod:`aerostat.study_bridge`,
:mod:`aerostat.worker`) needs none of this: the extension module is imported only when a function
here needs it, so a source checkout on ``PYTHONPATH`` works without building it.
"""

import json
import os
import pathlib
import subprocess
import sys

__all__ = ["fmu", "ssp", "fmus", "ssps", "run", "study", "AerostatError", "binary", "data_dir"]

_HERE = pathlib.Path(__file__).resolve().parent


def data_dir():
    """Folder of the packaged FMUs (``fmu/``), SSPs (``ssp/``) and binary (``bin/aerostat``):
    ``$AEROSTAT_DATA_DIR`` if set, else the package's ``data/``."""
    return pathlib.Path(os.environ.get("AEROSTAT_DATA_DIR", _HERE / "data"))


def _names(kind, ext):
    return sorted(p.name[: -len(ext)] for p in (data_dir() / kind).glob("*" + ext))


def fmus():
    """Names of the packaged FMUs (model identifiers)."""
    return _names("fmu", ".fmu")


def ssps():
    """Names of the packaged SSP systems."""
    return _names("ssp", ".ssp")


def _find(kind, ext, name):
    p = data_dir() / kind / (name + ext)
    if p.is_file():
        return str(p)
    known = _names(kind, ext)
    hint = ", ".join(known) if known else f"none: {data_dir() / kind} is empty (a source checkout? build the wheel)"
    raise KeyError(f"no packaged {kind.upper()} named {name!r}; known: {hint}")


def fmu(name):
    """Path of the packaged FMU ``name`` (e.g. ``"Thermal"``), a str fmpy (or any FMI tool) takes as is.
    Raises KeyError with the known names."""
    return _find("fmu", ".fmu", name)


def ssp(name):
    """Path of the packaged SSP system ``name`` (e.g. ``"aerostat-midsummer"``); raises KeyError
    with the known names."""
    return _find("ssp", ".ssp", name)


def binary():
    """The ``aerostat`` executable: ``$AEROSTAT`` if set, else the one in the wheel."""
    exe = os.environ.get("AEROSTAT")
    if exe:
        return exe
    p = data_dir() / "bin" / "aerostat"
    if not p.is_file():
        raise FileNotFoundError(f"the aerostat binary is not in this install ({p}); set AEROSTAT to one")
    if not os.access(p, os.X_OK):
        os.chmod(p, 0o755)
    return str(p)


def _ext():
    try:
        from aerostat import _aerostat
    except ImportError as e:  # a source checkout without the built extension
        raise ImportError(
            "aerostat's extension module is not built: install the wheel (scripts/build-wheel.sh, then pip install)"
        ) from e
    return _aerostat


def __getattr__(name):
    if name == "AerostatError":
        return _ext().AerostatError
    raise AttributeError(f"module 'aerostat' has no attribute {name!r}")


def _system_path(system):
    """A shipped system's name, or a path to an .ssp/.ssd."""
    s = os.fspath(system)
    if os.sep not in s and "/" not in s and not s.endswith((".ssp", ".ssd")):
        return ssp(s)
    p = pathlib.Path(s)
    if not p.exists():
        raise FileNotFoundError(f"system {s}: no such file (packaged systems: {', '.join(ssps()) or 'none'})")
    return p


class _Progress:
    """A tqdm bar (tqdm.auto: a widget in notebooks) over simulated time or cases, if tqdm is
    installed; else nothing."""

    def __init__(self, enabled, unit):
        self.bar = None
        self.enabled = enabled
        self.unit = unit

    def __call__(self, done, total, *time):
        if self.bar is None:
            if not self.enabled:
                return
            try:
                from tqdm.auto import tqdm
            except ImportError:
                self.enabled = False
                return
            self.bar = tqdm(total=total, unit=self.unit, leave=False)
        if time:
            self.bar.set_postfix_str(f"t = {time[0]:.1f} s", refresh=False)
        self.bar.update(done - self.bar.n)  # redrawn at most every tqdm's mininterval

    def close(self):
        if self.bar is not None:
            self.bar.close()


def _pairs(mapping, what):
    if mapping is None:
        return []
    if not isinstance(mapping, dict):
        raise TypeError(f"{what} must be a dict, not {type(mapping).__name__}")
    return list(mapping.items())


def _set_text(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def run(
    system,
    stop=None,
    step=0.01,
    start=None,
    algorithm="gauss-seidel",
    set=None,
    component_steps=None,
    output_interval=None,
    fmu_dir=None,
    threads=1,
    force=False,
    progress=True,
):
    """Runs ``system`` (a packaged system's name, or a path to an ``.ssp``/``.ssd``) in this
    process, exactly as ``aerostat run`` does, and returns every output as a
    :class:`pandas.DataFrame`: index ``time`` (s), one ``Component.variable`` column per output,
    ``df.attrs["units"]`` the unit of each column. The values equal the CLI's CSV bit for bit.

    ``stop``/``start`` (s; default: the system's DefaultExperiment), ``step`` (s, base
    communication step), ``algorithm`` (``"gauss-seidel"`` or ``"jacobi"``), ``set``
    (``{"Component.variable": value}``), ``component_steps`` (``{"Component": seconds}``, multirate),
    ``output_interval`` (s between rows; default every step), ``fmu_dir`` (where an ``.ssd``'s FMUs are;
    default the packaged FMUs), ``threads`` (Jacobi), ``force`` (more than 10^8 steps),
    ``progress`` (True: a tqdm bar if tqdm is installed; or a function ``f(steps_done, total_steps, time)``
    called about 500 times a run).

    Raises ``aerostat.AerostatError`` with the master's message; Ctrl-C stops the run
    (KeyboardInterrupt)."""
    import numpy as np
    import pandas as pd

    ext = _ext()
    path = _system_path(system)
    sets = [f"{k}={_set_text(v)}" for k, v in _pairs(set, "set")]
    steps = [(str(k), float(v)) for k, v in _pairs(component_steps, "component_steps")]
    bar = progress if callable(progress) else _Progress(progress, "step")
    try:
        columns, units, rows, early_end, t0, t1, h, n = ext.run(
            str(path),
            stop=None if stop is None else float(stop),
            step=float(step),
            start=None if start is None else float(start),
            algorithm=str(algorithm),
            sets=sets,
            component_steps=steps,
            output_interval=None if output_interval is None else float(output_interval),
            fmu_dir=str(fmu_dir if fmu_dir is not None else data_dir() / "fmu"),
            threads=int(threads),
            force=bool(force),
            progress=bar,
        )
    finally:
        getattr(bar, "close", lambda: None)()
    m = np.frombuffer(rows, dtype="<f8").reshape(-1, 1 + len(columns))
    df = pd.DataFrame(m[:, 1:], index=pd.Index(m[:, 0], name="time"), columns=columns, copy=True)
    df.attrs["units"] = dict(zip(columns, units))
    df.attrs["system"] = str(path)
    df.attrs["run"] = {"start": t0, "end": t1, "step": h, "steps": n, "algorithm": algorithm}
    if early_end:
        df.attrs["early_end"] = early_end
        print(f"aerostat: {early_end}", file=sys.stderr)
    return df


def _study_dict(spec):
    """A study dict with its system's path resolved: a packaged system's name becomes its .ssp,
    a relative path is taken from the current folder."""
    spec = json.loads(json.dumps(spec))  # a deep copy of plain data (and a clear error for other data)
    system = spec.get("system")
    if isinstance(system, dict) and isinstance(system.get("path"), str):
        p = system["path"]
        if "/" not in p and os.sep not in p and not p.endswith((".ssp", ".ssd")):
            system["path"] = str(ssp(p))
        else:
            system["path"] = os.path.abspath(p)
    if isinstance(system, dict) and "fmu_dir" not in system:
        system["fmu_dir"] = str(data_dir() / "fmu")
    return spec


def read_results(out):
    """The results table of a study folder (``results.csv``) as a DataFrame, units of the factor
    and metric columns in ``df.attrs["units"]`` (from ``manifest.json``)."""
    import pandas as pd

    out = pathlib.Path(out)
    exact = {} if int(pd.__version__.split(".")[0]) >= 3 else {"float_precision": "round_trip"}  # pandas 3 parses exactly
    df = pd.read_csv(out / "results.csv", keep_default_na=False, na_values=["NaN"], **exact)
    df["error"] = df["error"].astype(str)
    manifest = out / "manifest.json"
    if manifest.is_file():
        m = json.loads(manifest.read_text())
        df.attrs["units"] = m.get("units", {})
        df.attrs["study"] = m.get("study")
        df.attrs["executor"] = m.get("executor")
    df.attrs["out"] = str(out)
    return df


def study(path_or_dict, jobs=1, dask=None, out=None, resume=False, force=False, progress=True):
    """Runs a study — a study file's path, or the same content as a dict — as ``aerostat study
    run`` does and returns its results table (``results.csv``) as a DataFrame.

    Each finished case is appended to ``OUT/cases.csv`` as it finishes (``out`` defaults to
    ``results/studies/<name>``); ``resume=True`` runs only the cases missing or failed there,
    ``force=True`` starts over. ``jobs`` threads run the cases in this process; with ``dask``
    (a scheduler address) the CLI's Dask driver runs them on that cluster (needs
    ``dask[distributed]`` here and on the workers). In a dict, ``system.path`` may name a
    packaged system (``"aerostat-midsummer"``).

    Failed cases are rows with ``status == "failed"`` and their error (a warning says how
    many). Ctrl-C stops starting new cases (KeyboardInterrupt once the running ones finish); the
    finished ones stay for ``resume``. ``progress``: True for a tqdm bar, or a function
    ``f(cases_done, cases_to_run)``."""
    is_dict = isinstance(path_or_dict, dict)
    if dask is not None:
        return _study_dask(path_or_dict, dask, out, resume, force)
    ext = _ext()
    bar = progress if callable(progress) else _Progress(progress, "case")
    try:
        out_dir, summary, failed = ext.study(
            None if is_dict else os.fspath(path_or_dict),
            json.dumps(_study_dict(path_or_dict)) if is_dict else None,
            os.getcwd(),
            None if out is None else os.fspath(out),
            int(jobs),
            bool(resume),
            bool(force),
            bar,
        )
    finally:
        getattr(bar, "close", lambda: None)()
    df = read_results(out_dir)
    df.attrs["summary"] = summary
    if failed:
        import warnings

        warnings.warn(f"aerostat.study: {failed} of {len(df)} cases failed (see the error column)", stacklevel=2)
    return df


def _study_dask(path_or_dict, address, out, resume, force):
    import tempfile
    import time

    ext = _ext()
    with tempfile.TemporaryDirectory(prefix="aerostat-study-") as tmp:
        if isinstance(path_or_dict, dict):
            name, text = ext.study_spec(None, json.dumps(_study_dict(path_or_dict)), os.getcwd())
            path = pathlib.Path(tmp) / "study.toml"
            path.write_text(text)
        else:
            path = pathlib.Path(path_or_dict)
            name, _ = ext.study_spec(str(path), None, os.getcwd())
        out = pathlib.Path(out) if out is not None else pathlib.Path("results", "studies", name)
        args = [binary(), "study", "run", str(path), "--dask", str(address), "--out", str(out), "--quiet"]
        if resume:
            args.append("--resume")
        if force:
            args.append("--force")
        env = dict(os.environ)
        env.setdefault("AEROSTAT_PYTHON", sys.executable)
        env.setdefault("AEROSTAT_PYTHONPATH", str(_HERE.parent))
        started = time.time()
        r = subprocess.run(args, env=env, stderr=subprocess.PIPE, text=True)
        table = out / "results.csv"
        if r.returncode != 0 and not (table.is_file() and table.stat().st_mtime >= started - 1):
            lines = [line for line in r.stderr.splitlines() if line.startswith("aerostat: error")]
            raise ext.AerostatError(lines[-1] if lines else r.stderr.strip() or f"aerostat exited with {r.returncode}")
    df = read_results(out)
    df.attrs["summary"] = r.stderr.strip()
    return df
