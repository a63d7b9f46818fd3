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
    mark_clipped,
    mode_label,
    mode_style,
    rc_context,
)

__all__ = ["plot_stability", "plot_stability_grid", "MODE_COLOURS", "DAMPING_LIMITS"]

#: Colour of each mode (kept for old callers; modes are a grey-blue scale plus line style).
MODE_COLOURS = {k: v["color"] for k, v in MODE_STYLES.items()}

#: Damping-ratio axis of the V-g diagrams; curves beyond it are marked on its edge.
DAMPING_LIMITS = (-0.1, 0.3)

_STABLE = dict(color="#56B4E9", alpha=0.12, lw=0)


def _axes(axes, n):
    import matplotlib.pyplot as plt

    if axes is None:
        _, axes = plt.subplots(n, 1, sharex=True, figsize=(7, 2.6 * n + 0.8), layout="constrained")
    return np.atleast_1d(axes)


def _branch_mode(modes_j):
    """The mode a branch is labelled by: its most frequent dominant DOF over the sweep."""
    vals, counts = np.unique(np.asarray(modes_j, dtype=str), return_counts=True)
    return str(vals[np.argmax(counts)])


def _draw(result, ax_f, ax_d, hide_wake, annotate):
    """Draw one result; returns (set of modes drawn, set of marks drawn)."""
    U, lam, modes = result.U, result.eigenvalues, result.modes
    drawn, marks = set(), set()
    lo, hi = DAMPING_LIMITS
    for j in range(lam.shape[1]):
        branch = lam[:, j]
        if np.all(branch.imag < -1e-9 * (np.abs(branch) + 1)):
            continue  # conjugates drawn once
        if hide_wake and np.all(modes[:, j] == "wake") and np.all(np.abs(branch.imag) < 1e-6):
            continue
        mode = _branch_mode(modes[:, j])
        st = mode_style(mode)
        drawn.add(mode)
        with np.errstate(invalid="ignore", divide="ignore"):
            ax_f.plot(U, np.abs(branch.imag) / (2 * np.pi), lw=1.4, **st)
            zeta = -branch.real / np.abs(branch)
            ax_d.plot(U, zeta, lw=1.4, **st)
        if mark_clipped(ax_d, U, zeta, lo, hi, st["color"]):
            marks.add("clipped")
    for iv in result.stable_intervals:
        for ax in (ax_f, ax_d):
            ax.axvspan(iv.lo, iv.hi, **_STABLE)
        marks.add("stable")
    for c in result.crossings:
        m = CROSSING_MARKERS.get(c.kind, "o")
        filled = c.direction > 0
        kw = dict(color="k", mfc="k" if filled else "w", ms=7, zorder=6, clip_on=False)
        ax_d.plot([c.U], [0.0], m, **kw)
        ax_f.plot([c.U], [c.frequency_hz], m, **kw)
        for ax in (ax_f, ax_d):
            ax.axvline(c.U, color="0.4", lw=0.6, ls=(0, (3, 3)), zorder=1)
        marks.add((c.kind, filled))
        if annotate:
            ax_d.annotate(
                f"{c.U:.1f}",
                (c.U, 0.0),
                xytext=(0, 7),
                textcoords="offset points",
                fontsize="small",
                rotation=90,
                ha="center",
                va="bottom",
            )
    ax_d.axhline(0.0, color="k", lw=0.6)
    ax_d.set_ylim(lo, hi)
    ax_f.set_ylim(bottom=0)
    return drawn, marks


def _handles(drawn, marks):
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    h = []
    for mode in MODE_STYLES:
        if mode in drawn:
            h.append(Line2D([], [], lw=1.4, label=mode_label(mode), **mode_style(mode)))
    for mode in sorted(drawn - set(MODE_STYLES)):
        h.append(Line2D([], [], lw=1.4, label=mode_label(mode), **mode_style(mode)))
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
        h.append(Line2D([], [], ls="none", label="numbers: crossing speeds [m/s]"))
    if "clipped" in marks:
        lo, hi = DAMPING_LIMITS
        h.append(
            Line2D(
                [],
                [],
                marker="^",
                color="0.3",
                ls="none",
                ms=5,
                label=rf"$\zeta$ leaves the axis ({lo:g} to {hi:g})",
            )
        )
    return h


def plot_stability(result, axes=None, hide_wake=True, legend=True, annotate=True, title=None):
    """Frequency [Hz] and damping ratio of every mode against ``U0``, boundaries marked.

    Modes (the branch's most frequent dominant degree of freedom) are told apart by line
    style and a grey-blue scale; stable speeds are shaded; crossings are marked (flutter
    ``o``, divergence ``□``, ``det E = 0`` ``X``; filled where a mode becomes unstable,
    open where it recovers) and labelled with their speed; damping beyond the axis is
    marked with triangles on its edge.

    Parameters
    ----------
    result : StabilityResult
    axes : pair of matplotlib axes, optional
    hide_wake : bool
        Leave out branches that are real and wake-dominated at every speed.
    legend : bool
        Draw the legend on the frequency axes.
    annotate : bool
        Write the crossing speeds next to their markers.
    title : str, optional
        Default ``result.label``.

    Returns
    -------
    axes : ndarray of two matplotlib axes
    """
    with rc_context():
        own = axes is None
        if own:
            import matplotlib.pyplot as plt

            fig, axes = plt.subplots(2, 1, sharex=True, figsize=(10, 5.8), layout="constrained")
        ax_f, ax_d = _axes(axes, 2)
        drawn, marks = _draw(result, ax_f, ax_d, hide_wake, annotate)
        ax_f.set_ylabel(LABELS["freq_hz"])
        ax_d.set_ylabel(LABELS["damping"])
        ax_d.set_xlabel(LABELS["U0"])
        ax_f.set_title(title if title is not None else result.label)
        handles = _handles(drawn, marks)
        if legend and own:
            ax_f.figure.legend(handles=handles, loc="outside right upper", fontsize="small")
        elif legend:
            ax_f.legend(handles=handles, loc="upper left", fontsize="small", ncol=2, framealpha=0.9)
        ax_f.figure._aeroservo_legend_handles = handles
    return np.array([ax_f, ax_d])


def plot_stability_grid(results, labels=None, ncols=4, hide_wake=True, fig=None, title=None):
    """V-g diagrams of several results in a grid, one shared legend.

    Each configuration takes a frequency panel above a damping panel; rows share axes.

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


    Returns
    -------
    axes : ndarray, shape (2 * rows, ncols)
        Frequency axes on even rows, damping axes on odd rows.
    """
    results = list(results)
    labels = list(labels) if labels is not None else [r.label for r in results]
    n = len(results)
    ncols = max(1, min(ncols, n))
    nrows = int(np.ceil(n / ncols))
    with rc_context():
        # one configuration: the legend to the right (below, it would be wider than the panel)
        side = ncols == 1
        size = (3.6 * ncols + (3.6 if side else 0.6), 4.2 * nrows + (0.4 if side else 1.4))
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
        drawn, marks = set(), set()
        for i in range(nrows * ncols):
            r, c = divmod(i, ncols)
            ax_f, ax_d = axes[2 * r, c], axes[2 * r + 1, c]
            if i >= n:
                ax_f.set_visible(False)
                ax_d.set_visible(False)
                continue
            d, m = _draw(results[i], ax_f, ax_d, hide_wake, annotate=True)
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
        handles = _handles(drawn, marks)
        if side:
            fig.legend(handles=handles, loc="outside right upper", frameon=False)
        else:  # as many columns as fit the width (a label is about 2.5 in wide)
            ncol = max(1, min(4, len(handles), int(size[0] // 2.5)))
            fig.legend(handles=handles, loc="outside lower center", ncol=ncol, frameon=False)
        fig._aeroservo_legend_handles = handles
        if title:
            fig.suptitle(title)
    return axes
