"""The FMUs' other platforms. win64: the Windows `aerostat.exe` (cross-built with mingw-w64) runs
under Wine every packaged system with the win64 binaries and agrees with the Linux run, and each
win64 FMU alone reproduces its reference CSV. darwin64 cannot run here: each dylib's structure is
checked (a universal x86_64 + arm64 Mach-O, every FMI 2.0 co-simulation function exported, only
the system's libraries linked, its own install name @rpath/<Id>.dylib, the arm64 slice's ad-hoc code
signature matching its bytes). Results go into the interop matrix.

Wine 8 lacks bcryptprimitives.dll, whose ProcessPrng Rust's std imports: a test-only stand-in
(tests/wine/bcryptprimitives.c) is built into a scratch folder beside a copy of aerostat.exe.
"""
import glob
import hashlib
import os
import re
import shutil
import struct
import subprocess
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description

import interop as I
from conftest import FMU_DIR, ROOT, TARGET, all_fmus

WINE = shutil.which("wine")
MINGW = shutil.which("x86_64-w64-mingw32-gcc")
EXE = TARGET / "x86_64-pc-windows-gnu" / "release" / "aerostat.exe"
FMUS = [f.stem for f in all_fmus()]
SYSTEMS = I.packaged_systems()

# Windows against Linux, relative to each column's largest magnitude (see `scale`): the same Rust
# code, but the mingw-w64 C runtime's libm (sin, cos, atan2, exp, pow ...) may round differently in
# the last bit, and the closed loops carry such differences along. Measured (Wine 8.0, mingw-w64 10,
# 2026-12-24): at most 8.7e-8 (Thermal.valve_mass_flow in aerostat-gust, a flow that switches on
# from ~0), 7.5e-9 (Tether.position_y, 1e-13 m lateral drift), elsewhere <= 8e-11; 6 of 14 systems
# within 1e-15. The bound the systems must meet is interop.TOLERANCE["system-platform"] (1e-6), and
# ["fmu-platform"] for each FMU alone at its start values against the reference CSV written on Linux.

# The FMI 2.0 co-simulation functions every FMU must export (FMI 2.0.4, sections 2.1 and 4.2).
FMI2_CS_FUNCTIONS = """fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate fmi2Reset
fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal fmi2SetInteger fmi2SetBoolean
fmi2SetString fmi2GetFMUstate fmi2SetFMUstate fmi2FreeFMUstate fmi2SerializedFMUstateSize
fmi2SerializeFMUstate fmi2DeSerializeFMUstate fmi2GetDirectionalDerivative
fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives fmi2DoStep fmi2CancelStep fmi2GetStatus
fmi2GetRealStatus fmi2GetIntegerStatus fmi2GetBooleanStatus fmi2GetStringStatus""".split()
# Libraries a macOS FMU may link: the system's own (/usr/lib holds only Apple's, e.g. libSystem.B,
# libiconv.2, libcharset.1; /System/Library its frameworks).
DARWIN_SYSTEM_LIBS = re.compile(r"^/usr/lib/[^/]+\.dylib$|^/System/Library/")


def llvm(tool):
    found = shutil.which(tool) or next(iter(sorted(glob.glob(f"/usr/lib/llvm-*/bin/{tool}"), reverse=True)), None)
    if found is None:
        pytest.skip(f"{tool} not found (Debian: llvm, pulled in by libclang-dev)")
    return found


@pytest.fixture(scope="session")
def wine_bin(tmp_path_factory):
    """A scratch folder with aerostat.exe and the test-only bcryptprimitives.dll, and Wine's env."""
    if WINE is None:
        pytest.skip("no wine (Debian: apt-get install wine, as root; scripts/test-all.sh does)")
    if not EXE.exists():
        pytest.skip(f"{EXE} not built (cargo build --release --target x86_64-pc-windows-gnu -p aerostat-master)")
    if MINGW is None:
        pytest.skip("no x86_64-w64-mingw32-gcc to build the Wine shim")
    d = tmp_path_factory.mktemp("wine-bin")
    shutil.copy(EXE, d / "aerostat.exe")
    subprocess.run([MINGW, "-O2", "-shared", "-o", str(d / "bcryptprimitives.dll"),
                    str(ROOT / "tests" / "wine" / "bcryptprimitives.c"), "-ladvapi32"], check=True)
    env = dict(os.environ, WINEDEBUG="-all", WINEPREFIX=str(TARGET / "wine-prefix"))
    return d, env


def run_windows(wine_bin, args):
    d, env = wine_bin
    r = subprocess.run([WINE, str(d / "aerostat.exe"), *map(str, args)], capture_output=True, text=True,
                       env=env, cwd=ROOT, timeout=600)
    assert r.returncode == 0, f"aerostat.exe {' '.join(map(str, args))}: {r.stderr[-3000:]}"
    return r


def has_binary(fmu_path, platform):
    with zipfile.ZipFile(fmu_path) as z:
        return any(n.startswith(f"binaries/{platform}/") for n in z.namelist())


# Below this magnitude (SI units) a column is numerically zero: a unit vector's component of
# 1e-16 that differs in its last bit is no disagreement.
ZERO = 1e-9
# Thermal's valve at its start values (the noon operating point) is in equilibrium and passes no
# air: its `valve_mass_flow` is rounding noise around 0 (~1e-13 kg/s), whose last bits follow the
# platform's libm. That column is measured against at least the systems' SI floor
# (interop.SCALE_FLOOR, 1e-6 kg/s here); the valve passes ~1 kg/s when it acts.
VALVE_FLOW_FLOOR = I.SCALE_FLOOR


def scale(a, c):
    """What a column's difference is measured against: its largest magnitude, at least ZERO. Thermal's
    energy-ledger residual is rounding noise itself; it is measured against the energy the ledger
    balances (`absorbed_energy`), and its relative form against 1."""
    name = c.rsplit(".", 1)[-1]
    if name == "energy_residual_relative":
        return 1.0
    if name == "energy_residual":
        c = c[: -len(name)] + "absorbed_energy"
    x = np.asarray(a[c], dtype=float)
    floor = VALVE_FLOW_FLOOR if name == "valve_mass_flow" else ZERO
    return max(float(np.max(np.abs(x))) if len(x) else 0.0, floor)


def worst_relative(a, b, columns):
    out = (0.0, "")
    for c in columns:
        x, y = np.asarray(a[c], dtype=float), np.asarray(b[c], dtype=float)
        d = float(np.max(np.abs(x - y))) / scale(a, c) if len(x) else 0.0
        if d > out[0]:
            out = (d, c)
    return out


@pytest.mark.parametrize("system", SYSTEMS)
def test_win64_aerostat_exe_runs_the_system_as_linux(system, wine_bin, tmp_path, aerostat):
    ssp = I.ssp_path(system)
    with zipfile.ZipFile(ssp) as z:
        fmus = [n for n in z.namelist() if n.endswith(".fmu")]
        if not all(any(m.startswith("binaries/win64/") for m in zipfile.ZipFile(z.open(f)).namelist()) for f in fmus):
            pytest.skip(f"{system}.ssp has FMUs without win64 binaries (cargo xtask package skipped win64)")
    start, stop, h = I.WINDOWS[system]
    args = ["run", ssp, "--start", start, "--stop", stop, "--step", h]
    linux = tmp_path / "linux.csv"
    windows = tmp_path / "windows.csv"
    r = subprocess.run([str(aerostat), *map(str, args), "--output", str(linux)], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    run_windows(wine_bin, [*args, "--output", windows])
    a, b = I.read_csv(linux), I.read_csv(windows)
    assert list(a) == list(b), "different columns"
    assert len(a["time"]) == len(b["time"])
    d, col = worst_relative(a, b, [c for c in a if c != "time"])
    print(f"\n{system}: win64 vs linux64 worst {d:.3e} ({col})")
    I.check("system-platform", system, "win64 aerostat.exe (Wine)", d,
            f"{len(a) - 1} cols x {len(a['time'])} rows, " + ("bit for bit" if d == 0 else f"max rel {d:.1e} ({col})"))


@pytest.mark.parametrize("fmu", FMUS)
def test_win64_fmu_alone_reproduces_its_reference_csv(fmu, wine_bin, tmp_path):
    if not has_binary(FMU_DIR / f"{fmu}.fmu", "win64"):
        pytest.skip(f"{fmu}.fmu has no win64 binary")
    path = next(ROOT.glob(f"fmus/*/{fmu}_ref.csv"))
    ref = I.read_csv(path)
    de = read_model_description(str(FMU_DIR / f"{fmu}.fmu")).defaultExperiment
    start, stop, h = float(de.startTime), float(de.stopTime), float(de.stepSize)
    interval = ref["time"][1] - ref["time"][0]
    ssd = I.single_fmu_ssd(tmp_path / f"{fmu}.ssd", fmu)
    out = tmp_path / "out.csv"
    run_windows(wine_bin, ["run", ssd, "--fmu-dir", FMU_DIR, "--start", start, "--stop", stop, "--step", h,
                           "--output-interval", interval, "--output", out])
    got = {k.split(".", 1)[-1]: v for k, v in I.read_csv(out).items()}
    assert len(got["time"]) == len(ref["time"])
    d, col = worst_relative(ref, got, [c for c in ref if c != "time"])
    print(f"\n{fmu}: win64 vs {fmu}_ref.csv worst {d:.3e} ({col})")
    I.check("fmu-platform", fmu, "win64 aerostat.exe (Wine)", d,
            f"{len(ref) - 1} cols x {len(ref['time'])} rows, " + ("bit for bit" if d == 0 else f"max rel {d:.1e} ({col})"))


def macho_slices(data):
    """{cputype: bytes} of a universal Mach-O (mach-o/fat.h, big-endian header)."""
    magic, n = struct.unpack_from(">II", data, 0)
    assert magic == 0xCAFEBABE, f"not a universal Mach-O (magic {magic:#x})"
    out = {}
    for i in range(n):
        cputype, _, offset, size, _ = struct.unpack_from(">iiIII", data, 8 + 20 * i)
        out[cputype] = data[offset:offset + size]
    return out


def code_signature_problems(macho):
    """Why the ad-hoc code signature of a thin 64-bit Mach-O does not cover its bytes (empty when
    every page hash of its CodeDirectory matches); Apple silicon loads no arm64 library whose
    signature does not. None when it has no LC_CODE_SIGNATURE."""
    magic, _, _, _, ncmds = struct.unpack_from("<IiiII", macho, 0)
    assert magic == 0xFEEDFACF, f"not a 64-bit Mach-O (magic {magic:#x})"
    at, sig = 32, None
    for _ in range(ncmds):
        cmd, size = struct.unpack_from("<II", macho, at)
        if cmd == 0x1D:  # LC_CODE_SIGNATURE
            sig = struct.unpack_from("<II", macho, at + 8)
        at += size
    if sig is None:
        return None
    off, _ = sig
    smagic, _, count = struct.unpack_from(">III", macho, off)
    if smagic != 0xFADE0CC0:
        return [f"signature superblob magic {smagic:#x}"]
    problems = []
    for i in range(count):
        slot, boff = struct.unpack_from(">II", macho, off + 12 + 8 * i)
        if slot != 0:  # the CodeDirectory
            continue
        cd = off + boff
        cmagic, _, _, _, hash_off, _, _, n_code, code_limit, hash_size, hash_type, _, page_log2 = \
            struct.unpack_from(">IIIIIIIIIBBBB", macho, cd)
        if cmagic != 0xFADE0C02:
            return [f"code directory magic {cmagic:#x}"]
        algo = {1: "sha1", 2: "sha256"}.get(hash_type)
        if algo is None:
            return [f"code directory hash type {hash_type}"]
        page = 1 << page_log2
        for k in range(n_code):
            chunk = macho[k * page:min((k + 1) * page, code_limit)]
            want = macho[cd + hash_off + k * hash_size:cd + hash_off + (k + 1) * hash_size]
            if hashlib.new(algo, chunk).digest()[:hash_size] != want:
                problems.append(f"page {k} of {n_code} does not match its hash")
                break
    return problems


@pytest.mark.parametrize("fmu", FMUS)
def test_darwin64_dylib_is_universal_exports_fmi2_and_links_only_system_libraries(fmu, tmp_path):
    fmu_path = FMU_DIR / f"{fmu}.fmu"
    if not has_binary(fmu_path, "darwin64"):
        pytest.skip(f"{fmu}.fmu has no darwin64 binary (cargo xtask package skipped darwin64)")
    with zipfile.ZipFile(fmu_path) as z:
        names = z.namelist()
        assert f"binaries/darwin64/{fmu}.dylib" in names, names
        lib = tmp_path / f"{fmu}.dylib"
        lib.write_bytes(z.read(f"binaries/darwin64/{fmu}.dylib"))
    objdump, nm = llvm("llvm-objdump"), llvm("llvm-nm")
    headers = subprocess.run([objdump, "--macho", "--universal-headers", str(lib)], capture_output=True, text=True, check=True).stdout
    archs = set(re.findall(r"cputype CPU_TYPE_(\w+)", headers))
    assert archs == {"X86_64", "ARM64"}, headers
    problems = []
    for arch in ("x86_64", "arm64"):
        syms = subprocess.run([nm, "--extern-only", "--defined-only", f"--arch={arch}", str(lib)],
                              capture_output=True, text=True, check=True).stdout
        exported = {line.split()[-1].lstrip("_") for line in syms.splitlines() if line.strip()}
        missing = [f for f in FMI2_CS_FUNCTIONS if f not in exported]
        if missing:
            problems.append(f"{arch}: missing exports {missing}")
        used = subprocess.run([objdump, "--macho", "--dylibs-used", f"--arch={arch}", str(lib)],
                              capture_output=True, text=True, check=True).stdout
        own = subprocess.run([objdump, "--macho", "--dylib-id", f"--arch={arch}", str(lib)],
                             capture_output=True, text=True, check=True).stdout.splitlines()[1:]
        # The list starts with the library's own install name (LC_ID_DYLIB), which is no dependency;
        # it must not be the build machine's path (a host linking against it would record that).
        own = {line.strip() for line in own if line.strip()}
        if own != {f"@rpath/{fmu}.dylib"}:
            problems.append(f"{arch}: install name {sorted(own)}, expected @rpath/{fmu}.dylib")
        libs = [line.split(" (")[0].strip() for line in used.splitlines()[1:] if line.strip()]
        libs = [l for l in libs if l not in own]
        foreign = [l for l in libs if not DARWIN_SYSTEM_LIBS.match(l)]
        if foreign:
            problems.append(f"{arch}: links non-system libraries {foreign}")
    # CPU_TYPE_ARM64: the linker's ad-hoc signature must still cover the slice as shipped.
    arm64 = macho_slices(lib.read_bytes()).get(0x0100000C)
    signature = code_signature_problems(arm64) if arm64 is not None else ["no arm64 slice"]
    if signature is None or signature:
        problems.append(f"arm64: code signature {'missing' if signature is None else signature}")
    I.note("fmu", fmu, "darwin64 (structure)",
           f"FAILS: {'; '.join(problems)}" if problems
           else f"ok (x86_64+arm64, fmi2* exported, system libs only, @rpath/{fmu}.dylib, arm64 signature covers it)")
    assert not problems, problems
