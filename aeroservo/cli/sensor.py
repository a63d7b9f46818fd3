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
        help="the flap mode (0-based, in the order of the [[flap]] tables) of a file with several",
    )
    add_output_arguments(p)


def run(args) -> int:
    """Run ``aeroservo sensor``."""
    from ._common import (
        Outputs,
        check_outputs,
        csv_text,
        figure_writer,
        json_text,
        load_file_case,
        report,
    )

    outputs = check_outputs(args)
    model = load_file_case(args.file).model
    if model.flap is None:
        raise ValueError(f"{args.file}: the rigid airfoil has no flap (add a [flap] table)")
    modes = model.flaps
    if args.mode is None and len(modes) > 1:
        raise ValueError(
            f"{args.file} has {len(modes)} flap modes: choose one with --mode 0..{len(modes) - 1}"
        )
    j = 0 if args.mode is None else args.mode
    if not 0 <= j < len(modes):
        raise ValueError(
            f"--mode {j}: {args.file} has {len(modes)} flap mode(s), 0..{len(modes) - 1}"
        )
    from ..model.sensors import constant_pressure_point

    res = constant_pressure_point(modes[j])
    which = f", flap mode {j}" if len(modes) > 1 else ""
    print(f"{args.file}: {model.label}{which}, hinge at ε = {res.eps_hp:g}")
    if res.eps is None:
        print("no constant-pressure point ahead of the hinge")
    else:
        print(f"constant-pressure point ε = {res.eps:.6f} (x/c = {(1 + res.eps) / 2:.5f})")
    others = [r for r in res.roots if r != res.eps]
    if others:
        print("other points: " + ", ".join(f"{r:.6f}" for r in others))
    out = Outputs()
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
