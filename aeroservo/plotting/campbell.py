"""Figures of beam modes and Campbell diagrams (docs/rotor.md).

Only matplotlib and numpy are imported (the plotting layer is a leaf).
"""

from __future__ import annotations

import numpy as np

from .style import OKABE_ITO, new_figure, rc_context

__all__ = ["plot_beam_modes", "plot_campbell", "KIND_COLOURS"]

#: One colour per kind of mode, the same in every figure of this module.
KIND_COLOURS = {
    "flap": OKABE_ITO["blue"],
    "edge": OKABE_ITO["vermillion"],
    "torsion": OKABE_ITO["bluish green"],
}
_LINESTYLES = ["-", "--", "-.", ":"]


def _kind(name):
    parts = name.split()
    return parts[1] if len(parts) > 1 and parts[1] in KIND_COLOURS else "other"


def _colour(name):
    return KIND_COLOURS.get(_kind(name), OKABE_ITO["grey"])


def _order(name):
    digits = "".join(ch for ch in name.split()[0] if ch.isdigit())
    return int(digits) if digits else 1


def plot_beam_modes(modes, ax=None, n_modes=None):
    """Mode shapes along the span: bending ``w`` (and ``v``) and twist ``θ`` of each mode.

    Parameters
    ----------
    modes : BeamModes
    ax : sequence of two matplotlib axes, optional
        Bending and twist axes.
    n_modes : int, optional
        The lowest modes drawn (default: up to 6).

    Returns
    -------
    ndarray of axes
    """
    n = min(len(modes.names), 6 if n_modes is None else int(n_modes))
    with rc_context():
        if ax is None:
            _, ax = new_figure(1, 2, figsize=(10, 4))
        ax_b, ax_t = ax
        r = modes.r
        for k in range(n):
            name = modes.names[k]
            col = _colour(name)
            ls = _LINESTYLES[(_order(name) - 1) % 4]
            lab = f"{name}, {modes.frequencies[k] / (2 * np.pi):.3g} Hz"
            edge = "v" in modes.shapes and _kind(name) == "edge"
            shape, mk = (modes.shapes["v"], "x") if edge else (modes.shapes["w"], ".")
            ax_b.plot(r, shape[:, k], color=col, ls=ls, marker=mk, ms=3, label=lab)
            ax_t.plot(r, modes.shapes["theta"][:, k], color=col, ls=ls, marker=".", ms=3)
        ax_b.set_xlabel(r"span $r$ [m]")
        ax_b.set_ylabel(r"bending $w$ (edge modes: $v$, $\times$) [m kg$^{-1/2}$]")
        ax_t.set_xlabel(r"span $r$ [m]")
        ax_t.set_ylabel(r"twist $\theta$ [rad kg$^{-1/2}$]")
        ax_b.set_title("Bending, mass-normalised")
        ax_t.set_title("Twist, mass-normalised")
        ax_b.figure.legend(
            *ax_b.get_legend_handles_labels(), loc="outside lower center", ncol=3, fontsize="small"
        )
    return ax


def plot_campbell(result, ax=None, per_rev=None, hz=True, damping=True):
    """Campbell diagram: frequencies (and damping ratios) of the named modes against Ω.

    Parameters
    ----------
    result : CampbellResult
    ax : axes or sequence of two axes, optional
        Frequency axes (and damping axes when ``damping``).
    per_rev : sequence of int, optional
        Per-revolution lines drawn (default: the result's).
    hz : bool
        Frequencies in Hz against rotor speed in rpm (else rad/s against rad/s).
    damping : bool
        Add the damping-ratio panel (only if the result has damping ratios).

    Returns
    -------
    ndarray of axes
    """
    Om = np.asarray(result.rotor_speed)
    zeta = getattr(result, "damping_ratio", None)
    two = damping and zeta is not None and np.any(np.isfinite(zeta) & (np.abs(zeta) > 0))
    with rc_context():
        if ax is None:
            _, ax = new_figure(1, 2 if two else 1, figsize=(10 if two else 6.5, 4.5))
        axes = np.atleast_1d(ax)
        x = Om * 30 / np.pi if hz else Om
        scale = 1 / (2 * np.pi) if hz else 1.0
        for k, name in enumerate(result.names):
            col = _colour(name)
            ls = _LINESTYLES[(_order(name) - 1) % 4]
            mk = "os^D"[(_order(name) - 1) % 4]  # the order by marker too: dense points hide ls
            kw = dict(color=col, ls=ls, marker=mk, ms=2.5, mfc="none", mew=0.7, label=name)
            axes[0].plot(x, result.frequencies[:, k] * scale, **kw)
            if two:
                axes[1].plot(x, 100 * zeta[:, k], **kw)
        for o in getattr(result, "onsets", ()) or ():
            xo = o["Omega"] * 30 / np.pi if hz else o["Omega"]
            axes[0].plot(xo, o["frequency"] * scale, "k*", ms=9, zorder=5)
            if two:
                axes[1].plot(xo, 0.0, "k*", ms=9, zorder=5)
        top = np.nanmax(result.frequencies) * scale * 1.05
        for p in result.per_rev if per_rev is None else per_rev:
            axes[0].plot(x, p * Om * scale, color="0.55", lw=0.8, ls=":")
            j = np.searchsorted(p * Om * scale, top)
            if j > 1:
                axes[0].annotate(
                    f"{p}P", (x[j - 1], p * Om[j - 1] * scale), color="0.4", fontsize="small"
                )
            else:
                axes[0].annotate(
                    f"{p}P", (x[-1], p * Om[-1] * scale), color="0.4", fontsize="small"
                )
        for name, val in result.markers.items():
            for a in axes:
                a.axvline(val * 30 / np.pi if hz else val, color="0.3", lw=0.9, ls="--")
            axes[0].annotate(
                name,
                (val * 30 / np.pi if hz else val, 0.98 * top),
                rotation=90,
                fontsize="small",
                ha="right",
                va="top",
                color="0.3",
            )
        axes[0].set_ylim(0, top)
        axes[0].set_xlabel(r"rotor speed $\Omega$ [rpm]" if hz else r"rotor speed $\Omega$ [rad/s]")
        axes[0].set_ylabel("frequency [Hz]" if hz else r"frequency $\omega$ [rad/s]")
        axes[0].set_title(f"Campbell diagram: {result.label}")
        axes[0].figure.legend(
            *axes[0].get_legend_handles_labels(),
            loc="outside lower center",
            ncol=min(len(result.names), 6),
            fontsize="small",
        )
        if two:
            axes[1].axhline(0, color="0.5", lw=0.7)
            axes[1].set_xlabel(axes[0].get_xlabel())
            axes[1].set_ylabel(r"damping ratio $\zeta$ [%]")
            axes[1].set_title("Damping")
    return axes
