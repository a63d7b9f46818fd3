"""Stability limits against a parameter (paper Figs 5-7), from a :class:`SweepResult`.

* :func:`plot_sweep` — every configuration on one axes: the upper limit of the first
  stable interval as a line, further intervals as bars, flutter-mode changes marked
  (paper Fig. 5).
* :func:`plot_stable_regions` — small multiples, one panel per configuration: each stable
  speed interval a solid fill, its boundaries drawn by kind (flutter, divergence,
  ``det E = 0``), the undeflected flap and the rigid airfoil as reference lines in every
  panel, one shared legend (paper Figs 6 and 7).
"""

from __future__ import annotations

import numpy as np

from .style import (
    BOUNDARY_NAMES,
    BOUNDARY_STYLES,
    CONFIG_COLOURS,
    LABELS,
    REFERENCE_VALUE,
    config_label,
    config_style,
    context_handles,
    legend_outside,
    mark_context,
    proxy,
    rc_context,
)

__all__ = [
    "plot_sweep",
    "plot_stable_regions",
    "plot_divergence_reversal",
    "CONFIG_STYLES",
    "axis_label",
]

#: Colours and line styles of the configurations (kept for old callers; see ``style``).
CONFIG_STYLES = {name: config_style(name) for name in CONFIG_COLOURS}

_NEVER = dict(marker="x", ls="none", ms=6, mew=1.6)
_SAMPLE = dict(marker="o", ms=2.4, mew=0)
_DOTS = dict(ls="none", **_SAMPLE)
_FURTHER = dict(lw=1.2, marker="_", ms=6)
_MODE_CHANGE = dict(marker="D", ls="none", mec="w", ms=6, zorder=6)
_SAMPLE_LABEL = "dots: the sampled values (lines join samples)"
_NEVER_LABEL = "no stable speed at this value"
_SWEEP_END = "stable to the end of the sweep"


def axis_label(result, parameter, scale=None):
    """Axis label of ``parameter`` with units (mathtext where the parameter is known).

    Parameters
    ----------
    result : SweepResult
        Supplies ``units`` for unknown parameters.
    parameter : str
        Parameter name.
    scale : float, optional
        ``1000`` for ``t_half`` in ms.
    """
    if parameter == "t_half":
        if scale is not None and float(scale) == 1000.0:
            return LABELS["t_half"]
        return r"actuator half time $t_{1/2}$ [s]"
    if parameter == "omega_ratio":
        return LABELS["omega_ratio"]
    return result.units.get(parameter, parameter)


def _points(result, cfg, ipar, combo=None):
    pts = [p for p in result.points if p.configuration == cfg]
    if combo is not None:
        pts = [p for p in pts if tuple(v for i, v in enumerate(p.values) if i != ipar) == combo]
    return sorted(pts, key=lambda p: p.values[ipar])


def _kind(crossing, fallback="flutter"):
    return crossing.kind if crossing is not None else fallback


def _ranked(pts, U_min, U_max):
    """The stable intervals as tracks across the parameter values.

    An interval continues the track of the interval at the previous value that it
    overlaps most; otherwise it starts a new track, so unrelated intervals are never
    joined.  Returns lo, hi (nan where a track is absent) and the kinds of their ends,
    each of shape ``(n_tracks, n_values)``.
    """
    k = len(pts)
    tracks = []  # list of dict j -> (lo, hi, klo, khi)
    prev = []  # (track index, lo, hi) at the previous value
    for j, p in enumerate(pts):
        cur = []
        taken = set()
        for iv in p.stable_intervals:
            lo = iv.lo if iv.lower is not None else 0.0
            hi = iv.hi if iv.upper is not None else U_max
            best, best_ov = None, 0.0
            for t, plo, phi in prev:
                ov = min(hi, phi) - max(lo, plo)
                if t not in taken and ov > best_ov:
                    best, best_ov = t, ov
            if best is None:
                tracks.append({})
                best = len(tracks) - 1
            taken.add(best)
            klo = "start" if iv.lower is None else _kind(iv.lower)
            khi = "end" if iv.upper is None else _kind(iv.upper)
            tracks[best][j] = (lo, hi, klo, khi)
            cur.append((best, lo, hi))
        prev = cur
    n = len(tracks)
    lo = np.full((n, k), np.nan)
    hi = np.full((n, k), np.nan)
    klo = np.full((n, k), "", dtype=object)
    khi = np.full((n, k), "", dtype=object)
    for r, tr in enumerate(tracks):
        for j, (a, b, ka, kb) in tr.items():
            lo[r, j], hi[r, j], klo[r, j], khi[r, j] = a, b, ka, kb
    return lo, hi, klo, khi


def _segments(x, y, kinds):
    """Split a boundary curve into runs of one kind; a run shares its end point with the
    next so the curve stays connected.  Yields ``(kind, x, y)``."""
    j = 0
    n = len(x)
    while j < n:
        if not np.isfinite(y[j]):
            j += 1
            continue
        k = kinds[j]
        e = j
        while e + 1 < n and np.isfinite(y[e + 1]) and kinds[e + 1] == k:
            e += 1
        stop = e + 2 if e + 1 < n and np.isfinite(y[e + 1]) else e + 1
        yield k, x[j:stop], y[j:stop]
        j = e + 1


def _boundary(ax, x, y, kinds, colour, used, zorder=3):
    for kind, xs, ys in _segments(x, y, kinds):
        if kind == "start":
            continue  # stable from the lowest speed: no boundary to draw
        if kind == "end":
            ax.plot(xs, ys, color=colour, lw=0.8, ls=(0, (1, 2)), zorder=zorder, **_SAMPLE)
            used.add("end")
            continue
        st = BOUNDARY_STYLES.get(kind, BOUNDARY_STYLES["flutter"])
        if len(xs) == 1:
            ax.plot(xs, ys, marker="_", ms=8, mew=st["lw"], color=colour, zorder=zorder)
        else:
            ax.plot(xs, ys, color=_dark(colour), zorder=zorder, **st, **_SAMPLE)
        used.add(kind)


def _dark(colour, f=0.75):
    """``colour`` darkened (boundary lines and sample dots stand out from their fill)."""
    from matplotlib.colors import to_rgb

    return tuple(f * c for c in to_rgb(colour))


def _isolated(mask):
    """Points of ``mask`` with no neighbour in ``mask`` (fill_between would not show)."""
    m = np.asarray(mask, bool)
    left = np.r_[False, m[:-1]]
    right = np.r_[m[1:], False]
    return m & ~left & ~right


def _regions(ax, x, pts, colour, U_min, U_max, used, alpha=0.55):
    """Solid fills of the stable intervals and their boundaries by kind."""
    lo, hi, klo, khi = _ranked(pts, U_min, U_max)
    for r in range(lo.shape[0]):
        ok = np.isfinite(lo[r]) & np.isfinite(hi[r])
        ax.fill_between(x, lo[r], hi[r], where=ok, color=colour, alpha=alpha, lw=0, zorder=2)
        iso = _isolated(ok)
        if iso.any():  # a stable value with unstable neighbours: a bar, not a sliver
            ax.vlines(x[iso], lo[r, iso], hi[r, iso], color=colour, lw=4, alpha=alpha, zorder=2)
            used.add("single")
        thin = ok & (hi[r] - lo[r] < 0.012 * U_max)
        if thin.sum() > 1:  # a band thinner than a line: drawn at a visible thickness
            ax.plot(
                np.where(thin, x, np.nan),
                np.where(thin, 0.5 * (lo[r] + hi[r]), np.nan),
                color=colour,
                lw=5,
                alpha=alpha,
                solid_capstyle="butt",
                zorder=2,
            )
            used.add("thin")
        _boundary(ax, x, hi[r], khi[r], colour, used)
        _boundary(ax, x, lo[r], klo[r], colour, used)
    never = np.array([not p.stable_intervals for p in pts])
    if never.any():
        ax.plot(x[never], np.zeros(never.sum()), color=colour, clip_on=False, zorder=4, **_NEVER)
        used.add("never")


def _top(result, cfgs, ipar, lines=()):
    """A y limit just above the highest finite boundary (not the sweep's end)."""
    vals = [float(v) for v in lines]
    for cfg in cfgs:
        for p in _points(result, cfg, ipar):
            for iv in p.stable_intervals:
                if iv.upper is not None:
                    vals.append(iv.hi)
    top = max(vals, default=result.U_range[1])
    return min(result.U_range[1], 20.0 * np.ceil(1.1 * top / 20.0))


def _lag_axis(ax, parameter, scale):
    """Symmetric-log lag axis: linear 0-1 ms, logarithmic above, so 0-10 ms resolves."""
    if parameter == "t_half" and scale is not None and float(scale) == 1000.0:
        ax.set_xscale("symlog", linthresh=1.0, linscale=0.6)
        ax.set_xlim(0.0, 100.0)
        ax.set_xticks(
            [0, 0.5, 1, 2, 5, 10, 20, 50, 100], ["0", "0.5", "1", "2", "5", "10", "20", "50", "100"]
        )
        ax.axvline(1.0, **_BREAK)
        ax.annotate(
            "lin | log",
            (1.0, 1.0),
            xycoords=("data", "axes fraction"),
            xytext=(0, -2),
            textcoords="offset points",
            ha="center",
            va="top",
            fontsize=7,
            color="0.35",
        )
        return True
    return False


_BREAK = dict(color="0.35", lw=0.8, ls=(0, (1, 1)), zorder=1)


def _legend_handles(used, refs):
    from matplotlib.patches import Patch

    h = [Patch(color="0.55", alpha=0.55, label="stable speeds (fill in the panel's colour)")]
    for kind in ("flutter", "divergence", "singular"):
        if kind in used:
            st = dict(BOUNDARY_STYLES[kind], lw=2.4)
            h.append(proxy(f"edge of the fill: {BOUNDARY_NAMES[kind]}", color="0.45", **st))
    if "end" in used:
        h.append(proxy(_SWEEP_END, color="0.2", lw=0.8, ls=(0, (1, 2))))
    if "never" in used:
        h.append(proxy(_NEVER_LABEL, color="0.2", **_NEVER))
    if "single" in used:
        h.append(proxy("bar: stable at one sampled value only", color="0.55", lw=4))
    if "thin" in used:
        h.append(proxy("thick line: a band under 2 m/s", color="0.55", lw=5, alpha=0.55))
    h.append(proxy(_SAMPLE_LABEL, color="0.3", **_DOTS))
    if "break" in used:
        h.append(proxy("lag axis linear below 1 ms, logarithmic above", **_BREAK))
    h.extend(refs)
    h.extend(context_handles())
    return h


def _reference_style(label, lw):
    """A reference line of ``result.lines`` in its configuration's colour and style."""
    key = "flap" if "flap" in label else "rigid"
    return dict(color=CONFIG_COLOURS[key], lw=lw, ls=config_style(key)["ls"])


def _panel_grid(fig, n, ncols):
    """The figure and axes of ``n`` panels; the first spare panel (the legend's) is
    returned as ``holder``, the others hidden."""
    import matplotlib.pyplot as plt

    ncols = ncols or min(n, 3)
    nrows = int(np.ceil(n / ncols))
    size = (3.9 * ncols + 0.4, 2.9 * nrows + (0.6 if nrows * ncols > n else 1.8))
    if fig is None:
        fig = plt.figure(figsize=size, layout="constrained")
    else:
        fig.set_size_inches(*size)
    axes = np.atleast_1d(fig.subplots(nrows, ncols, sharex=True, sharey=True, squeeze=False))
    holder = None
    for ax in axes.flat[n:]:
        if holder is None:
            holder = ax
            ax.set_axis_off()
        else:
            ax.set_visible(False)
    return fig, axes, holder


def _panel_references(ax, result, ref_pts, ipar, sc, ytop, labelled):
    """The undeflected flap's limit and the lines of ``result.lines`` in one panel
    (annotated in the ``labelled`` one)."""
    yr = None
    if ref_pts:
        xr = np.array([p.values[ipar] for p in ref_pts]) * sc
        yr = np.array([p.upper_limit for p in ref_pts])
        ax.plot(xr, yr, color=CONFIG_COLOURS["flap"], lw=1.0, zorder=5)
        if labelled:
            ax.annotate(
                "undeflected flap",
                (xr[-1], yr[-1]),
                xytext=(-2, 3),
                textcoords="offset points",
                ha="right",
                va="bottom",
                fontsize="small",
            )
    for label, U in result.lines.items():
        st = _reference_style(label, 1.0)
        ax.axhline(U, zorder=5, **st)
        if labelled:
            # below its line where the undeflected flap's label sits just above it
            below = yr is not None and abs(yr[-1] - U) < 0.1 * ytop
            ax.annotate(
                label,
                (1.0, U),
                xycoords=("axes fraction", "data"),
                xytext=(-2, -3 if below else 3),
                textcoords="offset points",
                ha="right",
                va="top" if below else "bottom",
                fontsize="small",
                color=st["color"],
            )


def _panel_frame(ax, result, cfg, colour, par, scale, x, ytop):
    """Colour tab, title, reference value, context and limits of one panel; returns
    whether the lag axis (with its break) was drawn."""
    from matplotlib.lines import Line2D

    tab = Line2D(
        [0.0, 0.06], [1.035, 1.035], transform=ax.transAxes, color=colour, lw=6, clip_on=False
    )
    ax.add_line(tab)
    ax.set_title(config_label(cfg, result.labels), loc="left", x=0.08)
    ref = result.reference.get(par)
    if ref is not None:
        ax.axvline(ref * (1.0 if scale is None else float(scale)), zorder=1, **REFERENCE_VALUE)
    mark_context(ax, "y", ytop)
    ax.set_ylim(0, ytop)
    lag = _lag_axis(ax, par, scale)
    if not lag:
        ax.set_xlim(x.min(), x.max())
    ax.grid(alpha=0.3)
    return lag


def _reference_handles(result, par, sc, flap_limit):
    """Legend entries of the reference lines (and of the undeflected flap's limit)."""
    refs = []
    if flap_limit:
        refs.append(proxy("undeflected flap (its limit)", color=CONFIG_COLOURS["flap"], lw=1.0))
    for label, U in result.lines.items():
        refs.append(proxy(f"{label} ({U:.1f} m/s)", **_reference_style(label, 1.0)))
    ref = result.reference.get(par)
    if ref is not None:
        refs.append(proxy(f"reference section ({_fmt_ref(par, ref, sc)})", **REFERENCE_VALUE))
    return refs


def _label_panels(axes, n, result, par, scale):
    """Axis labels of the outer panels (and of those above the hidden ones)."""
    nrows, ncols = axes.shape
    for ax in axes[-1, :]:
        if ax.get_visible():
            ax.set_xlabel(axis_label(result, par, scale))
    for ax in axes[:, 0]:
        ax.set_ylabel(LABELS["U_limit"])
    # panels hidden in the last row: label the visible ones above them
    for i in range(n, nrows * ncols):
        above = axes.flat[i - ncols]
        above.xaxis.set_tick_params(labelbottom=True)
        above.set_xlabel(axis_label(result, par, scale))


def plot_stable_regions(
    result,
    configurations=None,
    parameter=None,
    scale=None,
    reference_configuration="flap",
    ncols=None,
    title=None,
    fig=None,
):
    """Small multiples of the stable speed ranges, one panel per configuration.

    Parameters
    ----------
    result : SweepResult
    configurations : sequence of str, optional
        The panels (default every configuration but the reference one).
    parameter : str, optional
        The x-axis parameter (default the first).
    scale : float, optional
        Multiplies the x values; ``1000`` for ``t_half`` plots milliseconds on a
        symmetric-log axis (linear below 1 ms).
    reference_configuration : str
        Drawn as a black reference line in every panel when it is in the sweep (else the
        ``result.lines`` entry of the same label is used).
    ncols : int, optional
    title : str, optional
        Figure title (default ``result.title``).
    fig : matplotlib Figure, optional

    Returns
    -------
    axes : ndarray of matplotlib axes
    """
    with rc_context():
        par = parameter or result.parameters[0]
        ipar = result.parameters.index(par)
        all_cfgs = list(result.configurations)
        cfgs = list(configurations or [c for c in all_cfgs if c != reference_configuration])
        n = len(cfgs)
        fig, axes, holder = _panel_grid(fig, n, ncols)
        sc = 1.0 if scale is None else float(scale)
        U_min = result.U_range[0]
        ytop = _top(result, all_cfgs, ipar, result.lines.values())
        used = set()
        ref_pts = (
            _points(result, reference_configuration, ipar)
            if reference_configuration in all_cfgs
            else []
        )
        for i, (ax, cfg) in enumerate(zip(axes.flat, cfgs)):
            pts = _points(result, cfg, ipar)
            x = np.array([p.values[ipar] for p in pts]) * sc
            colour = config_style(cfg, i)["color"]
            _regions(ax, x, pts, colour, U_min, ytop, used)
            _panel_references(ax, result, ref_pts, ipar, sc, ytop, labelled=i == 0)
            if _panel_frame(ax, result, cfg, colour, par, scale, x, ytop):
                used.add("break")
        _label_panels(axes, n, result, par, scale)
        handles = _legend_handles(used, _reference_handles(result, par, sc, bool(ref_pts)))
        if holder is not None:  # the empty panel holds the legend
            holder.legend(handles=handles, loc="center", frameon=False, fontsize="small")
        else:
            fig.legend(
                handles=handles,
                loc="outside lower center",
                ncol=min(3, len(handles)),
                frameon=False,
            )
        fig.suptitle(title if title is not None else result.title, fontsize="large")
        fig._aeroservo_legend_handles = handles
    return axes


def _fmt_ref(par, ref, sc):
    if par == "t_half":
        return rf"$t_{{1/2}}$ = {ref * sc:g}" + (" ms" if sc == 1000.0 else " s")
    if par == "omega_ratio":
        return rf"$\omega_{{fl}}/\omega_\alpha$ = {ref:g}"
    return f"{par} = {ref * sc:g}"


def _mode_changes(pts):
    """Indices ``j`` where the mode of the first interval's upper crossing changes between
    points ``j-1`` and ``j``, with the modes before and after."""
    modes = []
    for p in pts:
        iv = p.stable_intervals[0] if p.stable_intervals else None
        modes.append(iv.upper.mode if iv is not None and iv.upper is not None else None)
    out = []
    for j in range(1, len(modes)):
        if modes[j] and modes[j - 1] and modes[j] != modes[j - 1]:
            out.append((j, modes[j - 1], modes[j]))
    return out


def _combos(result, cfg, ipar):
    """The values of the other parameters at which ``cfg`` was swept, sorted."""
    pts = [p for p in result.points if p.configuration == cfg]
    return sorted({tuple(v for i, v in enumerate(p.values) if i != ipar) for p in pts})


def _draw_limit(ax, x, pts, st, label, U_end, bands, marked):
    """The lowest stable interval's ends (lines; the band between shaded), further
    intervals (bars) and values with no stable speed (``×``); returns the upper ends."""
    hi = np.array([p.upper_limit for p in pts])
    lo = np.array([p.lower_limit for p in pts])
    top = np.array([bool(p.stable_intervals) and p.stable_intervals[0].upper is None for p in pts])
    hi = np.where(top, U_end, hi)
    ax.plot(x, hi, label=label, lw=1.8, **st, **_SAMPLE)
    if np.isfinite(lo).any():
        ax.plot(x, lo, lw=1.0, **st, **_SAMPLE)
        marked.add("lower")
        if bands:
            ok = np.isfinite(lo) & np.isfinite(hi)
            ax.fill_between(x, lo, hi, where=ok, color=st["color"], alpha=0.15, lw=0)
    if bands:
        for p, xv in zip(pts, x):
            for iv in p.stable_intervals[1:]:
                ax.plot([xv, xv], [iv.lo, iv.hi], color=st["color"], **_FURTHER)
                marked.add("second")
    never = np.array([not p.stable_intervals for p in pts])
    if never.any():
        ax.plot(x[never], np.zeros(never.sum()), color=st["color"], clip_on=False, **_NEVER)
        marked.add("never")
    return hi


def _draw_mode_changes(ax, x, hi, pts, colour, annotate, marked):
    """``◆`` between the samples where the flutter crossing's mode changes."""
    for j, before, after in _mode_changes(pts):
        xm = 0.5 * (x[j - 1] + x[j])
        ym = 0.5 * (hi[j - 1] + hi[j])
        ax.plot([xm], [ym], color=colour, **_MODE_CHANGE)
        marked.add("mode")
        if annotate:
            ax.annotate(
                f"{before} mode → {after} mode",
                (xm, ym),
                xytext=(12, 14),
                textcoords="offset points",
                fontsize="small",
                arrowprops=dict(arrowstyle="-", color="0.4", lw=0.7),
            )


def _draw_configuration(ax, result, cfg, style, ipar, sc, quantity, bands, mode_changes, first):
    """Every curve of one configuration (one per value of the other parameters)."""
    others = [p for p in result.parameters if p != result.parameters[ipar]]
    marked = set()
    for n_c, combo in enumerate(_combos(result, cfg, ipar)):
        pts = _points(result, cfg, ipar, combo)
        x = np.array([p.values[ipar] for p in pts]) * sc
        label = config_label(cfg, result.labels)
        if others:
            label += " (" + ", ".join(f"{o} = {v:g}" for o, v in zip(others, combo)) + ")"
        st = dict(style)
        if n_c:
            st["alpha"] = max(0.3, 1.0 - 0.2 * n_c)
        if quantity != "limit":
            y = np.array([getattr(p.first(quantity), "U", np.nan) for p in pts], float)
            ax.plot(x, y, label=label, lw=1.8, **st)
            continue
        hi = _draw_limit(ax, x, pts, st, label, result.U_range[1], bands, marked)
        if mode_changes:
            _draw_mode_changes(ax, x, hi, pts, st["color"], first, marked)
    return marked


def _sweep_references(ax, result, par, sc):
    """The lines of ``result.lines`` and the reference section's value, labelled."""
    for label, U in result.lines.items():
        ax.axhline(U, label=f"{label} ({U:.1f} m/s)", **_reference_style(label, 1.2))
    ref = result.reference.get(par)
    if ref is not None:
        label = f"reference section ({_fmt_ref(par, ref, sc)})"
        ax.axvline(ref * sc, label=label, **REFERENCE_VALUE)


def _sweep_axes(ax, result, par, scale, top):
    """The parameter axis (a lag axis in ms where asked) and the speed axis up to ``top``."""
    _lag_axis(ax, par, scale)
    ax.set_xlabel(axis_label(result, par, scale))
    ax.set_ylim(0, top)


def _marked_handles(marked):
    """Legend entries of the marks :func:`_draw_limit` and :func:`_draw_mode_changes` drew."""
    h = []
    if "lower" in marked:
        text = "lower end of a stable interval (thin), band between shaded"
        h.append(proxy(text, color="0.3", lw=1.0))
    if "second" in marked:
        text = "a further stable interval (one bar per sampled value)"
        h.append(proxy(text, color="0.3", **_FURTHER))
    if "never" in marked:
        h.append(proxy(_NEVER_LABEL, color="0.3", **_NEVER))
    if "mode" in marked:
        h.append(proxy("the flutter mode changes", color="0.3", **_MODE_CHANGE))
    return h


def _sweep_legend(ax, marked, quantity):
    """The legend of :func:`plot_sweep`, below the axes."""
    h, _ = ax.get_legend_handles_labels()
    h = h + _marked_handles(marked) + [proxy(_SAMPLE_LABEL, color="0.3", **_DOTS)]
    if quantity == "limit":
        h += context_handles()
    legend_outside(ax, handles=h, side="below", ncol=2)


def _checked_parameter(result, parameter, quantity):
    """The x-axis parameter of :func:`plot_sweep`, its arguments checked."""
    if quantity not in _QUANTITY_NAMES:
        raise ValueError(f"quantity={quantity!r}: choose 'limit', 'divergence' or 'flutter'")
    par = parameter or result.parameters[0]
    if par not in result.parameters:
        raise ValueError(f"parameter {par!r} not in the sweep {result.parameters}")
    return par


_QUANTITY_NAMES = {
    "limit": "stability limit",
    "divergence": "divergence speed",
    "flutter": "flutter onset",
}


def plot_sweep(
    result,
    ax=None,
    parameter=None,
    configurations=None,
    quantity="limit",
    bands=True,
    legend=True,
    scale=None,
    styles=None,
    panels=False,
    mode_changes=True,
    title=None,
    fig=None,
):
    """Limit speed against a parameter, one curve per configuration (paper Fig. 5).

    Parameters
    ----------
    result : SweepResult
    ax : matplotlib axes, optional
    parameter : str, optional
        The x-axis parameter (default the first); for a grid, the other parameters give one
        curve per value.
    configurations : sequence of str, optional
        Which configurations to draw (default all).
    quantity : {'limit', 'divergence', 'flutter'}
        ``'limit'``: upper end of the lowest stable interval (line), its lower end when the
        configuration is stable only above a speed (thin line of the same colour and
        style), further stable intervals as bars; values with no stable speed marked ``×``
        on the axis.  ``'divergence'`` / ``'flutter'``: the first onset of that kind.
    bands : bool
        Draw the further stable intervals.
    scale : float, optional
        Multiply the x values (``1000`` plots ``t½`` in ms on a symmetric-log axis).
    styles : dict, optional
        ``{configuration: matplotlib line keywords}`` overriding the package style.
    panels : bool
        Draw small multiples instead (:func:`plot_stable_regions`; ``ax`` is ignored).
    mode_changes : bool
        Mark where the mode of the flutter crossing changes (``◆``, annotated).
    title : str, optional
        Default ``result.title``.
    fig : matplotlib Figure, optional
        The figure of the panels (with ``panels``).
    legend : bool
        Draw the legend.


    Returns
    -------
    ax (or, with ``panels``, the array of axes)
    """
    import matplotlib.pyplot as plt

    par = _checked_parameter(result, parameter, quantity)
    if panels:
        return plot_stable_regions(result, configurations, par, scale, title=title, fig=fig)
    with rc_context():
        if ax is None:
            _, ax = plt.subplots(figsize=(7.5, 4.8), layout="constrained")
        ipar = result.parameters.index(par)
        cfgs = list(configurations or result.configurations)
        sc = 1.0 if scale is None else float(scale)
        marked = set()
        for n_cfg, cfg in enumerate(cfgs):
            style = config_style(cfg, n_cfg)
            style.update((styles or {}).get(cfg, {}))
            args = (ipar, sc, quantity, bands, mode_changes, cfg == cfgs[0])
            marked |= _draw_configuration(ax, result, cfg, style, *args)
        _sweep_references(ax, result, par, sc)
        _sweep_axes(ax, result, par, scale, _top(result, cfgs, ipar, result.lines.values()))
        ax.set_ylabel(rf"{_QUANTITY_NAMES[quantity]} $U_0$ [m/s]")
        ax.set_title(title if title is not None else result.title)
        if quantity == "limit":
            mark_context(ax, "y")
        if legend:
            _sweep_legend(ax, marked, quantity)
        ax.grid(alpha=0.3)
    return ax


_REVERSAL = dict(color="0.2", ls=(0, (1, 1.5)), lw=1.4)
_RIGID_DIVERGENCE = dict(color="0.2", ls=(0, (6, 2, 1, 2)), lw=1.2)
_DIVERGENCE_MARK = dict(marker="D", mec="k", ls="none", ms=8)


def _divergence_curves(ax, result):
    """The first ``det A = 0`` speed of every configuration against ``ω_fl/ω_α``."""
    sw = result.sweep
    for cfg in sw.configurations:
        st = config_style(cfg)
        lw = 1.8
        if cfg == "aoa_le":  # coincides with aoa_34: drawn wide underneath
            lw, st["alpha"] = 5.0, 0.6
        if cfg == "aoa_34":
            st["ls"] = (0, (4, 2))
        ax.plot(
            sw.values(cfg), result.divergence(cfg), lw=lw, label=config_label(cfg, sw.labels), **st
        )
    if "aoa_le" in sw.configurations and "aoa_34" in sw.configurations:
        x = sw.values("aoa_34")
        y = result.divergence("aoa_34")
        j = int(np.argmin(np.abs(x - 3.0)))
        ax.annotate(
            "both AoA sensors: the same divergence",
            (x[j], y[j]),
            xytext=(20, 30),
            textcoords="offset points",
            fontsize="small",
            arrowprops=dict(arrowstyle="->", color="0.3", lw=0.8),
        )


def _divergence_panel(ax, result):
    """The left panel (:func:`_divergence_curves` and the closed-form speeds); returns
    the speed axis' top, shared with the right panel."""
    rev, sdiv = result.reversal, result.static_divergence
    _divergence_curves(ax, result)
    ax.axhline(rev, **_REVERSAL)
    ax.axhline(sdiv, **_RIGID_DIVERGENCE)
    for text, U, dy in (
        (f"control reversal {rev:.1f} m/s", rev, -12),
        (f"static divergence, rigid section {sdiv:.1f} m/s", sdiv, 4),
    ):
        ax.annotate(
            text,
            (1.0, U),
            xycoords=("axes fraction", "data"),
            xytext=(-4, dy),
            textcoords="offset points",
            ha="right",
            fontsize="small",
        )
    ax.axvline(result.omega_ratio, **REFERENCE_VALUE)
    ax.set_xlabel(LABELS["omega_ratio"])
    ax.set_ylabel(r"divergence speed ($\det A = 0$) $U_0$ [m/s]")
    cfgs = result.sweep.configurations
    highest = max(sdiv, np.nanmax([np.nanmax(result.divergence(c)) for c in cfgs]))
    top = 20.0 * np.ceil(1.1 * highest / 20.0)
    ax.set_ylim(0, top)
    ax.legend(loc="lower left", ncol=2)
    ax.set_title("Divergence speed against the flap stiffness")
    return top


def _stable_bars(bx, result, top):
    """The right panel's floating bars (narrow ones labelled) and divergence marks."""
    sw = result.sweep
    rows = result.rows()
    for i, r in enumerate(rows):
        cfg = r["configuration"]
        colour = config_style(cfg)["color"]
        p = sw.point(cfg, omega_ratio=result.omega_ratio)
        spans = []
        for iv in p.stable_intervals:
            lo = iv.lo if iv.lower is not None else 0.0
            hi = iv.hi if iv.upper is not None else sw.U_range[1]
            spans.append((lo, hi - lo))
        bx.broken_barh(spans, (i - 0.3, 0.6), color=colour, alpha=0.85)
        for lo, w in spans:
            if w < 0.02 * top:  # a narrow interval: label it so it is not missed
                bx.annotate(
                    f"{lo:.1f}-{lo + w:.1f}",
                    (lo + w, i),
                    xytext=(4, 0),
                    textcoords="offset points",
                    va="center",
                    fontsize="small",
                )
        if np.isfinite(r["det_A_zero"]):
            bx.plot([r["det_A_zero"]], [i], color=colour, zorder=5, **_DIVERGENCE_MARK)
    return [config_label(r["configuration"], sw.labels) for r in rows]


def _stable_bars_panel(bx, result, top):
    """The right panel: :func:`_stable_bars`, the closed-form speeds and the legend."""
    from matplotlib.patches import Patch

    rev, sdiv = result.reversal, result.static_divergence
    names = _stable_bars(bx, result, top)
    bx.axvline(rev, **_REVERSAL)
    bx.axvline(sdiv, **_RIGID_DIVERGENCE)
    bx.set_yticks(np.arange(len(names)), names)
    bx.set_ylim(len(names) - 0.5, -0.5)
    bx.set_xlim(0, top)
    bx.set_xlabel(LABELS["U0"])
    bx.set_title(rf"Stable speeds at $\omega_{{fl}}/\omega_\alpha$ = {result.omega_ratio:g}")
    bx.grid(axis="y", alpha=0)
    handles = [
        Patch(color="0.5", alpha=0.85, label="stable speed interval"),
        proxy(r"divergence ($\det A = 0$)", color="0.5", **_DIVERGENCE_MARK),
        proxy(f"control reversal ({rev:.1f} m/s)", **_REVERSAL),
        proxy(f"static divergence, rigid ({sdiv:.1f} m/s)", **_RIGID_DIVERGENCE),
    ]
    bx.legend(
        handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2, frameon=False
    )


def plot_divergence_reversal(result, axes=None, fig=None):
    """Divergence speed against ``ω_fl/ω_α`` and the stable intervals at the reference ratio.

    Left: the first ``det A = 0`` speed of every configuration against ``ω_fl/ω_α``, with
    the closed-form control reversal and rigid-section divergence speeds
    (docs/theory.md §5).  Right: at ``result.omega_ratio``, each stable speed interval as
    a floating bar, the divergence speed ``◆``, and the same two closed-form speeds.

    Parameters
    ----------
    result : DivergenceReversal
    axes : pair of matplotlib axes, optional
    fig : matplotlib Figure, optional
        Used when ``axes`` is not given.

    Returns
    -------
    axes : ndarray of two matplotlib axes
    """
    import matplotlib.pyplot as plt

    with rc_context():
        if axes is None:
            if fig is None:
                fig = plt.figure(layout="constrained")
            fig.set_size_inches(13.0, 5.4)
            axes = fig.subplots(1, 2, gridspec_kw=dict(width_ratios=(1.25, 1)))
        ax, bx = axes
        top = _divergence_panel(ax, result)
        _stable_bars_panel(bx, result, top)
    return np.asarray(axes)
