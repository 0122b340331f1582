"""Runs on a Dask worker: each worker thread keeps one ``aerostat study serve STUDY`` process
(FMUs loaded by it stay loaded between cases) and passes it one case per task as a JSON line.

A study whose system is an ``.ssp`` is shipped to the workers (:class:`ShippedStudy`, a Dask
worker plugin holding the study file's text and the ``.ssp``'s bytes): each worker writes them
into a folder of its own once, when it joins, and its ``serve`` processes read them from there,
so the workers need not see the driver's files."""

import json
import os
import shutil
import subprocess
import tempfile
import threading

from distributed.diagnostics.plugin import WorkerPlugin

_local = threading.local()
# study key -> (study file, system file) written on this worker by ShippedStudy.setup
_shipped = {}


class ShippedStudy(WorkerPlugin):
    """The study file and its ``.ssp``, sent once to every worker (and to workers that join
    later) and unpacked into a folder of the worker's own."""

    def __init__(self, key, study_text, system_name, system_bytes):
        self.key = key
        self.name = f"aerostat-study-{key}"
        self.study_text = study_text
        self.system_name = os.path.basename(system_name)
        self.system_bytes = system_bytes
        self.folder = None

    def setup(self, worker):
        base = getattr(worker, "local_directory", None) or tempfile.gettempdir()
        self.folder = tempfile.mkdtemp(prefix=f"aerostat-study-{self.key}-", dir=base)
        study = os.path.join(self.folder, "study.toml")
        system = os.path.join(self.folder, self.system_name)
        with open(study, "w", encoding="utf-8") as f:
            f.write(self.study_text)
        with open(system, "wb") as f:
            f.write(self.system_bytes)
        _shipped[self.key] = (study, system)

    def teardown(self, worker):
        _shipped.pop(self.key, None)
        if self.folder:
            shutil.rmtree(self.folder, ignore_errors=True)


def _serve(aerostat, study, system=None):
    procs = getattr(_local, "procs", None)
    if procs is None:
        procs = _local.procs = {}
    key = (aerostat, study, system)
    p = procs.get(key)
    if p is None or p.poll() is not None:
        cmd = [aerostat, "study", "serve", study]
        if system is not None:
            cmd += ["--system", system]
        p = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, bufsize=1)
        procs[key] = p
    return p, key


def _failed(line, message):
    return json.dumps({"id": json.loads(line)["id"], "metrics": [], "error": message, "wall_s": 0.0})


def run_case(aerostat, study, line, shipped=None):
    """Runs the case ``line`` (a JSON object with id, values, seed); returns the outcome line.
    ``study`` is the study file's path on the worker, or, with ``shipped`` (the key of a
    :class:`ShippedStudy`), only its name: the worker's own copy is used."""
    system = None
    if shipped is not None:
        if shipped not in _shipped:
            return _failed(line, f"the study `{study}` was not shipped to this worker (no plugin aerostat-study-{shipped})")
        study, system = _shipped[shipped]
    p, key = _serve(aerostat, study, system)
    try:
        p.stdin.write(line.strip() + "\n")
        p.stdin.flush()
        out = p.stdout.readline()
    except (BrokenPipeError, OSError) as e:
        out = ""
        err = str(e)
    else:
        err = ""
    if not out:
        rc = p.wait()
        _local.procs.pop(key, None)
        return _failed(line, f"aerostat study serve exited with status {rc} {err}".strip())
    return out.strip()
