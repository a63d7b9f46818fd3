"""Frequency and damping of the modes against the flow speed (V-g diagrams).

:func:`plot_stability` draws one result on two axes; :func:`plot_stability_grid` draws
several (e.g. the paper's seven configurations) as a grid with one shared legend.
"""

from __future__ import annotations

import numpy as np

from .style import (
    BOUNDARY_NAMES,
    CROSSING_MARKERS,
    LABELS,
    MODE_STYLES,
    context_handles,
    mark_clipped,
    mark_context,
    mode_label,
    mode_style,
    rc_context,
)

__all__ = [
    "plot_stability",
    "plot_stability_grid",
    "branch_identity",
    "frequency_limits",
    "MODE_COLOURS",
    "DAMPING_LIMITS",
]

#: Colour of each mode (kept for old callers; a mode also has a marker and a line style).
MODE_COLOURS = {k: v["color"] for k, v in MODE_STYLES.items()}

#: Damping-ratio axis of the V-g diagrams; curves beyond it are marked on its edge.
DAMPING_LIMITS = (-0.1, 0.3)

_STABLE = dict(color="#56B4E9", alpha=0.12, lw=0)


def _axes(axes, n):
    import matplotlib.pyplot as plt

    if axes is None:
        _, axes = plt.subplots(n, 1, sharex=True, figsize=(7, 2.6 * n + 0.8), layout="constrained")
    return np.atleast_1d(axes)


def branch_identity(result, j):
    """The name of branch ``j``: its identity where it starts (the uncoupled mode it continues).

    The engine's :attr:`~aeroservo.analysis.continuation.results.ContinuationResult.branch_names`
    (the :attr:`Crossing.mode` of the branch's crossings), so a branch is named alike in the
    figures and the tables whether or not it crosses.  A result nothing named (empty
    ``branch_names``) gets the engine's own default: the branch's dominant group at the
    lowest value.

    Parameters
    ----------
    result : StabilityResult
    j : int
        Branch index (column of ``result.eigenvalues``).
    """
    names = getattr(result, "branch_names", ())
    if len(names):
        return str(names[j])
    return str(np.asarray(result.modes)[0, j])


def _markevery(n, j):
    """Every computed point when few, else every ``m``-th (offset per branch, so markers of
    crossing branches do not sit on top of each other); each marker is a computed point."""
    m = _marker_step(n)
    return (j % m, m) if m > 1 else None


def _marker_step(n):
    return max(1, int(np.ceil(n / 24)))


def frequency_limits(values, scale="log"):
    """Frequency axis limits [Hz] set by the bulk of the branches, not by a few outliers.

    The top is 1.25 times the largest 97th percentile of a branch (a real eigenvalue counting
    as zero; a spike of one branch over a few speeds, like the ``det E = 0`` singularity, is
    clipped and marked instead); on a
    log axis the bottom is a decade-friendly value below the smallest 3rd percentile.

    Parameters
    ----------
    values : sequence of array_like
        Positive frequencies of each drawn branch.
    scale : {'log', 'linear'}
    """
    tops, lows = [], []
    for f in values:
        f = np.nan_to_num(np.asarray(f, float), nan=0.0, posinf=0.0)  # real: no frequency
        if np.any(f > 0):
            tops.append(np.quantile(f, 0.97))
            lows.append(np.quantile(f[f > 0], 0.03))
    if not tops:
        return (0.1, 10.0) if scale == "log" else (0.0, 1.0)
    top = 1.25 * max(tops)
    if scale != "log":
        return 0.0, top
    low = max(min(lows) / 2, top / 1e3)
    return _nice_low(low), top


def _nice_low(x):
    """The largest 1-2-5 value not above ``x``."""
    e = 10.0 ** np.floor(np.log10(x))
    for m in (5, 2, 1):
        if m * e <= x:
            return m * e
    return e


def _draw(result, ax_f, ax_d, hide_wake, scale, annotate=True, context=True):
    """Draw one result; returns (set of modes drawn, set of marks drawn)."""
    U, lam = result.U, result.eigenvalues
    modes = np.asarray(result.modes)
    drawn, marks, freqs, lines = set(), set(), [], []
    lo, hi = DAMPING_LIMITS
    for j in range(lam.shape[1]):
        branch = lam[:, j]
        if np.all(branch.imag < -1e-9 * (np.abs(branch) + 1)):
            continue  # conjugates drawn once
        if hide_wake and np.all(modes[:, j] == "wake") and np.all(np.abs(branch.imag) < 1e-6):
            continue
        mode = branch_identity(result, j)
        st = mode_style(mode)
        drawn.add(mode)
        kw = dict(lw=1.3, ms=3.2, markevery=_markevery(len(U), j), **st)
        with np.errstate(invalid="ignore", divide="ignore"):
            f = np.abs(branch.imag) / (2 * np.pi)
            if scale == "log":
                f = np.where(f > 1e-9 * (np.abs(branch) + 1), f, np.nan)
            zeta = -branch.real / np.abs(branch)
            lines.append((f, st["color"]))
            freqs.append(f)
            ax_f.plot(U, f, **kw)
            ax_d.plot(U, zeta, **kw)
        if mark_clipped(ax_d, U, zeta, lo, hi, st["color"]):
            marks.add("clipped")
    f_lo, f_hi = frequency_limits(freqs, scale)
    for f, colour in lines:
        if mark_clipped(ax_f, U, f, -np.inf, f_hi, colour):
            marks.add("clipped f")
    for iv in result.stable_intervals:
        for ax in (ax_f, ax_d):
            ax.axvspan(iv.lo, iv.hi, **_STABLE)
        marks.add("stable")
    for c in result.crossings:
        m = CROSSING_MARKERS.get(c.kind, "o")
        filled = c.direction > 0
        kw = dict(color="k", mfc="k" if filled else "w", ms=7, zorder=6, clip_on=False)
        ax_d.plot([c.U], [0.0], m, **kw)
        if c.frequency_hz > 0 or scale != "log":
            ax_f.plot([c.U], [min(c.frequency_hz, f_hi)], m, **kw)
        else:  # zero frequency: on the bottom edge of the log axis
            ax_f.plot([c.U], [0.0], m, transform=ax_f.get_xaxis_transform(), **kw)
        for ax in (ax_f, ax_d):
            ax.axvline(c.U, color="0.4", lw=0.6, ls=(0, (3, 3)), zorder=1)
        marks.add((c.kind, filled))
    if annotate:
        _list_crossings(result, ax_d)
    if context and getattr(result, "parameter", "U") == "U":
        for ax in (ax_f, ax_d):
            mark_context(ax, "x")
        marks.add("context")
    ax_d.axhline(0.0, color="k", lw=0.6)
    ax_d.set_ylim(lo, hi)
    ax_d.set_xlim(U[0], U[-1])
    ax_f.set_yscale(scale)
    ax_f.set_ylim(f_lo, f_hi)
    return drawn, marks


def _list_crossings(result, ax):
    """The crossing speeds as a list beside the damping panel: the crossing's marker and its
    speed [m/s] in the colour of the branch that crosses."""
    cs = sorted(result.crossings, key=lambda c: c.U)
    if not cs:
        return
    ax.annotate(
        "$U_0$ [m/s]",
        (1.03, 1.0),
        xycoords="axes fraction",
        fontsize="small",
        va="top",
        ha="left",
        annotation_clip=False,
    )
    for i, c in enumerate(cs):
        y = 0.87 - 0.115 * i
        colour = _text_colour(mode_style(branch_identity(result, c.branch))["color"])
        filled = c.direction > 0
        ax.plot(
            [1.07],
            [y],
            CROSSING_MARKERS.get(c.kind, "o"),
            transform=ax.transAxes,
            color="k",
            mfc="k" if filled else "w",
            ms=5,
            clip_on=False,
        )
        ax.annotate(
            f"{c.U:.1f}",
            (1.12, y),
            xycoords="axes fraction",
            fontsize="small",
            va="center",
            ha="left",
            color=colour,
            fontweight="bold",
            annotation_clip=False,
        )


def _text_colour(colour):
    """``colour`` darkened enough to read as text on white (the pale wake grey)."""
    from matplotlib.colors import to_rgb

    rgb = np.array(to_rgb(colour))
    lum = rgb @ [0.2126, 0.7152, 0.0722]
    return tuple(rgb * min(1.0, 0.5 / lum)) if lum > 0.5 else tuple(rgb)


def _handles(drawn, marks, n_points=None):
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    h = []
    order = [m for m in MODE_STYLES if m in drawn] + sorted(drawn - set(MODE_STYLES))
    for mode in order:
        h.append(Line2D([], [], lw=1.3, ms=4, label=mode_label(mode), **mode_style(mode)))
    if n_points:
        m = _marker_step(n_points)
        text = "markers: computed speeds" + (f" (every {m}th of {n_points})" if m > 1 else "")
        h.append(Line2D([], [], ls="none", label=text))
    if "stable" in marks:
        h.append(Patch(label="stable speeds (every mode damped)", **_STABLE))
    for kind in ("flutter", "divergence", "singular"):
        for filled, verb in ((True, "a mode goes unstable"), (False, "a mode regains damping")):
            if (kind, filled) in marks:
                h.append(
                    Line2D(
                        [],
                        [],
                        marker=CROSSING_MARKERS[kind],
                        color="k",
                        mfc="k" if filled else "w",
                        ls="none",
                        ms=7,
                        label=f"{BOUNDARY_NAMES[kind]}: {verb}",
                    )
                )
    if any(isinstance(m, tuple) for m in marks):
        h.append(
            Line2D(
                [],
                [],
                ls="none",
                label="beside each panel: crossing speeds [m/s],\n"
                "in the colour of the mode that crosses",
            )
        )
    tri = dict(marker="^", color="0.3", ls="none", ms=5)
    if "clipped" in marks:
        lo, hi = DAMPING_LIMITS
        h.append(Line2D([], [], label=rf"$\zeta$ leaves the axis ({lo:g} to {hi:g})", **tri))
    if "clipped f" in marks:
        h.append(Line2D([], [], label="frequency above the axis (clipped)", **tri))
    if "context" in marks:
        h.extend(context_handles())
    return h


def plot_stability(
    result, axes=None, hide_wake=True, legend=True, annotate=True, title=None, freq_scale="log"
):
    """Frequency [Hz] and damping ratio of every mode against ``U0``, boundaries marked.

    Each branch is drawn in the hue, marker and line style of its identity where it starts
    (:func:`branch_identity`); markers sit on computed speeds; stable speeds are shaded;
    crossings are marked (flutter ``o``, divergence ``□``, ``det E = 0`` ``X``; filled where a
    mode becomes unstable, open where it recovers) and their speeds listed beside the damping
    panel; values beyond an axis (damping, or a frequency spike above the bulk of the
    branches, :func:`frequency_limits`) are marked with triangles on its edge.

    Parameters
    ----------
    result : StabilityResult
    axes : pair of matplotlib axes, optional
    hide_wake : bool
        Leave out branches that are real and wake-dominated at every speed.
    legend : bool
        Draw the legend (right of the axes, off the data).
    annotate : bool
        List the crossing speeds beside the damping panel.
    title : str, optional
        Default ``result.label``.
    freq_scale : {'log', 'linear'}
        Frequency axis; on a log axis real eigenvalues (zero frequency) are not drawn.

    Returns
    -------
    axes : ndarray of two matplotlib axes
    """
    if freq_scale not in ("log", "linear"):
        raise ValueError(f"freq_scale={freq_scale!r}: expected 'log' or 'linear'")
    with rc_context():
        own = axes is None
        if own:
            import matplotlib.pyplot as plt

            fig, axes = plt.subplots(2, 1, sharex=True, figsize=(10, 5.8), layout="constrained")
        ax_f, ax_d = _axes(axes, 2)
        drawn, marks = _draw(result, ax_f, ax_d, hide_wake, freq_scale, annotate)
        ax_f.set_ylabel(LABELS["freq_hz"])
        ax_d.set_ylabel(LABELS["damping"])
        ax_d.set_xlabel(LABELS["U0"])
        ax_f.set_title(title if title is not None else result.label)
        handles = _handles(drawn, marks, len(result.U))
        if legend and own:
            ax_f.figure.legend(handles=handles, loc="outside right upper", fontsize="small")
        elif legend:
            ax_f.legend(
                handles=handles, loc="upper left", bbox_to_anchor=(1.16, 1.0), fontsize="small"
            )
        ax_f.figure._aeroservo_legend_handles = handles
    return np.array([ax_f, ax_d])


def plot_stability_grid(
    results, labels=None, ncols=4, hide_wake=True, fig=None, title=None, freq_scale="log"
):
    """V-g diagrams of several results in a grid, one shared legend.

    Each configuration takes a frequency panel above a damping panel; rows share axes.  The
    legend goes in the first empty panel of the grid, else below it.

    Parameters
    ----------
    results : sequence of StabilityResult
    labels : sequence of str, optional
        Panel titles (default each result's ``label``).
    ncols : int
        Configurations per row.
    fig : matplotlib Figure or SubFigure, optional
        Drawn on (a Figure is sized to the grid; a SubFigure keeps its size).
    title : str, optional
    hide_wake : bool
        Leave out real wake branches.
    freq_scale : {'log', 'linear'}
        Frequency axes (see :func:`plot_stability`).

    Returns
    -------
    axes : ndarray, shape (2 * rows, ncols)
        Frequency axes on even rows, damping axes on odd rows.
    """
    if freq_scale not in ("log", "linear"):
        raise ValueError(f"freq_scale={freq_scale!r}: expected 'log' or 'linear'")
    results = list(results)
    labels = list(labels) if labels is not None else [r.label for r in results]
    n = len(results)
    ncols = max(1, min(ncols, n))
    nrows = int(np.ceil(n / ncols))
    with rc_context():
        side = ncols == 1
        size = (4.3 * ncols + (3.6 if side else 0.3), 4.2 * nrows + (0.4 if side else 1.4))
        spare = nrows * ncols > n
        if spare:
            size = (size[0], 4.2 * nrows + 0.4)
        if fig is None:  # pyplot only for a new figure (a given one may be pyplot-free)
            import matplotlib.pyplot as plt

            fig = plt.figure(figsize=size, layout="constrained")
        elif hasattr(fig, "set_size_inches"):  # a Figure; a SubFigure keeps its parent's
            fig.set_size_inches(*size)
        axes = fig.subplots(
            2 * nrows,
            ncols,
            sharex=True,
            squeeze=False,
            gridspec_kw=dict(height_ratios=[1, 1] * nrows),
        )
        drawn, marks, holder = set(), set(), None
        for i in range(nrows * ncols):
            r, c = divmod(i, ncols)
            ax_f, ax_d = axes[2 * r, c], axes[2 * r + 1, c]
            if i >= n:
                ax_f.set_visible(False)
                ax_d.set_visible(False)
                if holder is None:
                    gs = ax_f.get_subplotspec().get_gridspec()
                    holder = fig.add_subplot(gs[2 * r : 2 * r + 2, c])
                    holder.set_axis_off()
                continue
            d, m = _draw(results[i], ax_f, ax_d, hide_wake, freq_scale, True)
            drawn |= d
            marks |= m
            ax_f.set_title(labels[i])
            if c == 0:
                ax_f.set_ylabel(LABELS["freq_hz"])
                ax_d.set_ylabel(r"damping ratio $\zeta$ [-]")
            if r == nrows - 1 or i + ncols >= n:
                ax_d.set_xlabel(LABELS["U0"])
                ax_d.xaxis.set_tick_params(labelbottom=True)
        for row in range(2 * nrows):
            ys = [ax.get_ylim() for ax in axes[row] if ax.get_visible()]
            if ys:
                lim = (min(y[0] for y in ys), max(y[1] for y in ys))
                for ax in axes[row]:
                    ax.set_ylim(lim)
        handles = _handles(drawn, marks, len(results[0].U) if results else None)
        if holder is not None:
            holder.legend(handles=handles, loc="center", frameon=False, fontsize="small")
        elif side:
            fig.legend(handles=handles, loc="outside right upper", frameon=False)
        else:  # as many columns as fit the width (a label is up to 3.4 in wide)
            ncol = max(1, min(4, len(handles), int(size[0] // 3.4)))
            fig.legend(handles=handles, loc="outside lower center", ncol=ncol, frameon=False)
        fig._aeroservo_legend_handles = handles
        if title:
            fig.suptitle(title)
    return axes
