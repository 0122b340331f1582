"""Bridge between ``aerostat study run --dask ADDRESS`` (the Rust driver, which generates the
cases and writes the results) and a Dask scheduler: reads cases as JSON lines on stdin, submits
each to the cluster, and writes each outcome as a JSON line on stdout as soon as it is done.

With ``--ship SYSTEM`` (the driver passes it when the system is an ``.ssp``) the study file's
text and the ``.ssp``'s bytes go to every worker once, as a worker plugin
(``aerostat.worker.ShippedStudy``), and the workers run the cases from their own copies: only the
``aerostat`` binary and this Python package must be found on the workers.

Once the cluster is ready (and the study shipped) the bridge writes one line
``{"ready": true, ...}`` before any outcome. Before that, it checks what would otherwise make
every case fail: that this Python has ``dask.distributed``, that the scheduler answers, and (a
probe run once on every worker) that the workers can import the ``aerostat`` package and run
the ``aerostat`` binary; a failed check is one line ``{"fatal": "what failed, what to do"}``
and exit status 2.

A worker that dies takes its running tasks with it; the scheduler gives them to another worker
(Dask's own retry of lost tasks), so the study still completes with every case. A task that
fails anyway is reported as a failed case with Dask's message, never as a lost one.
"""

import argparse
import hashlib
import json
import os
import queue
import sys
import threading
import uuid


def fatal(message):
    """Tells the driver what failed (one JSON line it reports as the error) and exits."""
    sys.stdout.write(json.dumps({"fatal": message}) + "\n")
    sys.stdout.flush()
    sys.exit(2)


def probe_workers(client, aerostat_binary):
    """Runs a check on every worker: import aerostat.worker, find the aerostat binary. The probe
    is a local function so that it is sent by value (a worker that cannot import this package
    can still run it and say why)."""

    def probe(binary):
        import os as _os
        import sys as _sys

        try:
            import aerostat.worker  # noqa: F401
        except Exception as e:  # noqa: BLE001 - reported to the driver
            return {"python": _sys.executable, "import": f"{type(e).__name__}: {e}"}
        return {"python": _sys.executable, "import": None, "binary": _os.access(binary, _os.X_OK)}

    answers = client.run(probe, aerostat_binary)
    for worker, a in sorted(answers.items()):
        if a["import"]:
            fatal(
                f"the Dask worker {worker} ({a['python']}) cannot import the `aerostat` Python package "
                f"({a['import']}): install it on every worker (pip install the aerostat wheel, or put the "
                f"project's python/ folder on the workers' PYTHONPATH) and start the workers again"
            )
        if not a["binary"]:
            fatal(
                f"the Dask worker {worker} cannot run the aerostat binary {aerostat_binary} (missing or not "
                f"executable there): install it at the same path on every worker"
            )
    return len(answers)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m aerostat.study_bridge")
    ap.add_argument("--scheduler", required=True, help="Dask scheduler address, e.g. tcp://127.0.0.1:8786")
    ap.add_argument("--study", required=True, help="study file (the same path on every worker, unless shipped)")
    ap.add_argument("--aerostat", required=True, help="aerostat binary (same path on every worker)")
    ap.add_argument("--ship", metavar="SYSTEM", help="send the study file and this .ssp to the workers")
    a = ap.parse_args(argv)
    try:
        from distributed import Client
    except ImportError as e:
        fatal(
            f"no `dask.distributed` in the Python {sys.executable} ({type(e).__name__}: {e}): install it there "
            f"(pip install 'dask[distributed]') or set AEROSTAT_PYTHON to a Python that has it"
        )
    try:
        from aerostat.worker import ShippedStudy, run_case
    except ImportError as e:
        fatal(f"the driver's Python {sys.executable} cannot import aerostat.worker ({type(e).__name__}: {e})")
    # how long to wait for the scheduler (seconds; a scheduler just started may need a while)
    try:
        wait = float(os.environ.get("AEROSTAT_DASK_CONNECT_TIMEOUT", "30"))
    except ValueError:
        fatal(f"AEROSTAT_DASK_CONNECT_TIMEOUT = {os.environ['AEROSTAT_DASK_CONNECT_TIMEOUT']!r} is not a number of seconds")
    if not wait > 0:
        fatal(f"AEROSTAT_DASK_CONNECT_TIMEOUT = {wait:g} s: must be positive")
    try:
        client = Client(a.scheduler, timeout=f"{wait:g}s")
    except Exception as e:  # noqa: BLE001 - OSError, TimeoutError, bad address...
        fatal(f"could not reach the Dask scheduler {a.scheduler} within {wait:g} s ({type(e).__name__}: {e})")
    workers = probe_workers(client, a.aerostat)
    if workers == 0:
        print("dask bridge: no workers yet; the cases wait for workers to join", file=sys.stderr)
    shipped = None
    ready = {"ready": True, "workers": workers}
    if a.ship:
        with open(a.study, encoding="utf-8") as f:
            text = f.read()
        with open(a.ship, "rb") as f:
            data = f.read()
        shipped = hashlib.sha256(text.encode() + b"\0" + data).hexdigest()[:16]
        client.register_plugin(ShippedStudy(shipped, text, os.path.basename(a.ship), data))
        ready.update(shipped=os.path.basename(a.ship), bytes=len(data))
    sys.stdout.write(json.dumps(ready) + "\n")
    sys.stdout.flush()
    done = queue.Queue()
    state = {"submitted": 0, "eof": False}
    futures = {}
    lock = threading.Lock()
    run = uuid.uuid4().hex[:8]

    def on_done(fut):
        done.put(fut)

    def reader():
        for line in sys.stdin:
            line = line.strip()
            if not line:
                continue
            case_id = json.loads(line)["id"]
            study = os.path.basename(a.study) if shipped else a.study
            fut = client.submit(
                run_case, a.aerostat, study, line, shipped, key=f"aerostat-case-{run}-{case_id}", pure=False, retries=2
            )
            with lock:
                futures[fut.key] = (case_id, fut)
                state["submitted"] += 1
            fut.add_done_callback(on_done)
        with lock:
            state["eof"] = True
        done.put(None)

    threading.Thread(target=reader, daemon=True).start()
    finished = 0
    out = sys.stdout
    while True:
        with lock:
            if state["eof"] and finished == state["submitted"]:
                break
        fut = done.get()
        if fut is None:
            continue
        with lock:
            case_id, _ = futures.pop(fut.key)
        try:
            line = fut.result()
        except Exception as e:  # noqa: BLE001 - every failure becomes a failed case
            line = json.dumps({"id": case_id, "metrics": [], "error": f"dask: {type(e).__name__}: {e}", "wall_s": 0.0})
        out.write(line + "\n")
        out.flush()
        finished += 1
    client.close()


if __name__ == "__main__":
    main()
