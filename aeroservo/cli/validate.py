"""``aeroservo validate``: the state-space tool against Theodorsen's method."""

from __future__ import annotations

DESCRIPTION = (
    "State-space tool vs Theodorsen & Garrick (same lags: exact equivalence; "
    "exact C(k): lag approximation error), N-point convergence, time marching."
)


def add_arguments(p):
    """Arguments of ``aeroservo validate``."""
    p.add_argument("--quick", action="store_true", help="a few points per curve (fast)")
    p.add_argument(
        "--study",
        choices=("all", "2dof", "3dof"),
        default="all",
        help="which cross-validation study (default all)",
    )
    p.add_argument(
        "--summary-only", action="store_true", help="print only the largest disagreement per curve"
    )
    p.add_argument("--no-convergence", action="store_true", help="skip the N-point study")
    p.add_argument("--no-marching", action="store_true", help="skip time marching")
    from ._common import add_output_arguments

    add_output_arguments(p)


def run(args) -> int:
    """Run ``aeroservo validate``."""
    import time

    from ..paper.validation import convergence_study, cross_validation, published_cases
    from ._common import csv_text, figure_writer, json_text, report, start

    run = start(args)
    outputs, out = run.outputs, run.out
    t0 = time.perf_counter()
    print("Published cases (docs/theory.md §9), U/(bω_α):")
    print(published_cases())
    print()
    studies = (2, 3) if args.study == "all" else (int(args.study[0]),)
    study = cross_validation(quick=args.quick, studies=studies)
    if not args.summary_only:
        print(study.table())
        print()
    print("Largest disagreement per curve (relative):")
    print(study.summary_table())
    conv = []
    if not args.no_convergence:
        ns = (50, 100, 200, 500, 2000) if args.quick else (50, 100, 200, 500, 1000, 2000, 8000)
        print(
            "\nConvergence of the flutter speed with the number of chord points N "
            "(paper's N-point integrals vs exact):"
        )
        conv = convergence_study(ns)
        for c in conv:
            print(c.table())
    march = None
    if not args.no_marching:
        from ..paper.validation import marching_study

        march = marching_study()
        print(
            "\nTime marching (closed-loop StateSpace, python-control) vs the critical eigenvalue:"
        )
        print(march.table())
    if "plot" in outputs:
        from ..plotting.validation import validation_figure

        fig = validation_figure(study, conv, march)
        out.add(outputs["plot"], figure_writer(fig, dpi=110))
    rows = [
        dict(
            curve=c.label,
            points=len(c.points),
            max_equivalence=c.max_equivalence,
            max_equivalence_frequency=c.max_equivalence_frequency,
            max_lag_error=c.max_lag_error,
            max_c_error=c.max_c_error,
            max_boundary_lag_error=c.max_boundary_lag_error,
            max_published_error=c.max_published_error,
            branch_mismatches=len(c.branch_mismatches),
        )
        for c in study.curves
    ]
    data = dict(command="validate", summary=rows, curves=study.curves, convergence=conv)
    out.add_text(outputs.get("json"), json_text(data))
    out.add_text(outputs.get("csv"), csv_text(rows))
    report(out.commit())
    print(f"\n({time.perf_counter() - t0:.1f} s)")
    return 0
