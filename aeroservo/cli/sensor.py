"""``aeroservo sensor FILE``: the constant-pressure point of the file's flap shape."""

from __future__ import annotations

DESCRIPTION = (
    "Where the steady Δp/L does not depend on the mix of α and β for the file's flap shape "
    "(docs/theory.md §6, (T.58)): the place for a pressure sensor."
)


def add_arguments(p):
    """Arguments of ``aeroservo sensor``."""
    from ._common import add_file_argument, add_output_arguments

    add_file_argument(p)
    p.add_argument(
        "--mode",
        type=int,
        default=None,
        metavar="J",
        help="the flap mode of a file with several, counted from 1 as everywhere on the "
        "command line (1 is the first [[flap]] table, the tables' flap1)",
    )
    add_output_arguments(p)


def run(args) -> int:
    """Run ``aeroservo sensor``."""
    from ._common import csv_text, figure_writer, json_text, report, start

    run = start(args)
    model = run.model
    if model.flap is None:
        raise ValueError(f"{run.header}: the rigid airfoil has no flap (add a [flap] table)")
    modes = model.flaps
    if args.mode is None and len(modes) > 1:
        raise ValueError(
            f"{run.header} has {len(modes)} flap modes: choose one with --mode 1..{len(modes)}"
        )
    # Counted from 1: the tables and warnings name the modes flap1, flap2, ...; a 0 is
    # then always recognisably the count from 0, and is refused saying so.
    j = 1 if args.mode is None else args.mode
    if j == 0:
        raise ValueError(
            "--mode 0: flap modes are counted from 1 on the command line (flap1 is the "
            f"first [[flap]] table); {run.header} has mode(s) 1..{len(modes)}"
        )
    if not 1 <= j <= len(modes):
        raise ValueError(f"--mode {j}: {run.header} has {len(modes)} flap mode(s), 1..{len(modes)}")
    from ..model.sensors import constant_pressure_point

    res = constant_pressure_point(modes[j - 1])
    which = f", flap mode {j}" if len(modes) > 1 else ""
    print(f"{run.header}{which}, hinge at ε = {res.eps_hp:g}")
    if res.eps is None:
        print("no constant-pressure point ahead of the hinge")
    else:
        print(f"constant-pressure point ε = {res.eps:.6f} (x/c = {(1 + res.eps) / 2:.5f})")
    others = [r for r in res.roots if r != res.eps]
    if others:
        print("other points: " + ", ".join(f"{r:.6f}" for r in others))
    outputs, out = run.outputs, run.out
    if "plot" in outputs:
        import matplotlib

        matplotlib.use("Agg")
        axes = res.plot()
        out.add(outputs["plot"], figure_writer(axes[0].figure))
    data = dict(
        command="sensor",
        file=args.file,
        mode=j,
        eps=res.eps,
        roots=list(res.roots),
        eps_hp=res.eps_hp,
        H_dydx=res.H_dydx,
    )
    out.add_text(outputs.get("json"), json_text(data))
    out.add_text(outputs.get("csv"), csv_text(res._table_rows(), ("eps", "ahead_of_hinge")))
    report(out.commit())
    return 0
