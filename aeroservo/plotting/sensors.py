"""Figure of the constant-pressure point (docs/theory.md §4.3, (T.38), (T.58))."""

from __future__ import annotations

import math

import numpy as np

from .style import legend_outside

__all__ = ["plot_constant_pressure"]


def plot_constant_pressure(result, axes=None):
    """Steady ``Δp`` per unit ``α`` and per unit ``β`` along the chord, the point marked.

    Top: ``Δp/(ρU0²)``; bottom: the same over the lift ``L/(ρU0² b)``, where the two curves
    cross at the constant-pressure point(s).

    Parameters
    ----------
    result : ConstantPressurePoint
    axes : pair of matplotlib axes, optional

    Returns
    -------
    axes : ndarray of two matplotlib axes
    """
    import matplotlib.pyplot as plt

    if axes is None:
        _, axes = plt.subplots(2, 1, figsize=(6.0, 5.5), sharex=True, constrained_layout=True)
    axes = np.asarray(axes).ravel()
    e = np.asarray(result.grid)
    a, b = np.asarray(result.dp_alpha), np.asarray(result.dp_beta)
    unit = result.unit
    axes[0].plot(e, a, color="C0", label="per unit α [rad] (left)")
    axes[0].set_ylabel("Δp / (ρU₀²) per unit α")
    twin = axes[0].twinx()
    twin.plot(e, b, color="C1", label=f"per unit β [{unit}] (right)")
    twin.set_ylabel("Δp / (ρU₀²) per unit β")
    for ax, y in ((axes[0], a), (twin, b)):
        t = max(np.nanpercentile(np.abs(y), 90), 1e-12)
        ax.set_ylim(-0.3 * t, 2.5 * t)
    h0, l0 = axes[0].get_legend_handles_labels()
    h1, l1 = twin.get_legend_handles_labels()
    legend_outside(axes[0], h0 + h1, l0 + l1)
    axes[1].plot(e, a / result.lift_alpha, label="per unit α")
    axes[1].plot(e, b / result.lift_beta, label="per unit β")
    axes[1].set_ylabel("Δp / (L/b)")
    axes[1].set_xlabel("chordwise position ε = x/b")
    for ax in axes:
        ax.axvline(result.eps_hp, color="0.6", lw=0.8, ls=":")
        ax.axhline(0.0, color="0.8", lw=0.6)
        ax.set_xlim(-1, 1)
    top = max(np.nanpercentile(np.abs(a / result.lift_alpha), 90), 1e-12)
    axes[1].set_ylim(-0.3 * top, 2.5 * top)
    for r in result.roots:
        val = 2 * math.sqrt((1 - r) / (1 + r)) / result.lift_alpha
        axes[1].plot([r], [val], "ko", ms=5)
        axes[1].annotate(
            f"ε = {r:.4f}", (r, val), textcoords="offset points", xytext=(6, 8), fontsize=9
        )
    axes[0].set_title("Static pressure jump; constant-pressure point marked")
    legend_outside(axes[1])
    return axes
