"""``python -m aerostat.study run STUDY.toml [--scheduler ADDRESS | --workers N] [aerostat options]``

Runs a study on Dask: on the cluster at ``--scheduler``, or else on a LocalCluster of
``--workers`` single-threaded worker processes started here. The Rust driver
(``aerostat study run --dask``) generates the cases and writes the results table, so the
table is the same as the embedded executor's; any further options (``--out``, ``--resume``…)
are passed to it.
"""

import argparse
import os
import shutil
import subprocess
import sys


def find_aerostat():
    exe = os.environ.get("AEROSTAT")
    if exe:
        return exe
    here = os.path.dirname(os.path.abspath(__file__))
    for d in (os.path.join(here, "..", "..", "target", "release"), os.path.join(here, "..", "..", "target", "debug")):
        p = os.path.join(d, "aerostat")
        if os.path.exists(p):
            return os.path.abspath(p)
    packaged = os.path.join(here, "data", "bin", "aerostat")  # the wheel's copy
    if os.path.isfile(packaged):
        return packaged
    return shutil.which("aerostat") or "aerostat"


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m aerostat.study")
    sub = ap.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run a study file on Dask")
    r.add_argument("study")
    r.add_argument("--scheduler", help="Dask scheduler address (default: a LocalCluster started here)")
    r.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="LocalCluster worker processes")
    r.add_argument("--aerostat", default=None, help="aerostat binary (default: $AEROSTAT, target/release, the wheel's, PATH)")
    a, rest = ap.parse_known_args(argv)
    exe = a.aerostat or find_aerostat()
    cluster = None
    address = a.scheduler
    if address is None:
        from distributed import LocalCluster

        cluster = LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None)
        address = cluster.scheduler_address
    env = dict(os.environ)
    env["AEROSTAT_PYTHON"] = env.get("AEROSTAT_PYTHON", sys.executable)
    env["AEROSTAT_PYTHONPATH"] = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    try:
        return subprocess.call([exe, "study", "run", a.study, "--dask", address, *rest], env=env)
    finally:
        if cluster is not None:
            cluster.close()


if __name__ == "__main__":
    sys.exit(main())
