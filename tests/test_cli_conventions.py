"""One convention on the command line: flap modes counted from 1, the file's units in
every output, ``tune`` saying whose gains it multiplies, and tables that stay tables.

Independent sources: the library called directly (the sensor point of a flap mode, the
model's own state names), the stability command's JSON for the same file (the sweep's CSV
must say the same in the same units), Hodges & Pierce's published flutter point (2.1704 at
ω/ω_α = 0.6443, docs/theory.md §9.3), the eigenvalues of the descriptor pencil (the time
series must grow at their rate), and python-control's gain margin (printed beside K_u).
"""

import csv
import io
import json
import math
import os
import re
import subprocess
import sys

import pytest

from aeroservo.files import example_path, load_case

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REF = example_path("reference_heave")
DP = example_path("reference_dp_08")
TWO = example_path("two_flap_modes")
HP = example_path("hodges_pierce")


def cli(*args, cwd=ROOT, timeout=300):
    env = dict(os.environ, PYTHONPATH=ROOT + os.pathsep + os.environ.get("PYTHONPATH", ""))
    return subprocess.run(
        [sys.executable, "-m", "aeroservo", *map(str, args)],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def ok(proc):
    assert proc.returncode == 0, proc.stderr
    return proc


# ----------------------------------------------------------------- one numbering
def test_flap_modes_are_counted_from_1_as_the_tables_name_them():
    """``--mode 1`` is the mode the tables call ``flap1``: the first ``[[flap]]`` table."""
    from aeroservo.model.sensors import constant_pressure_point

    model = load_case(TWO).model
    assert {"beta1", "beta2"} <= set(model.state_names)  # the model's own names, from 1
    assert "beta0" not in model.state_names
    out = json.loads(ok(cli("sensor", TWO, "--mode", "1", "--json", "-")).stdout)
    assert out["mode"] == 1 and out["eps"] == constant_pressure_point(model.flap.modes[0]).eps
    bad = cli("sensor", TWO, "--mode", "0")
    assert bad.returncode == 2 and "counted from 1" in bad.stderr
    assert bad.stderr.count("\n") == 1


def test_a_swept_flap_mode_is_counted_from_1():
    """``flap[2].f_fl_Hz`` is the second ``[[flap]]`` table's 80 Hz: at 80 Hz its limit is
    the stability command's; ``flap[0]`` is refused saying how modes are counted."""
    sweep = json.loads(
        ok(cli("sweep", TWO, "--param", "flap[2].f_fl_Hz", "--values", "80", "--json", "-")).stdout
    )
    stab = json.loads(ok(cli("stability", TWO, "--json", "-")).stdout)
    (res,) = stab["results"].values()
    (point,) = sweep["points"]
    hi = [iv["hi_m_s"] for iv in point["stable_intervals"]]
    assert hi == pytest.approx([iv["hi_m_s"] for iv in res["stable_intervals"]], rel=1e-8)
    assert sweep["model_parameter"] == "flap.modes[2].omega_fl"
    bad = cli("sweep", TWO, "--param", "flap[0].f_fl_Hz", "--values", "80")
    assert bad.returncode == 2 and "counted from 1" in bad.stderr


# ----------------------------------------------------------------- the file's units
def test_the_sweep_csv_is_in_the_files_units_without_comment_lines():
    """Parameter as named (``flap.f_fl_Hz`` in Hz), speeds ``U_m_s``, ``frequency_Hz``: the
    same numbers as the stability command's JSON of the same file (its f_fl_Hz = 50)."""
    text = ok(cli("sweep", REF, "--param", "flap.f_fl_Hz", "--values", "50", "--csv", "-")).stdout
    assert not any(line.startswith("#") for line in text.splitlines())
    rows = list(csv.DictReader(io.StringIO(text)))
    assert {"flap.f_fl_Hz", "U_m_s", "frequency_Hz", "record"} <= set(rows[0])
    assert {float(r["flap.f_fl_Hz"]) for r in rows} == {50.0}
    stab = json.loads(ok(cli("stability", REF, "--json", "-")).stdout)
    (res,) = stab["results"].values()
    flutter = [r for r in rows if r["record"] == "crossing" and r["kind"] == "flutter"]
    ref = [c for c in res["crossings"] if c["kind"] == "flutter"]
    got = [float(r[k]) for r in flutter for k in ("U_m_s", "frequency_Hz")]
    assert got == pytest.approx([c[k] for c in ref for k in ("U_m_s", "frequency_Hz")], rel=1e-6)


# ----------------------------------------------------------------- tune on a user's file
def test_tune_on_a_file_names_the_files_gains_and_explains_the_margin():
    out = ok(cli("tune", DP, "--rule", "P")).stdout
    assert "Table 1" not in out and "Tab.1" not in out
    assert "file's" in out
    head = next(line for line in out.splitlines() if line.startswith("rule"))
    columns = re.split(r"\s{2,}", head.strip())
    assert "A_dp tuned" in columns and "A_dp (file's)" in columns, columns
    k_u = float(re.search(r"K_u = ([-\d.e+]+)", out).group(1))
    margin = float(re.search(r"gain margin ([-\d.e+]+)", out).group(1))
    if not math.isclose(k_u, margin, rel_tol=1e-6):
        assert "differs from K_u" in out  # the two numbers are not left unexplained


# ----------------------------------------------------------------- small things
def test_march_duration_follows_the_eigenvalues():
    """At 100 m/s the heave PD section diverges (σ = 18 1/s): the run stops before that
    mode grows 1e4-fold, and the fit still finds the flutter mode's eigenvalue."""
    from aeroservo.analysis.stability import eigenvalues

    proc = ok(cli("march", REF, "--speed", "100", "--csv", "-"))
    rows = list(csv.DictReader(io.StringIO(proc.stdout)))
    alpha = [abs(float(r["alpha"])) for r in rows]
    assert max(alpha) < 1e-3 * 1e4 * 2  # from α(0) = 1e-3 rad: at most ~1e4-fold
    lam = eigenvalues(load_case(REF).model, 100.0)[0]
    assert "duration" in proc.stderr and f"{lam.real.max():.4g}" in proc.stderr
    sigma = float(re.search(r"time series \(pencil\)\s+([-\d.e+]+)", proc.stderr).group(1))
    osc = lam[lam.imag > 1e-9 * abs(lam)]
    assert sigma == pytest.approx(osc.real.max(), rel=1e-3)


def test_printed_precision_follows_the_value(tmp_path):
    """Hodges & Pierce over 0.05-30: 2.1704 and 0.6443/2π = 0.1025 Hz, not 2.17 and 0.10."""
    out = ok(cli("stability", HP, "--U-max", "30")).stdout
    row = next(line for line in out.splitlines() if line.startswith("Hodges & Pierce "))
    assert " 2.1704 " in row and f" {0.6443 / (2 * math.pi):.4f} " in row, row


def test_a_name_with_a_newline_stays_on_its_line(tmp_path):
    text = (
        open(HP, encoding="utf-8")
        .read()
        .replace('name = "Hodges & Pierce"', 'name = "Hodges\\nPierce"')
    )
    (tmp_path / "hp.toml").write_text(text, encoding="utf-8")
    out = ok(cli("stability", "hp.toml", cwd=tmp_path)).stdout
    lines = out.splitlines()
    assert not any(line.startswith("Pierce") for line in lines), out
    assert any(line.startswith("Hodges\\nPierce ") for line in lines), out


def test_messages_show_numbers_not_numpy_reprs(monkeypatch, capsys):
    import numpy as np

    from aeroservo import cli as cli_module
    from aeroservo.cli import stability

    def run(args):
        raise ValueError(f"eps_p={np.float64(0.3)!r} is outside, n={np.int64(3)!r}")

    monkeypatch.setattr(stability, "run", run)
    assert cli_module.main(["stability"]) == 2
    assert capsys.readouterr().err == "aeroservo: error: eps_p=0.3 is outside, n=3\n"


def test_top_level_help_names_every_subcommand():
    """Every line of ``aeroservo -h`` that lists subcommands lists all of them."""
    from aeroservo.cli import SUBCOMMANDS

    text = ok(cli("--help")).stdout
    lines = " ".join(text.split()).split(". ")
    lists = [ln for ln in lines if sum(name in ln for name in SUBCOMMANDS) >= 3]
    assert lists and all(all(name in ln for name in SUBCOMMANDS) for ln in lists), lists


def test_the_light_rule_names_are_the_tuning_rules():
    """``tune --rule`` is checked against a light copy (no python-control loaded)."""
    from aeroservo.analysis.tuning import ZN_RULES
    from aeroservo.cli._common import TUNING_RULES

    assert TUNING_RULES == tuple(ZN_RULES)
