"""Every figure a plot title cites ("cf. Fig 5.11", "Figs 4.37-4.38") exists in the thesis and shows
what the plot shows: the figure's caption in ../shared/seed/aerostat-thesis.txt names at least one
of the title's subjects (super-pressure, temperature, power, gust, ...)."""
import pathlib
import re

import pytest

from conftest import ROOT

THESIS = ROOT.parent / "shared" / "seed" / "aerostat-thesis.txt"

# Subject -> the word stems that name it in a title or a caption (lower case).
SUBJECTS = {
    "super-pressure": ["super-pressure", "superpressure"],
    "temperature": ["temperature"],
    "power": ["power"],
    "tracking": ["tracking", "pointing", "track"],
    "gust": ["gust"],
    "tether": ["tether"],
    "reaction wheel": ["wheel"],
    "fans": ["fan"],
    "step": ["step"],
    "azimuth": ["azimuth"],
    "elevation": ["elevation"],
    "saturation": ["saturat"],
    "diffuse": ["diffuse"],
    "limit condition": ["limit condition"],
    "pure torque": ["pure torque"],
    "sunrise": ["sunrise"],
}

FIG_REF = re.compile(r"Figs?\.?\s+(\d+\.\d+(?:\s*(?:-|–|,|and)\s*\d+\.\d+)*)")


def subjects(text):
    t = text.lower()
    return {s for s, stems in SUBJECTS.items() if any(st in t for st in stems)}


def figure_numbers(ref):
    """'4.37-4.38' -> [4.37, 4.38] as strings; '5.9, 5.10' -> both; ranges are expanded."""
    out = []
    for part in re.split(r"\s*(?:,|and)\s*", ref):
        ends = re.split(r"\s*[-–]\s*", part)
        if len(ends) == 2:
            (c0, n0), (c1, n1) = (map(int, e.split(".")) for e in ends)
            assert c0 == c1, ref
            out += [f"{c0}.{n}" for n in range(n0, n1 + 1)]
        else:
            out.append(ends[0])
    return out


def captions():
    """Figure number -> caption text (the caption may run over two lines of the extracted text)."""
    lines = THESIS.read_text(encoding="utf-8").splitlines()
    caps = {}
    for i, line in enumerate(lines):
        m = re.match(r"\s*Figure (\d+\.\d+): (.*)", line)
        if m and m.group(1) not in caps:
            text = m.group(2)
            if i + 2 < len(lines) and not lines[i + 1].strip() and text.endswith("-"):
                text = text[:-1] + lines[i + 2].strip()
            caps[m.group(1)] = text
    return caps


def titles():
    """(script, title) for every literal --title of the scripts that cites a figure."""
    out = []
    for script in sorted((ROOT / "scripts").glob("*.sh")):
        for t in re.findall(r'--title\s+"([^"$]*)"', script.read_text()):
            if FIG_REF.search(t):
                out.append((script.name, t))
    return out


def test_every_cited_figure_shows_what_the_title_says():
    if not THESIS.exists():
        pytest.skip(f"{THESIS} not found (the thesis text lives in shared/ beside the checkout)")
    caps = captions()
    assert len(caps) >= 90, "the thesis' figure captions were not found"
    found = titles()
    assert len(found) >= 20, found
    wrong = []
    for script, title in found:
        want = subjects(title)
        assert want, f"{script}: no subject recognised in the title {title!r}"
        for ref in FIG_REF.findall(title):
            for n in figure_numbers(ref):
                if n not in caps:
                    wrong.append(f"{script}: {title!r} cites Fig {n}, which the thesis does not have")
                elif not want & subjects(caps[n]):
                    wrong.append(f"{script}: {title!r} cites Fig {n}, whose caption is {caps[n]!r}")
    assert not wrong, "\n".join(wrong)


def test_the_checker_catches_a_wrong_reference():
    if not THESIS.exists():
        pytest.skip(f"{THESIS} not found")
    caps = captions()
    # Fig 5.10 is the solar array temperatures, Fig 5.11 the super-pressure (thesis 5.6).
    assert "super-pressure" in subjects(caps["5.11"])
    assert not subjects("Midsummer: gas super-pressure") & subjects(caps["5.10"])
    assert figure_numbers("4.37-4.39") == ["4.37", "4.38", "4.39"]
    assert figure_numbers("5.9, 5.11") == ["5.9", "5.11"]
