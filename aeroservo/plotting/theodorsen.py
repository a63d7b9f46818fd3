"""Figures of the Theodorsen-Garrick reference: determinant roots and V-g diagrams."""

from __future__ import annotations

import math

from .style import MODE_STYLES, legend_outside

__all__ = ["plot_determinant_roots", "plot_vg"]


def plot_determinant_roots(result, ax=None):
    """``√X = ω_α/ω`` of the real roots of ``Re D`` and ``Im D`` against ``1/k``.

    Parameters
    ----------
    result : TheodorsenFlutterResult
        From :func:`aeroservo.paper.theodorsen.flutter`.
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.axes.Axes
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(constrained_layout=True)
    for roots, colour, part in (
        (result.sqrtX_re, "#0072B2", "Re"),
        (result.sqrtX_im, "#D55E00", "Im"),
    ):
        for j in range(roots.shape[1]):
            label = rf"roots of {part} $D$" if j == 0 else None
            ax.plot(result.inv_k, roots[:, j], ".", ms=1.5, color=colour, label=label)
    for i, p in enumerate(result.points):
        ax.plot(
            1.0 / p.k,
            math.sqrt(p.X),
            "ko",
            mfc="none",
            label="flutter (common root)" if i == 0 else None,
        )
        ax.annotate(
            rf"$U/(b\omega_\alpha)$ = {p.U_reduced:.4f}",
            (1.0 / p.k, math.sqrt(p.X)),
            textcoords="offset points",
            xytext=(5, 5),
            fontsize=8,
        )
    ax.set_xlabel(r"inverse reduced frequency $1/k$ [-]")
    ax.set_ylabel(r"$\sqrt{X} = \omega_\alpha/\omega$ [-]")
    ax.set_title(result.message, fontsize=8)
    legend_outside(ax)
    return ax


def plot_vg(result, axes=None):
    """V-g and V-ω diagrams of the k method, flutter onsets marked.

    Parameters
    ----------
    result : VgResult
        From :func:`aeroservo.paper.theodorsen.vg_method`.
    axes : pair of matplotlib axes, optional

    Returns
    -------
    pair of matplotlib axes
    """
    import matplotlib.pyplot as plt

    if axes is None:
        _, axes = plt.subplots(2, 1, sharex=True, constrained_layout=True)
    ax_g, ax_w = axes
    styles = list(MODE_STYLES.values())
    for j in range(result.V.shape[1]):
        st = styles[j % len(styles)]
        ax_g.plot(result.V[:, j], result.g[:, j], lw=1.4, label=f"mode {j + 1}", **st)
        ax_w.plot(result.V[:, j], result.omega_ratio[:, j], lw=1.4, **st)
    ax_g.axhline(result.section.g, color="k", lw=0.5, label="structural damping $g$")
    first = True
    for p, up in zip(result.points, result.onset):
        if up:
            ax_g.plot(
                p.U_reduced,
                result.section.g,
                "ko",
                mfc="none",
                label="flutter onset" if first else None,
            )
            ax_w.plot(p.U_reduced, p.omega_ratio, "ko", mfc="none")
            first = False
    ax_g.set_ylabel("required damping $g$ [-]")
    ax_w.set_ylabel(r"$\omega/\omega_\alpha$ [-]")
    ax_w.set_xlabel(r"reduced speed $U/(b\omega_\alpha)$ [-]")
    legend_outside(ax_g)
    return axes
