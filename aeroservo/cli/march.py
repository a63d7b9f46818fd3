"""``aeroservo march FILE --speed U``: time marching of the closed loop."""

from __future__ import annotations

from ._common import positive_arg

DESCRIPTION = (
    "Integrate the file's closed loop in time at one flow speed from a small pitch "
    "disturbance; growth rate and frequency measured from the time series against the "
    "critical eigenvalue."
)


def add_arguments(p):
    """Arguments of ``aeroservo march``."""
    from ._common import add_file_argument, add_output_arguments

    add_file_argument(p)
    p.add_argument("--speed", type=positive_arg, required=True, help="flow speed U0 [m/s]")
    p.add_argument("--duration", type=positive_arg, default=None, help="duration [s] (auto)")
    p.add_argument("--signal", default="alpha", help="closed-loop output to fit (default alpha)")
    add_output_arguments(p)


def run(args) -> int:
    """Run ``aeroservo march``."""
    import math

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
    from ..analysis.marching import march

    print(f"{args.file}: {model.label}, U0 = {args.speed:g} m/s", flush=True)
    res = march(model, args.speed, T=args.duration, signal=args.signal)
    lam, meas = res.eigenvalue, res.measured
    two_pi = 2 * math.pi
    print(f"{'':<22}{'σ [1/s]':>14}{'f [Hz]':>12}")
    print(f"{'eigenvalue':<22}{lam.real:>14.6g}{lam.imag / two_pi:>12.6g}")
    print(f"{'time series (pencil)':<22}{meas.real:>14.6g}{meas.imag / two_pi:>12.6g}")
    print(
        f"{'time series (zeros)':<22}{res.envelope.real:>14.6g}{res.envelope.imag / two_pi:>12.6g}"
    )
    print(
        f"the critical mode {'GROWS' if res.growing else 'decays'}; "
        f"{len(res.t)} steps over {res.t[-1]:.4g} s"
    )
    data = dict(
        command="march",
        file=args.file,
        label=res.label,
        U_m_s=res.U,
        signal=res.signal,
        window_s=list(res.window),
        eigenvalue=lam,
        measured=meas,
        envelope=res.envelope,
        growing=res.growing,
    )
    out = Outputs()
    if "plot" in outputs:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(7, 3.5), constrained_layout=True)
        ax.plot(res.t, res.y, lw=0.8)
        ax.axvspan(*res.window, color="0.9", label="fitted window")
        ax.set_xlabel("time [s]")
        units = {"alpha": "rad", "y": "m", "beta": "flap units", "L": "N/m", "dp": "Pa"}
        ax.set_ylabel(f"{res.signal} [{units.get(res.signal, '-')}]")
        ax.legend(loc="upper left", fontsize=8)
        ax.set_title(f"{res.label}, U0 = {res.U:g} m/s", fontsize=10)
        out.add(outputs["plot"], figure_writer(fig))
    out.add_text(outputs.get("json"), json_text(data))
    rows = [{"t_s": t, res.signal: y} for t, y in zip(res.t.tolist(), res.y.tolist())]
    out.add_text(outputs.get("csv"), csv_text(rows, ("t_s", res.signal)))
    report(out.commit())
    return 0
