"""Shared fixtures: where the packaged FMUs, SSPs and the aerostat binary are."""
import os
import pathlib
import subprocess
import sysconfig

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
TARGET = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
FMU_DIR = pathlib.Path(os.environ.get("FMU_DIR", TARGET / "fmu"))
SSP_DIR = TARGET / "ssp"
AEROSTAT = TARGET / "release" / "aerostat"


def all_fmus():
    return sorted(FMU_DIR.glob("*.fmu"))


@pytest.fixture(scope="session")
def aerostat():
    assert AEROSTAT.exists(), f"{AEROSTAT} missing: run `cargo build --release -p aerostat-master`"
    return AEROSTAT


def libpython():
    """pythonfmu's binaries expect libpython's symbols in the process; a non-Python master
    preloads it."""
    return os.path.join(sysconfig.get_config_var("LIBDIR"), sysconfig.get_config_var("LDLIBRARY"))


def run_aerostat(args, env_extra=None):
    env = dict(os.environ)
    env.update(env_extra or {})
    return subprocess.run([str(AEROSTAT), *map(str, args)], capture_output=True, text=True, env=env, cwd=ROOT)


def pytest_terminal_summary(terminalreporter):
    """Prints the interop matrix (tests/python/interop.py) and writes results/interop-matrix.md."""
    import sys

    system_fmu = sys.modules.get("test_system_fmu")
    if system_fmu is not None and system_fmu.MATRIX:
        text = system_fmu.matrix_markdown()
        out = ROOT / "results" / "system-fmu-matrix.md"
        out.parent.mkdir(exist_ok=True)
        out.write_text(text + "\n")
        terminalreporter.write_sep("=", "system FMU x tool")
        terminalreporter.write_line(text)
        terminalreporter.write_line(f"(written to {out})")
    interop = sys.modules.get("interop")
    if interop is None or not any(interop.MATRIX.values()):
        return
    text = interop.matrix_markdown()
    out = ROOT / "results" / "interop-matrix.md"
    out.parent.mkdir(exist_ok=True)
    out.write_text(text + "\n")
    terminalreporter.write_sep("=", "interop matrix")
    terminalreporter.write_line(text)
    terminalreporter.write_line(f"(written to {out})")
