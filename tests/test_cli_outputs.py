"""Where the command line writes: never over a file it reads, whole or not at all,
standard output for ``-``, and every refusal before anything is computed.

Independent source: the operating system (the bytes of every file before and after a run,
the directory listing, the exit status and the streams of a fresh ``python -m aeroservo``
process).  A refusal "before computing" shows as an empty standard output: every
subcommand prints its header line before it computes.
"""

import json
import os
import shutil
import subprocess
import sys

import pytest

from aeroservo.files import example_path

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REF = example_path("reference_heave")
DP = example_path("reference_dp_08")


def cli(*args, cwd, timeout=120):
    """``python -m aeroservo ARGS`` in ``cwd``: the finished process."""
    env = dict(os.environ, PYTHONPATH=ROOT + os.pathsep + os.environ.get("PYTHONPATH", ""))
    return subprocess.run(
        [sys.executable, "-W", "error", "-m", "aeroservo", *map(str, args)],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def refused(proc, *words):
    """Exit 2, one line on stderr containing ``words``, nothing computed (no stdout)."""
    assert proc.returncode == 2, (proc.returncode, proc.stderr)
    assert proc.stderr.count("\n") == 1 and proc.stderr.startswith("aeroservo"), proc.stderr
    assert "Traceback" not in proc.stderr
    assert proc.stdout == "", proc.stdout
    for w in words:
        assert w in proc.stderr, proc.stderr


def snapshot(folder):
    """``{relative path: bytes}`` of every file under ``folder`` (symlinks as their target)."""
    out = {}
    for dirpath, _, files in os.walk(folder):
        for f in files:
            p = os.path.join(dirpath, f)
            rel = os.path.relpath(p, folder)
            if os.path.islink(p):
                out[rel] = os.readlink(p)
            elif os.path.isfile(p):  # (a pipe: its name only, reading it would block)
                out[rel] = open(p, "rb").read()
            else:
                out[rel] = None
    return out


@pytest.fixture
def cases(tmp_path):
    """``tmp_path/cases/base.toml`` (the heave PD example) and ``dp.toml`` (Δp at -0.8)."""
    d = tmp_path / "cases"
    d.mkdir()
    shutil.copy(REF, d / "base.toml")
    shutil.copy(DP, d / "dp.toml")
    return d


# ----------------------------------------------------------------- the input file is safe
#: (the option tried, the subcommand's other arguments); every one has --json and --csv.
COMMANDS = {
    "stability": ("--json", []),
    "sweep": ("--csv", ["--param", "controller.A_dp", "--values", "0.1:0.13:2"]),
    "locus": ("--json", ["--speed", "60"]),
    "march": ("--csv", ["--speed", "60"]),
    "sensor": ("--json", []),
    "tune": ("--csv", ["--rule", "P"]),
}


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_an_output_on_the_input_file_is_refused(command, cases):
    option, after = COMMANDS[command]
    proc = cli(command, "dp.toml", *after, option, "dp.toml", cwd=cases)
    refused(proc, "input file", option)
    assert (cases / "dp.toml").read_bytes() == open(DP, "rb").read()
    assert sorted(os.listdir(cases)) == ["base.toml", "dp.toml"]


@pytest.mark.parametrize(
    "spelling",
    ["./dp.toml", "../cases/../cases/dp.toml", "{abs}", "link.toml", "hard.toml", "fig.png"],
)
def test_every_spelling_of_the_input_is_the_input(spelling, cases):
    """Relative, through ``..``, absolute, a symbolic link, a hard link (and ``--plot`` on
    a link named like a figure): the same file, refused."""
    os.symlink("dp.toml", cases / "link.toml")
    os.link(cases / "dp.toml", cases / "hard.toml")
    os.symlink("dp.toml", cases / "fig.png")
    before = snapshot(cases)
    path = spelling.format(abs=cases / "dp.toml")
    option = "--plot" if spelling == "fig.png" else "--json"
    proc = cli("stability", "dp.toml", option, path, cwd=cases)
    refused(proc, "input file")
    assert snapshot(cases) == before


def test_two_outputs_on_one_file_through_a_link_are_refused(cases):
    os.symlink("r.json", cases / "other.csv")
    proc = cli("stability", "dp.toml", "--json", "r.json", "--csv", "other.csv", cwd=cases)
    refused(proc, "different files")


# ----------------------------------------------------------------- unwritable targets
@pytest.mark.parametrize(
    "target, words",
    [
        ("/proc/x.json", "cannot create a file in '/proc'"),
        ("missing/r.json", "does not exist"),
        ("base.toml/r.json", "does not exist"),
        ("sub/", "is a directory"),
        ("pipe", "not a regular file"),
    ],
)
def test_an_unwritable_target_is_refused_before_computing_naming_it(target, words, cases):
    (cases / "sub").mkdir()
    os.mkfifo(cases / "pipe")  # a device's stand-in (a run as root replaces /dev/null)
    before = snapshot(cases)
    proc = cli("stability", "base.toml", "--json", target, cwd=cases)
    refused(proc, words, repr(target))
    assert ".aeroservo-" not in proc.stderr  # not a temporary file's name
    assert snapshot(cases) == before


@pytest.mark.parametrize("target", ["sub/", "pipe", "sub", "-"])
def test_a_figure_needs_a_file(target, cases):
    (cases / "sub").mkdir()
    os.mkfifo(cases / "pipe")
    proc = cli("stability", "base.toml", "--plot", target, cwd=cases)
    refused(proc, "--plot")
    assert sorted(os.listdir(cases / "sub")) == []
    assert sorted(os.listdir(cases)) == ["base.toml", "dp.toml", "pipe", "sub"]


@pytest.mark.parametrize("option", ["--plot", "--json", "--csv"])
def test_dev_null_is_refused_not_replaced(option):
    """The check itself, in process (a subprocess test run as root by a version without it
    would replace the device ``/dev/null`` by a regular file)."""
    from aeroservo.cli._common import check_outputs

    args = type("Args", (), {"plot": None, "json": None, "csv": None})()
    setattr(args, option[2:], "/dev/null")
    with pytest.raises(ValueError, match="not a regular file"):
        check_outputs(args)


# ----------------------------------------------------------------- shell conventions
def test_json_and_csv_to_standard_output(cases):
    """``--json -``: the JSON alone on stdout (the table on stderr), no file named ``-``."""
    proc = cli("stability", "base.toml", "-n", "20", "--json", "-", cwd=cases)
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)
    assert data["command"] == "stability" and "flutter [m/s]" in proc.stderr
    proc = cli("sensor", "dp.toml", "--csv", "-", cwd=cases)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines()[0] == "eps,ahead_of_hinge"
    assert sorted(os.listdir(cases)) == ["base.toml", "dp.toml"]
    refused(cli("sensor", "dp.toml", "--csv", "-", "--json", "-", cwd=cases), "only one")


def test_negative_values_are_values(cases):
    """``--values -0.5:0:3`` (most chordwise sweeps start behind the mid-chord)."""
    proc = cli(
        "sweep", "dp.toml", "--param", "controller.eps_p", "--values", "-0.8:-0.7:2",
        "--json", "-", cwd=cases,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    assert [p["value"] for p in json.loads(proc.stdout)["points"]] == [-0.8, -0.7]
    # a negative value of an option that must be positive: that option's own message
    refused(cli("stability", "base.toml", "--U-min", "-5", cwd=cases), "--U-min", "> 0")


@pytest.mark.parametrize(
    "argv, words",
    [
        (["stability", "base.toml", "-n", "10000000"], "3 to 100,000"),
        (["sweep", "base.toml", "--param", "t_half", "--values", "0:1:10000000"], "at most"),
    ],
)
def test_sizes_beyond_memory_are_refused_with_the_bound(argv, words, cases):
    refused(cli(*argv, cwd=cases), words)


def test_outputs_are_written_together_and_named_by_the_user(cases):
    """All three files appear, under the user's names, and nothing else."""
    proc = cli(
        "stability", "base.toml", "-n", "20", "--json", "r.json", "--csv", "r.csv",
        "--plot", "fig", cwd=cases,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    assert sorted(os.listdir(cases)) == ["base.toml", "dp.toml", "fig.png", "r.csv", "r.json"]


def test_a_failure_while_writing_names_the_users_file(tmp_path):
    """A refusal after the checks (a full disk) names the user's file, not the temporary
    one, and leaves nothing behind."""
    from aeroservo.cli._common import Outputs

    def full_disk(tmp):
        raise OSError(28, "No space left on device", tmp)

    out = Outputs()
    out.add_text(str(tmp_path / "a.json"), "{}")
    out.add(str(tmp_path / "b.csv"), full_disk)
    with pytest.raises(OSError) as exc:
        out.commit()
    assert str(tmp_path / "b.csv") in str(exc.value) and ".aeroservo-" not in str(exc.value)
    assert os.listdir(tmp_path) == []
