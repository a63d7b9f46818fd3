"""``aeroservo study NAME --out DIR``: the paper's parameter studies."""

from __future__ import annotations

DESCRIPTION = (
    "Run one of the paper's studies and write DIR/NAME.png and DIR/NAME.csv (all files of "
    "a run appear together, or none; DIR is created if missing)."
)


def add_arguments(p):
    """Arguments of ``aeroservo study``."""
    from ._common import STUDIES, STUDY_ALIASES, count_arg

    p.add_argument(
        "name",
        choices=("all",) + STUDIES + tuple(STUDY_ALIASES),
        help="flap_stiffness (1), controllers (2), control_lag (3), "
        "divergence_reversal (4), or all",
    )
    p.add_argument("--out", default=".", help="output directory (default: current)")
    p.add_argument(
        "--force", action="store_true", help="overwrite results already in the directory"
    )
    p.add_argument(
        "--n-values",
        type=count_arg(2, 10_000, "parameter values"),
        default=None,
        help="number of parameter values (default: 91 ratios / 104 half times)",
    )
    p.add_argument(
        "--n-jobs",
        type=count_arg(1, 256, "worker processes"),
        default=None,
        help="worker processes (default: cores)",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def _check_out(out, names, force):
    import os

    if not isinstance(out, str) or not out.strip():
        raise ValueError(f"--out needs a directory name, got {out!r}")
    if os.path.exists(out) and not os.path.isdir(out):
        raise ValueError(f"--out {out!r} is a file, not a directory")
    if not os.path.isdir(out):  # created (with its parents) once the run succeeds
        parent = os.path.dirname(os.path.abspath(out))
        while not os.path.exists(parent):
            parent = os.path.dirname(parent)
        if not os.path.isdir(parent):
            raise ValueError(f"--out {out!r}: {parent!r} is a file, not a directory")
        if not os.access(parent, os.W_OK | os.X_OK):
            raise ValueError(f"--out {out!r}: cannot create it, {parent!r} is not writable")
        return
    if not os.access(out, os.W_OK | os.X_OK):
        raise ValueError(f"--out {out!r} is not writable")
    present = [
        f
        for f in sorted(os.listdir(out))
        if any(f.startswith(n) and f.endswith((".png", ".csv")) for n in names)
    ]
    if present and not force:
        raise ValueError(
            f"--out {out!r} already holds results ({', '.join(present[:3])}"
            f"{', ...' if len(present) > 3 else ''}); use --force to overwrite them"
        )


def run(args) -> int:
    """Run ``aeroservo study``."""
    import contextlib
    import math
    import os
    import shutil
    import tempfile

    from ..paper.studies import _ALIASES, STUDIES, DivergenceReversal, run_study

    names = list(STUDIES) if args.name == "all" else [args.name]
    canonical = [_ALIASES.get(n, n) for n in names]
    _check_out(args.out, canonical, args.force)
    created, d = [], os.path.abspath(args.out)
    while not os.path.exists(d):
        created.append(d)
        d = os.path.dirname(d)
    os.makedirs(args.out, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix=".aeroservo-study-", dir=args.out)
    ok = False
    try:
        done = []
        for name in names:
            res = run_study(name, tmp, n_values=args.n_values, n_jobs=args.n_jobs, quiet=args.quiet)
            name = _ALIASES.get(name, name)
            if isinstance(res, DivergenceReversal):
                print(res.table())
            else:
                ref = res.reference.get(res.parameters[0])
                if ref is not None and any(math.isclose(p.values[0], ref) for p in res.points):
                    print(res.table(**{res.parameters[0]: ref}))
            t = res.timing["total"] if hasattr(res, "timing") else res.sweep.timing["total"]
            done.append((name, t))
        for f in sorted(os.listdir(tmp)):
            os.replace(os.path.join(tmp, f), os.path.join(args.out, f))
        ok = True
    finally:
        with contextlib.suppress(OSError):
            shutil.rmtree(tmp)
        if not ok:  # leave no folder the failed run created
            for d in created:
                with contextlib.suppress(OSError):
                    os.rmdir(d)
    for name, t in done:
        print(f"wrote {os.path.join(args.out, name)}.png and .csv ({t:.2f} s)")
    return 0
