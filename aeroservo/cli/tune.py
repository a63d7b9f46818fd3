"""``aeroservo tune [FILE]``: Ziegler-Nichols tuning of a controller gain."""

from __future__ import annotations

from ._common import nonnegative_arg as nonneg
from ._common import positive_arg as positive

DESCRIPTION = (
    "Ziegler-Nichols tuning of the gain of the controller in FILE, or of a Table 1 "
    "controller of the reference section, at one flow speed."
)


def add_arguments(p):
    """Arguments of ``aeroservo tune``."""
    from ._common import CONTROLLERS, add_file_argument, add_output_arguments

    add_file_argument(p, required=False)
    p.add_argument(
        "--controller",
        default=None,
        choices=CONTROLLERS,
        help="controller of Table 1 (default dp_08; not with FILE)",
    )
    p.add_argument("--speed", type=positive, default=60.0, help="tuning speed U0 [m/s] (60)")
    p.add_argument("--t-half", type=nonneg, default=None, help="actuator half time [s]")
    p.add_argument("--omega-ratio", type=positive, default=None, help="ω_fl/ω_α (5)")
    p.add_argument("--rule", default="all", help="tuning rule name, or all (default)")
    p.add_argument(
        "--k-max", type=positive, default=100.0, help="largest gain multiplier searched (100)"
    )
    add_output_arguments(p, plot=False)


def run(args) -> int:
    """Run ``aeroservo tune``."""
    from ..analysis.tuning import ZN_RULES, tune
    from ._common import Outputs, check_outputs, csv_text, json_text, load_file_case, report

    if args.rule != "all" and args.rule not in ZN_RULES:
        raise ValueError(
            f"--rule {args.rule!r} unknown; choose all or one of {', '.join(ZN_RULES)}"
        )
    outputs = check_outputs(args)
    if args.file is not None:
        if args.controller is not None or args.omega_ratio is not None:
            raise ValueError("--controller and --omega-ratio are the reference section's")
        case = load_file_case(args.file)
        model = case.model
        if model.controller is None:
            raise ValueError(f"{args.file}: tuning needs a [controller] (type is none)")
        if args.t_half is not None:
            model = model.replace(t_half=args.t_half)
        U_range = case.U_range or (1.0, 300.0)
        title = f"Ziegler-Nichols tuning, {args.file}: {model.label}"
    else:
        from ..paper.reference import reference_model

        omega_ratio = 5.0 if args.omega_ratio is None else args.omega_ratio
        model = reference_model(
            args.controller or "dp_08",
            t_half=args.t_half or 0.0,
            omega_ratio=omega_ratio,
        )
        U_range = (1.0, 300.0)
        title = f"Ziegler-Nichols tuning, reference section, ω_fl/ω_α = {omega_ratio:g}"
    rules = None if args.rule == "all" else [args.rule]
    print(title, flush=True)
    res = tune(model, args.speed, rules, k_max=args.k_max, U_range=U_range)
    print(res.table())
    if res.ultimate.singular_gain is not None:
        print(
            f"note: the zero-lag pressure loop has a pole through infinity at k = "
            f"{res.ultimate.singular_gain:.5g} (1 + k d = 0), far from K_u here"
        )
    rows = []
    for r in res.rows:
        row = dict(rule=r.rule.name, k_p=r.k_p, T_i_s=r.T_i, T_d_s=r.T_d)
        row.update({f"gain_{k}": v for k, v in r.gains.items()})
        iv = r.stable_interval
        row.update(stable_lo_m_s=iv.lo if iv else None, stable_hi_m_s=iv.hi if iv else None)
        row["full_law_stable"] = r.full_law_stable
        rows.append(row)
    u = res.ultimate
    data = dict(
        command="tune",
        file=args.file,
        U_m_s=args.speed,
        ultimate=u,
        rows=rows,
    )
    out = Outputs()
    out.add_text(outputs.get("json"), json_text(data))
    out.add_text(outputs.get("csv"), csv_text(rows))
    report(out.commit())
    return 0
