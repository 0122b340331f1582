"""Runs on a Dask worker: each worker thread keeps one ``aerostat study serve STUDY`` process
(FMUs loaded by it stay loaded between cases) and passes it one case per task as a JSON line."""

import json
import subprocess
import threading

_local = threading.local()


def _serve(aerostat, study):
    procs = getattr(_local, "procs", None)
    if procs is None:
        procs = _local.procs = {}
    p = procs.get((aerostat, study))
    if p is None or p.poll() is not None:
        p = subprocess.Popen(
            [aerostat, "study", "serve", study],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
            bufsize=1,
        )
        procs[(aerostat, study)] = p
    return p


def run_case(aerostat, study, line):
    """Runs the case ``line`` (a JSON object with id, values, seed); returns the outcome line."""
    p = _serve(aerostat, study)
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
        _local.procs.pop((aerostat, study), None)
        case_id = json.loads(line)["id"]
        return json.dumps(
            {"id": case_id, "metrics": [], "error": f"aerostat study serve exited with status {rc} {err}".strip(), "wall_s": 0.0}
        )
    return out.strip()
