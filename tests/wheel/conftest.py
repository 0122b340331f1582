"""The wheel suite: runs in a fresh venv where only the built wheel (and pandas, matplotlib,
nbclient, ipykernel, fmpy, dask from PyPI) is installed — never the source tree's python/.
scripts/test-all.sh (via scripts/test-wheel.sh) creates the venv and runs it."""
import os
import pathlib
import shutil
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def pytest_configure(config):
    import aerostat

    where = pathlib.Path(aerostat.__file__).resolve()
    assert ROOT / "python" not in where.parents, f"aerostat imported from the source tree ({where}), not the wheel"


@pytest.fixture(scope="session")
def cli():
    """The installed `aerostat` console script (of this venv)."""
    exe = pathlib.Path(sys.executable).parent / "aerostat"
    assert exe.is_file(), f"{exe}: the wheel's console script is missing"
    return str(exe)


def run_cli(cli, *args, cwd=None):
    r = subprocess.run([cli, *map(str, args)], capture_output=True, text=True, cwd=cwd)
    assert r.returncode == 0, f"aerostat {' '.join(map(str, args))}: exit {r.returncode}\n{r.stderr}"
    return r
