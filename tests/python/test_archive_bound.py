"""An .ssp or .fmu whose entries declare more than the unpack bound (1 GiB by default,
$AEROSTAT_MAX_UNPACKED_BYTES) is refused before anything is written: a 3 GiB run of zeros (3 MB
compressed) inside an .ssp once filled 3 GiB of the temporary folder before any check."""
import shutil
import zipfile

from conftest import SSP_DIR, run_aerostat

GIB = 1 << 30


def with_zeros(src, dst, name, size):
    """A copy of the archive `src` with one more entry of `size` zero bytes (ZIP64, deflated)."""
    shutil.copy(src, dst)
    chunk = bytes(16 << 20)
    with zipfile.ZipFile(dst, "a", compression=zipfile.ZIP_DEFLATED, compresslevel=1) as z:
        info = zipfile.ZipInfo(name)
        info.compress_type = zipfile.ZIP_DEFLATED
        with z.open(info, "w", force_zip64=True) as f:
            for _ in range(size // len(chunk)):
                f.write(chunk)


def test_a_zip_bomb_ssp_is_refused_naming_the_file_and_sizes(tmp_path, aerostat):
    bomb = tmp_path / "bomb.ssp"
    with_zeros(SSP_DIR / "elevation-step.ssp", bomb, "resources/zeros.bin", 3 * GIB)
    assert bomb.stat().st_size < 20 << 20
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    r = run_aerostat(["run", bomb, "--stop", "1", "--output", tmp_path / "out.csv"], {"TMPDIR": str(tmp)})
    assert r.returncode != 0
    assert "bomb.ssp" in r.stderr and "more than 1073741824 bytes" in r.stderr, r.stderr
    assert "resources/zeros.bin" in r.stderr and "AEROSTAT_MAX_UNPACKED_BYTES" in r.stderr, r.stderr
    assert not any(tmp.iterdir()), "the temporary folder was not removed"


def test_an_fmu_over_the_bound_is_refused(tmp_path, aerostat):
    from conftest import FMU_DIR
    fmu = tmp_path / "ElevationDrive.fmu"
    with_zeros(FMU_DIR / "ElevationDrive.fmu", fmu, "resources/zeros.bin", 64 << 20)
    ssp = tmp_path / "sys.ssp"
    # The elevation-step system with this FMU in place of the packaged one.
    with zipfile.ZipFile(SSP_DIR / "elevation-step.ssp") as src, zipfile.ZipFile(ssp, "w") as dst:
        for item in src.infolist():
            data = fmu.read_bytes() if item.filename.endswith("ElevationDrive.fmu") else src.read(item)
            dst.writestr(item, data)
    r = run_aerostat(["run", ssp, "--stop", "1", "--output", tmp_path / "out.csv"],
                     {"AEROSTAT_MAX_UNPACKED_BYTES": str(32 << 20)})
    assert r.returncode != 0
    assert "ElevationDrive.fmu" in r.stderr and "more than 33554432 bytes" in r.stderr, r.stderr
