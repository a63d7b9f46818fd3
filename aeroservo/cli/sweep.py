"""``aeroservo sweep FILE --param PATH --values a:b:n``: limits along one parameter."""

from __future__ import annotations

import re

DESCRIPTION = (
    "Stability limits of the file's model along one parameter: a key of the file in its "
    "units (e.g. flap.f_fl_Hz, actuator.t_half_s, controller.A_dp, section.eps_ea; with "
    "several flap modes or controllers flap[1].f_fl_Hz, controller[0].A_dp, "
    "actuator.t_half_s[1]), or a dotted path of the model's fields in SI units (e.g. "
    "flap.omega_fl [rad/s], t_half, flap.modes[1].omega_fl)."
)


#: Units of the section-file keys by the suffix of their name (docs/theory.md §14).
KEY_UNITS = (
    ("_s_per_m", "s/m"),
    ("_per_m", "1/m"),
    ("_rad_s", "rad/s"),
    ("_kg_m3", "kg/m³"),
    ("_kg_m_s2", "kg m/s²"),
    ("_kg_m_s", "kg m/s"),
    ("_kg_m", "kg/m"),
    ("_m_s", "m/s"),
    ("_Hz", "Hz"),
    ("_m", "m"),
    ("_s", "s"),
)


def axis_label(param, path):
    """``'flap[1].f_fl [Hz]'`` of the key ``'flap[1].f_fl_Hz'``; a model path in SI units
    takes the unit of the file key that names the same field."""
    from ..model.sectionfile import FILE_PARAMETERS

    name = param
    if param == path:  # a model path: the unit of its file key of scale 1, if any
        bare = re.sub(r"\[-?\d+\]", "", path).replace("flap.modes.", "flap.")
        keys = [k for k, (p, sc) in FILE_PARAMETERS.items() if p == bare and sc == 1.0]
        param = keys[0] if keys else param
    head, _, last = param.rpartition(".")
    m = re.fullmatch(r"(.*?)(\[-?\d+\])?", last)  # 't_half_s[1]': the index after the unit
    last, index = m.group(1), m.group(2) or ""
    for suffix, unit in KEY_UNITS:
        if last.endswith(suffix):
            if name != param:  # a model path: its own name, the key's unit
                return f"{name} [{unit}]"
            return f"{head + '.' if head else ''}{last[: -len(suffix)]}{index} [{unit}]"
    return f"{name} [-]"


def parse_values(text):
    """``a:b:n`` (n evenly spaced values from a to b) or ``v1,v2,...``."""
    import numpy as np

    parts = text.split(":")
    try:
        if len(parts) == 3:
            a, b, n = float(parts[0]), float(parts[1]), parts[2]
            if int(n) != float(n) or int(n) < 1:
                raise ValueError
            vals = np.linspace(a, b, int(n))
        elif len(parts) == 1:
            vals = np.array([float(v) for v in text.split(",")])
        else:
            raise ValueError
    except ValueError:
        raise ValueError(
            f"--values {text!r}: give a:b:n (n values from a to b) or v1,v2,..."
        ) from None
    if not np.all(np.isfinite(vals)):
        raise ValueError(f"--values {text!r}: every value must be finite")
    return vals


def sweep_table(res, param, given) -> str:
    """One line per parameter value: stable intervals, the limit, its frequency and mode."""
    w = max(12, len(param))
    head = (
        f"{param:>{w}} {'stable intervals [m/s]':<36} {'limit [m/s]':>11} {'f [Hz]':>7} "
        f"{'mode':>6} {'diverg. [m/s]':>13}"
    )
    lines = [head, "-" * len(head)]
    for v, p in zip(given, res.points):
        ivs = ", ".join(str(i) for i in p.stable_intervals) or "none"
        up = p.stable_intervals[0].upper if p.stable_intervals else None
        d = p.first("divergence")
        f = f"{up.frequency_hz:7.2f}" if up is not None and up.kind == "flutter" else "      -"
        lines.append(
            f"{v:>{w}.6g} {ivs:<36} "
            f"{(f'{up.U:11.3f}' if up is not None else '          -')} {f} "
            f"{(up.mode if up is not None else '-'):>6} "
            f"{(f'{d.U:13.3f}' if d is not None else '            -')}"
        )
    return "\n".join(lines)


def add_arguments(p):
    """Arguments of ``aeroservo sweep``."""
    from ._common import add_file_argument, add_output_arguments

    add_file_argument(p)
    p.add_argument("--param", required=True, metavar="PATH", help="dotted model field")
    p.add_argument("--values", required=True, metavar="a:b:n", help="values of the parameter")
    p.add_argument("--n-jobs", type=int, default=1, help="worker processes (default 1)")
    add_output_arguments(p)


def run(args) -> int:
    """Run ``aeroservo sweep``."""
    from ._common import (
        Outputs,
        check_outputs,
        crossing_dict,
        figure_writer,
        interval_dict,
        json_text,
        load_file_case,
        report,
    )

    outputs = check_outputs(args)
    values = parse_values(args.values)
    if args.n_jobs < 1:
        raise ValueError(f"--n-jobs {args.n_jobs}: must be >= 1")
    case = load_file_case(args.file)
    from ..analysis.stability import default_speed_range
    from ..analysis.sweeps import set_parameter, sweep
    from ..model.sectionfile import model_parameter

    path, scale = model_parameter(args.param)
    given = values  # in the file's units
    values = values * scale
    set_parameter(case.model, path, float(values[0]))  # a bad path fails here
    U_range = case.U_range or default_speed_range(case.model)
    note = "" if path == args.param else f" (model field {path} = {scale:g} × value)"
    print(f"{args.file}: {case.model.label}, {args.param} = {args.values}{note}", flush=True)
    res = sweep(
        case.model,
        {path: values},
        U_range=U_range,
        n=case.n,
        n_jobs=args.n_jobs,
        quiet=True,
    )
    print(sweep_table(res, args.param, given))
    out = Outputs()
    if "plot" in outputs:
        import matplotlib

        matplotlib.use("Agg")
        # the x axis as the user named the parameter, in its units (the file's, or SI)
        res.units[path] = axis_label(args.param, path)
        ax = res.plot(scale=None if scale == 1.0 else 1.0 / scale)
        out.add(outputs["plot"], figure_writer(ax.figure))
    out.add_text(
        outputs.get("json"),
        json_text(
            dict(
                command="sweep",
                file=args.file,
                parameter=args.param,
                model_parameter=path,
                scale=scale,
                U_range_m_s=list(res.U_range),
                points=[
                    dict(
                        value=float(v),
                        stable_intervals=[interval_dict(iv) for iv in p.stable_intervals],
                        crossings=[crossing_dict(c) for c in p.crossings],
                        unstable_at_start=[
                            {"kind": k, "mode": m, "eigenvalue": complex(lam)}
                            for k, m, lam in p.unstable_at_start
                        ],
                    )
                    for v, p in zip(given, res.points)
                ],
            )
        ),
    )
    if "csv" in outputs:
        out.add_text(outputs["csv"], res.to_csv())
    report(out.commit())
    return 0
