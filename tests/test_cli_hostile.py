"""Hostile input on the command line: every malformed argument or file is refused before
anything is computed, in one line with exit status 2, without a traceback or a numpy
warning, and no file the run reads (or an output already on disk) is changed.

Independent source: the operating system (a fresh ``python -m aeroservo`` process run with
every warning an error, its exit status and streams, the bytes of every file in its
folder before and after).
"""

import os
import shutil
import subprocess
import sys

import pytest

from aeroservo.files import example_path

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

#: Section files of the folder each run starts in: the shipped examples and malformed ones.
GOOD = {"base.toml": "reference_heave", "dp.toml": "reference_dp_08", "two.toml": "two_flap_modes"}
BAD = {
    "empty.toml": b"",
    "garbage.toml": bytes(range(256)),
    "nan.toml": None,  # the heave example with f_alpha_Hz = nan (written below)
    "text.toml": None,  # ... with b_m = "half"
    "negative.toml": None,  # ... with m_kg_m = -40
}

HOSTILE = [
    # speeds, grids and times
    ["stability", "base.toml", "--U-min", "nan"],
    ["stability", "base.toml", "--U-max", "inf"],
    ["stability", "base.toml", "--U-min", "100", "--U-max", "50"],
    ["stability", "base.toml", "-n", "2"],
    ["stability", "base.toml", "-n", "3.5"],
    ["stability", "base.toml", "-n", "-1"],
    ["stability", "base.toml", "--t-half", "-0.1"],
    ["stability", "--config", "nonsense"],
    # sweep values and parameters
    ["sweep", "dp.toml", "--param", "controller.A_dp", "--values", "1:2"],
    ["sweep", "dp.toml", "--param", "controller.A_dp", "--values", "1:2:0"],
    ["sweep", "dp.toml", "--param", "controller.A_dp", "--values", "nan"],
    ["sweep", "dp.toml", "--param", "controller.A_dp", "--values", "1,,2"],
    ["sweep", "dp.toml", "--param", "controller.A_dp", "--values", "-1e308:1e308:3"],
    ["sweep", "dp.toml", "--param", "controller.eps_p", "--values", "-0.5,3"],
    ["sweep", "dp.toml", "--param", "flap.f_fl_Hz", "--values", "-5"],
    ["sweep", "dp.toml", "--param", "no.such_key", "--values", "1"],
    ["sweep", "dp.toml", "--param", "", "--values", "1"],
    ["sweep", "two.toml", "--param", "flap[0].f_fl_Hz", "--values", "80"],
    ["sweep", "dp.toml", "--param", "controller.A_dp", "--values", "1", "--n-jobs", "0"],
    # modes, speeds and gains
    ["sensor", "two.toml"],
    ["sensor", "two.toml", "--mode", "0"],
    ["sensor", "two.toml", "--mode", "-1"],
    ["locus", "dp.toml", "--speed", "0"],
    ["march", "base.toml", "--speed", "nan"],
    ["march", "base.toml", "--speed", "60", "--duration", "-1"],
    ["tune", "dp.toml", "--k-max", "-1"],
    ["tune", "dp.toml", "--rule", "nonsense"],
    ["study", "1", "--n-values", "10000000"],
    # outputs (old.json must survive)
    ["stability", "base.toml", "--json", "old.json", "--csv", "./old.json"],
    ["stability", "base.toml", "--json", "old.json", "-n", "1"],
    # files
    ["stability", "missing.toml"],
    ["stability", "empty.toml"],
    ["stability", "garbage.toml"],
    ["stability", "nan.toml"],
    ["stability", "text.toml"],
    ["stability", "negative.toml"],
    ["stability", "."],
    ["init", "base.toml"],
    ["no-such-command"],
]


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    d = tmp_path_factory.mktemp("hostile")
    for name, example in GOOD.items():
        shutil.copy(example_path(example), d / name)
    heave = open(example_path("reference_heave"), encoding="utf-8").read()
    edits = {
        "nan.toml": ("f_alpha_Hz = 10.0", "f_alpha_Hz = nan"),
        "text.toml": ("b_m = 0.5", 'b_m = "half"'),
        "negative.toml": ("m_kg_m = 40.0", "m_kg_m = -40.0"),
    }
    for name, content in BAD.items():
        if content is None:
            old, new = edits[name]
            assert old in heave
            content = heave.replace(old, new, 1).encode()
        (d / name).write_bytes(content)
    (d / "old.json").write_text('{"kept": true}\n')
    return d


def _snapshot(folder):
    return {f: (folder / f).read_bytes() for f in sorted(os.listdir(folder))}


@pytest.mark.parametrize("argv", HOSTILE, ids=[" ".join(a) for a in HOSTILE])
def test_hostile_input_is_refused_in_one_line(argv, folder):
    before = _snapshot(folder)
    env = dict(os.environ, PYTHONPATH=ROOT + os.pathsep + os.environ.get("PYTHONPATH", ""))
    proc = subprocess.run(
        [sys.executable, "-W", "error", "-m", "aeroservo", *argv],
        cwd=folder,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    err = proc.stderr
    assert proc.returncode == 2, (proc.returncode, err)
    assert err.count("\n") == 1 and err.startswith("aeroservo"), err
    assert "Traceback" not in err and "Warning" not in err, err
    assert "np.float" not in err and "array(" not in err, err
    assert proc.stdout == "", proc.stdout  # refused before computing (no header printed)
    assert _snapshot(folder) == before
