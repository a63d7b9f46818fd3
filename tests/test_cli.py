"""The command line: every subcommand, on the reference section and on section files.

Independent sources: the library called directly (the command line must report what the
Python API computes), the shipped example files, and the operating system (what is left on
disk after a refused, failed or interrupted run).
"""

import csv
import json
import os
import signal
import subprocess
import sys
import time

import pytest

from aeroservo.cli import main
from aeroservo.files import example_path, load_case


def test_stability_table_all_configurations(capsys, tmp_path):
    png = tmp_path / "stab.png"
    assert main(["stability", "-n", "120", "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    for label in (
        "rigid airfoil",
        "undeflected flap",
        "heave PD",
        "AoA at ε=-2",
        "AoA at ε=0.5",
        "Δp at ε=-0.029",
        "Δp at ε=-0.8",
    ):
        assert label in out
    assert "det E changes sign" in out  # the zero-lag Δp singular-mass event is reported
    assert png.stat().st_size > 10_000


def test_stability_single_configuration_with_lag(capsys):
    assert main(["stability", "--config", "dp_029", "--t-half", "0.005", "--U-max", "200"]) == 0
    out = capsys.readouterr().out
    assert "t½ = 0.005 s" in out and "det E" not in out


@pytest.mark.parametrize(
    "argv",
    [
        ["stability", "--t-half", "-0.1"],
        ["stability", "--U-min", "0"],
        ["stability", "--config", "nonsense"],
        ["locus"],
        ["sweep", "f.toml", "--param", "t_half"],
        ["no-such-command"],
    ],
)
def test_bad_arguments_exit_with_usage_error(argv, capsys):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "error" in err and err.count("\n") == 1  # one line


def test_empty_speed_range_is_a_clear_error(capsys):
    assert main(["stability", "--U-min", "100", "--U-max", "50"]) == 2
    assert "empty" in capsys.readouterr().err


# ---------------------------------------------------------------- section files
REF = example_path("reference_heave")


def test_init_writes_a_template_that_runs(tmp_path, capsys):
    path = tmp_path / "my.toml"
    assert main(["init", str(path)]) == 0
    assert load_case(path).model.controller.eps_p == -0.8
    assert main(["init", str(path)]) == 2  # refuses to overwrite
    assert "--force" in capsys.readouterr().err
    assert main(["init", str(path), "--force", "--example", "hodges_pierce"]) == 0
    assert load_case(path).model.label == "Hodges & Pierce"
    assert main(["stability", str(path), "-n", "60"]) == 0
    assert "Hodges & Pierce" in capsys.readouterr().out


def test_stability_of_a_file_writes_json_csv_and_figure(tmp_path, capsys):
    from aeroservo.analysis.stability import stability

    js, cs, fig = tmp_path / "r.json", tmp_path / "r.csv", tmp_path / "fig"
    argv = ["stability", REF, "-n", "120", "--json", str(js), "--csv", str(cs)]
    assert main(argv + ["--plot", str(fig)]) == 0
    out = capsys.readouterr().out
    assert f"wrote {fig}.png" in out  # no suffix: .png appended and reported
    assert (tmp_path / "fig.png").stat().st_size > 10_000
    case = load_case(REF)
    ref = stability(case.model, case.U_range, 120)
    data = json.loads(js.read_text())
    (res,) = data["results"].values()
    assert [c["U_m_s"] for c in res["crossings"]] == [c.U for c in ref.crossings]
    assert res["flutter_speed_m_s"] == ref.flutter_speed
    rows = list(csv.DictReader(cs.open()))
    cross = [r for r in rows if r["record"] == "crossing"]
    assert [float(r["U_m_s"]) for r in cross] == [c.U for c in ref.crossings]
    assert {r["record"] for r in rows} >= {"crossing", "stable_interval", "static_limit"}
    assert sorted(os.listdir(tmp_path)) == ["fig.png", "r.csv", "r.json"]  # no temporaries


@pytest.mark.parametrize(
    "extra, words",
    [
        (["--plot", ""], "--plot needs a file name"),
        (["--json", "no/such/dir/r.json"], "does not exist"),
        (["--plot", "fig.xyz"], "unknown figure format"),
        (["--json", "same.txt", "--csv", "same.txt"], "different files"),
        (["--config", "heave"], "not with FILE"),
    ],
)
def test_output_paths_are_checked_before_computing(extra, words, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["stability", REF] + extra) == 2
    err = capsys.readouterr().err
    assert words in err and err.count("\n") == 1
    assert os.listdir(tmp_path) == []


@pytest.mark.skipif(os.name != "posix" or os.geteuid() == 0, reason="root may write anywhere")
def test_unwritable_directory_is_refused(tmp_path, capsys):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        assert main(["stability", REF, "--json", str(ro / "r.json")]) == 2
        assert "not writable" in capsys.readouterr().err
    finally:
        ro.chmod(0o700)


def test_locus_march_sweep_tune_sensor_on_files(tmp_path, capsys):
    from aeroservo.analysis.loci import root_locus
    from aeroservo.model.sensors import constant_pressure_point

    dp = example_path("reference_dp_08")
    js = tmp_path / "l.json"
    assert main(["locus", dp, "--speed", "60", "--json", str(js)]) == 0
    ref = root_locus(load_case(dp).model, 60.0)
    assert json.loads(js.read_text())["critical_gain"] == ref.critical_gain
    assert main(["march", REF, "--speed", "80", "--csv", str(tmp_path / "m.csv")]) == 0
    assert "GROWS" in capsys.readouterr().out  # above the heave PD's flutter speed
    sw = tmp_path / "s.csv"
    assert (
        main(
            ["sweep", dp, "--param", "controller.A_dp", "--values", "0.1:0.13:2", "--csv", str(sw)]
        )
        == 0
    )
    assert sw.read_text().startswith("controller.A_dp,configuration")
    assert main(["tune", dp, "--rule", "P", "--json", str(tmp_path / "t.json")]) == 0
    assert main(["sensor", dp, "--json", str(tmp_path / "p.json")]) == 0
    eps = json.loads((tmp_path / "p.json").read_text())["eps"]
    assert eps == constant_pressure_point(load_case(dp).model.flap).eps
    capsys.readouterr()
    assert main(["sweep", dp, "--param", "flap.nonsense", "--values", "1:2:2"]) == 2
    assert "nonsense" in capsys.readouterr().err
    assert main(["sweep", dp, "--param", "t_half", "--values", "1:2"]) == 2
    assert main(["locus", example_path("reference_flap"), "--speed", "60"]) == 2


def test_commands_on_a_file_with_two_flap_modes(tmp_path, capsys):
    from aeroservo.model.sensors import constant_pressure_point

    two = example_path("two_flap_modes")
    model = load_case(two).model
    # the sensor point of the chosen mode (plumbing: the library's answer for that mode)
    assert main(["sensor", two, "--mode", "2", "--json", str(tmp_path / "p.json")]) == 0
    got = json.loads((tmp_path / "p.json").read_text())
    assert got["mode"] == 2 and got["eps"] == constant_pressure_point(model.flap.modes[1]).eps
    capsys.readouterr()
    assert main(["sensor", two]) == 2  # which mode?
    assert "--mode 1..2" in capsys.readouterr().err
    assert main(["sensor", two, "--mode", "3"]) == 2
    # one mode's frequency swept, by the file key of the second [[flap]] table: the middle
    # value is the file's own 80 Hz, so its limit is the stability command's
    sw = tmp_path / "s.json"
    argv = ["sweep", two, "--param", "flap[2].f_fl_Hz", "--values", "60:100:3", "--json", str(sw)]
    assert main(argv) == 0
    data = json.loads(sw.read_text())
    from aeroservo import stability

    ref = stability(model, tuple(data["U_range_m_s"])).upper_limit
    assert data["points"][1]["value"] == 80.0
    hi = max(iv["hi_m_s"] for iv in data["points"][1]["stable_intervals"])
    assert hi == pytest.approx(ref, rel=1e-8)
    assert main(["locus", two, "--speed", "60"]) == 2  # a root locus is of one loop
    assert "2 loops ['dp', 'aoa']" in capsys.readouterr().err


def test_study_refuses_a_directory_with_results(tmp_path, capsys):
    (tmp_path / "flap_stiffness.png").write_bytes(b"old")
    assert main(["study", "1", "--out", str(tmp_path)]) == 2
    assert "--force" in capsys.readouterr().err
    assert (tmp_path / "flap_stiffness.png").read_bytes() == b"old"
    new = tmp_path / "a" / "b"  # created, parents included
    argv = ["study", "1", "--out", str(new), "--n-values", "3", "--n-jobs", "1", "--quiet"]
    assert main(argv) == 0
    assert sorted(os.listdir(new)) == ["flap_stiffness.csv", "flap_stiffness.png"]
    assert main(argv) == 2
    assert main(argv + ["--force"]) == 0
    assert sorted(os.listdir(new)) == ["flap_stiffness.csv", "flap_stiffness.png"]


@pytest.mark.parametrize("delay", [0.0, 0.1, 0.2, 0.3])  # in the imports and in the sweep
def test_ctrl_c_ends_with_130_and_leaves_no_file(tmp_path, delay):
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    out = tmp_path / "r.json"
    env = dict(os.environ, PYTHONPATH=root)
    proc = subprocess.Popen(
        [sys.executable, "-m", "aeroservo", "stability", REF, "-n", "100000", "--json", str(out)],
        cwd=root,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        proc.stdout.readline()  # the header: the computation has started
        time.sleep(delay)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130
    assert err.strip() == "aeroservo: interrupted"
    assert os.listdir(tmp_path) == []


def test_sweep_over_a_file_key_in_its_units(tmp_path, capsys):
    from aeroservo.analysis.stability import stability

    js = tmp_path / "s.json"
    assert main(["sweep", REF, "--param", "flap.f_fl_Hz", "--values", "50", "--json", str(js)]) == 0
    assert "model field flap.omega_fl" in capsys.readouterr().out
    (point,) = json.loads(js.read_text())["points"]
    assert point["value"] == 50.0
    onset = next(
        c["U_m_s"] for c in point["crossings"] if c["kind"] == "flutter" and c["direction"] > 0
    )
    case = load_case(REF)  # the file's own flap frequency is 50 Hz
    assert onset == pytest.approx(
        stability(case.model, case.U_range, case.n).flutter_speed, abs=2e-4
    )


def test_warnings_are_one_line_each():
    """A warning on the command line is one 'aeroservo: warning: ...' line, no source."""
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    proc = subprocess.run(
        [sys.executable, "-m", "aeroservo", "stability", REF, "--U-max", "1000000"],
        cwd=root,
        env=dict(os.environ, PYTHONPATH=root),
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0
    lines = proc.stderr.splitlines()
    assert lines, "the extrapolated reduced frequency at 1e6 m/s is warned about"
    assert all(ln.startswith("aeroservo: warning: ") for ln in lines), lines
    assert any("reduced frequency out of range" in ln for ln in lines)


def test_outputs_have_the_permissions_of_an_ordinary_file(tmp_path, capsys):
    """Written through a temporary file and a rename, every output still gets the mode
    that ``open(path, "w")`` gives under the same umask (not tempfile's private 0600)."""
    from aeroservo._io import atomic_write

    reference = tmp_path / "reference.txt"
    with open(reference, "w") as fh:
        fh.write("x")
    mode = os.stat(reference).st_mode & 0o777
    out = tmp_path / "r.json"
    assert main(["stability", REF, "-n", "20", "--json", str(out)]) == 0
    capsys.readouterr()
    atomic_write(tmp_path / "t.txt", "text")
    for path in (out, tmp_path / "t.txt"):
        assert os.stat(path).st_mode & 0o777 == mode, oct(os.stat(path).st_mode)
