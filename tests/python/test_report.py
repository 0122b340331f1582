"""`aerostat study report`: the page opened in headless Chromium (Debian's `chromium`, driven by
Playwright without a browser download of its own). It must show without any console error, carry
a figure per metric, and sort the cases when a header is clicked."""
import csv
import shutil

import pytest

from conftest import ROOT, run_aerostat, FMU_DIR

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
# As the machine's probe starts it: no sandbox as root, no background connections (the network is closed).
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


@pytest.fixture(scope="module")
def report(tmp_path_factory, aerostat):
    out = tmp_path_factory.mktemp("report")
    study = ROOT / "master/tests/study-files/short-sweep.toml"
    r = run_aerostat(["study", "run", study, "--out", out, "--quiet"], {"AEROSTAT_FMU_DIR": str(FMU_DIR)})
    assert r.returncode == 0, r.stderr
    r = run_aerostat(["study", "report", out])
    assert r.returncode == 0, r.stderr
    with open(out / "results.csv") as f:
        rows = list(csv.DictReader(f))
    return out / "report.html", rows


def test_report_opens_in_chromium_without_console_errors_and_sorts(report):
    if CHROMIUM is None:
        pytest.skip("no chromium (Debian: apt-get install chromium, as root; scripts/test-all.sh does)")
    playwright = pytest.importorskip("playwright.sync_api")
    path, rows = report
    errors = []
    with playwright.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        try:
            page = browser.new_page(viewport={"width": 1400, "height": 1000})
            page.on("console", lambda m: errors.append(f"console {m.type}: {m.text}") if m.type == "error" else None)
            page.on("pageerror", lambda e: errors.append(f"page error: {e}"))
            page.on("requestfailed", lambda r: errors.append(f"request failed: {r.url}"))
            requests = []
            page.on("request", lambda r: requests.append(r.url))
            page.goto(path.as_uri())
            page.wait_for_load_state("load")
            shot = ROOT / "results" / "study-report.png"
            shot.parent.mkdir(exist_ok=True)
            page.screenshot(path=str(shot), full_page=True)
            assert shot.stat().st_size > 10_000

            # One figure per metric, drawn as inline SVG.
            assert page.locator("figure svg").count() == 4
            # The page loads nothing but itself.
            assert requests == [path.as_uri()], requests

            header = page.locator("#cases thead th", has_text="peak_power_w")
            col = [t.strip() for t in page.locator("#cases thead th").all_inner_texts()].index("peak_power_w (W)")

            def column():
                return [float(c) for c in page.locator(f"#cases tbody tr td:nth-child({col + 1})").all_inner_texts()]

            want = sorted(float(r["peak_power_w"]) for r in rows)
            header.click()
            assert column() == want
            header.click()
            assert column() == want[::-1]
        finally:
            browser.close()
    assert errors == [], errors
