"""Every number a notebook's text quotes is a number its cells print.

Independent source: the notebooks' own executed outputs (``notebooks/execute.py`` writes
them; the suite re-runs every notebook with nbmake, so they are the outputs of the current
code).  A decimal number in a markdown cell must appear, to the digits it is quoted with,
among the numbers printed by the notebook's code cells or written in their source (the
inputs the tutorial sets).  The few numbers quoted from elsewhere are listed below with
their source.
"""

import json
import pathlib
import re

import pytest

NOTEBOOKS = sorted((pathlib.Path(__file__).parent.parent / "notebooks").glob("*.ipynb"))

#: A decimal number (optionally signed, with exponent), not part of a word or a version.
NUMBER = re.compile(r"(?<![\w.§])[-−]?\d+\.\d+(?:[eE][-+]?\d+)?(?![\w.]*\d)")

#: Numbers quoted from outside the notebook's outputs, with where they come from.
QUOTED = {
    "00_your_own_section.ipynb": {
        "-0.029": "the reference section's Δp sensor point (paper Table 1)",
    },
    "01_validation.ipynb": {
        "0.76": "fitted convergence order, printed in the figure's legend",
    },
    "02_study2_controllers.ipynb": {
        "0.3": "Mach 0.3, the usual limit of incompressible aerodynamics",
    },
    "04_root_locus_and_tuning.ipynb": {
        "0.66": "IEC 61400-1: vertical turbulence length scale 0.66 Λ₁",
        "27.7": "IEC 61400-1: 0.66 × Λ₁ = 0.66 × 42 m",
        "4.5": "accuracy of the third-order von Kármán filter (docs/theory.md)",
        "0.962": "variance of the third-order von Kármán filter (docs/theory.md)",
    },
    "05_streamwise_dof.ipynb": {
        "-0.055": "thin-airfoil camber moment (π/2) α_0 at α_0 = -2°, closed form",
    },
}


def _numbers(text):
    """Decimal numbers of ``text`` outside headings, section and equation references."""
    out = []
    for line in text.splitlines():
        if line.lstrip().startswith("#"):
            continue  # section numbers of headings
        for m in NUMBER.finditer(line):
            before = line[max(0, m.start() - 6) : m.start()]
            if re.search(r"(§|Fig\.?\s*|eq\.?\s*|\([TP]\.)$", before):
                continue
            out.append(m.group(0).replace("−", "-"))
    return out


def _printed(nb):
    """Numbers printed by the code cells (text outputs) and written in their source."""
    text = []
    for c in nb["cells"]:
        if c["cell_type"] != "code":
            continue
        text.append("".join(c["source"]))
        for o in c.get("outputs", []):
            text.append("".join(o.get("text", "")))
            data = o.get("data", {})
            for k in ("text/plain", "text/markdown", "text/html"):
                text.append("".join(data.get(k, "")))
    pool = re.findall(r"[-−]?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?", "\n".join(text))
    out = [float(t.replace("−", "-")) for t in pool]
    # a mantissa as the text writes it (ζ ≈ -2.1·10⁻⁴ for -2.1e-04)
    out += [float(t.replace("−", "-").lower().split("e")[0]) for t in pool if "e" in t.lower()]
    return out


def _shown(quoted, pool):
    """Whether a printed number rounds to ``quoted`` at its digits (either sign)."""
    mant = quoted.lower().split("e")[0]
    digits = len(mant.split(".")[1])
    x = float(quoted)
    if "e" in quoted.lower():  # 1.1e4: compare at its relative precision
        return any(abs(abs(y) - abs(x)) <= 0.5 * 10**-digits * abs(x) for y in pool)
    return any(round(abs(y), digits) == round(abs(x), digits) for y in pool)


def test_the_check_catches_a_number_nowhere_printed():
    nb = {
        "cells": [
            {"cell_type": "markdown", "source": ["The limit is 158.9 m/s; at 3.14 rad."]},
            {"cell_type": "code", "source": ["x = 3.14159"], "outputs": [{"text": "158.947"}]},
        ]
    }
    pool = _printed(nb)
    assert _shown("158.9", pool) and _shown("3.14", pool)
    assert not _shown("142.2", pool)
    assert _numbers("## 4.2 Heading\nsee §5.5 and (T.47), Fig. 1.5, 0.37") == ["0.37"]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_every_quoted_number_is_printed(path):
    nb = json.loads(path.read_text(encoding="utf-8"))
    pool = _printed(nb)
    allowed = QUOTED.get(path.name, {})
    missing = []
    for i, c in enumerate(nb["cells"]):
        if c["cell_type"] != "markdown":
            continue
        for q in _numbers("".join(c["source"])):
            if q not in allowed and not _shown(q, pool):
                missing.append((i, q))
    assert not missing, f"{path.name}: quoted in markdown but never printed: {missing}"
