"""Benchmark: start-up of the README's main job, ``aeroservo stability``, as a whole process.

Every time is the best of ``REPEAT`` fresh interpreters (wall clock, measured around
``subprocess.run``).  Prints

* the whole-process wall time of ``python -m aeroservo stability`` (the seven-configuration
  table of the reference section) and of the baselines ``python -c pass``, ``python -c
  "import numpy"``, ``python -c "import aeroservo"`` (lazy: loads almost nothing) and
  ``python -c "import aeroservo.analysis.stability"`` (the numerics the job needs);
* inside one fresh process, after those imports: the first run of the job (seven
  sweeps + table, ``main(['stability'])`` with stdout captured) and a warm second run;
* the ratios of the job to each baseline and the share of the job that is interpreter
  and numpy start-up;
* what the job loads (``-X importtime``): scipy, python-control, matplotlib (pyplot), for
  the table and for ``--plot`` (which should add matplotlib with the Agg backend only).

Bytecode: an installed package has its ``.pyc`` files; a checkout run with
``PYTHONDONTWRITEBYTECODE=1`` compiles every module on every start.  The timings are made
with the bytecode cache written (one warm-up run without that variable), and the job is
also timed with the variable set on a copy of the package without its cache (the
dependencies keep theirs), for comparison.

Run: ``python benchmarks/bench_startup.py``
"""

import os
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ENV = dict(os.environ, PYTHONPATH=ROOT + os.pathsep + os.environ.get("PYTHONPATH", ""))
ENV.pop("PYTHONDONTWRITEBYTECODE", None)
REPEAT = 7
JOB = ["-m", "aeroservo", "stability"]

INSIDE = """
import contextlib, io, time
import aeroservo.analysis.stability, aeroservo.paper.reference, aeroservo.cli.stability
from aeroservo.cli import main
times = []
for _ in range(2):
    t = time.perf_counter()
    with contextlib.redirect_stdout(io.StringIO()):
        main(["stability"])
    times.append(time.perf_counter() - t)
print(*times)
"""


def wall(args, env=ENV, repeat=REPEAT, cwd=ROOT):
    """Best wall time [s] of a fresh ``python args``."""
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        subprocess.run([sys.executable, *args], env=env, cwd=cwd, capture_output=True, check=True)
        best = min(best, time.perf_counter() - t)
    return best


def inside(repeat=REPEAT):
    """Best first and second in-process run of the job [s] (imports done before)."""
    first = second = float("inf")
    for _ in range(repeat):
        out = subprocess.run(
            [sys.executable, "-c", INSIDE], env=ENV, cwd=ROOT, capture_output=True, text=True
        )
        a, b = map(float, out.stdout.split())
        first, second = min(first, a), min(second, b)
    return first, second


def loaded(args):
    """Modules of ``python -X importtime args`` (top-level names and full names)."""
    err = subprocess.run(
        [sys.executable, "-X", "importtime", *args],
        env=ENV,
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    ).stderr.splitlines()
    return {p.split("|")[2].strip() for p in err if p.count("|") == 2}


def has(mods, prefix):
    return any(m == prefix or m.startswith(prefix + ".") for m in mods)


def main():
    wall(JOB, repeat=1)  # writes the bytecode cache
    wall(["-c", "import aeroservo.analysis.stability"], repeat=1)
    t = {
        "python -c pass": wall(["-c", "pass"]),
        "python -c 'import numpy'": wall(["-c", "import numpy"]),
        "python -c 'import aeroservo'": wall(["-c", "import aeroservo"]),
        "python -c 'import aeroservo.analysis.stability'": wall(
            ["-c", "import aeroservo.analysis.stability"]
        ),
        "python -m aeroservo stability": wall(JOB),
    }
    with tempfile.TemporaryDirectory() as d:  # a copy of the package without its cache
        shutil.copytree(
            os.path.join(ROOT, "aeroservo"),
            os.path.join(d, "aeroservo"),
            ignore=shutil.ignore_patterns("__pycache__"),
        )
        nocache = dict(ENV, PYTHONDONTWRITEBYTECODE="1", PYTHONPATH=d)
        job_nocache = wall(JOB, env=nocache, cwd=d)
    first, second = inside()
    print(f"whole-process wall, best of {REPEAT} (bytecode cached):")
    for k, v in t.items():
        print(f"  {k:<50} {v * 1e3:7.1f} ms")
    print(f"  {'python -m aeroservo stability, no bytecode cache':<50} {job_nocache * 1e3:7.1f} ms")
    print(
        "in one process after the imports: 7 sweeps + table "
        f"{first * 1e3:.1f} ms first run, {second * 1e3:.1f} ms warm"
    )
    job = t["python -m aeroservo stability"]
    base = t["python -c 'import aeroservo'"]
    num = t["python -c 'import aeroservo.analysis.stability'"]
    start = t["python -c 'import numpy'"]
    print(
        f"ratios: job / import aeroservo = {job / base:.2f}; "
        f"job / import aeroservo.analysis.stability = {job / num:.2f}; "
        f"job / import numpy = {job / start:.2f}"
    )
    print(
        f"share of the job: interpreter start {t['python -c pass'] / job:.0%}, "
        f"interpreter + numpy {start / job:.0%}, + the package's numerics {num / job:.0%}, "
        f"the job's own first run {first / job:.0%}"
    )
    table = loaded(JOB)
    with tempfile.TemporaryDirectory() as d:
        plot = loaded([*JOB, "--plot", os.path.join(d, "s.png")])
    for name, mods in (("table", table), ("--plot", plot)):
        print(
            f"aeroservo stability ({name}) loads: scipy {has(mods, 'scipy')}, "
            f"python-control {has(mods, 'control')}, matplotlib {has(mods, 'matplotlib')} "
            f"(pyplot {has(mods, 'matplotlib.pyplot')}, "
            f"Agg {'matplotlib.backends._backend_agg' in mods})"
        )


if __name__ == "__main__":
    main()
