"""The one catalogue of the model's output signals (docs/theory.md §8.2).

Every output of the plant and of the block assembly is named here once, with its unit and
how its row over the signal basis ``[q̈ | q̇ | q | z | β_ctrl | w_g | β_off]`` of
:meth:`aeroservo.model.descriptor.Model.rows` is obtained:

============== ================ ======================================================
name           unit             row
============== ================ ======================================================
``y, alpha``   m, rad           unit row of ``q``
``beta``       flap unit        unit row of ``q`` (``beta1, beta2, ..`` for several modes)
``*_dot``      unit/s           unit row of ``q̇``
``*_ddot``     unit/s²          unit row of ``q̈``
``L, M, GF``   N/m, N, N        rows of ``F`` (``GF1, GF2, ..``); per unit span
``w34, w_eff`` m/s              the downwash rows
``z1, z2, ..``  m/s              unit rows of the wake lag states (for state feedback)
``alpha_ctrl`` rad              :meth:`Model.aoa_row` at ``ε_ctrl``
``dp``         Pa               :meth:`Model.dp_row` at ``ε_p``
``beta_ctrl``  flap unit        unit row of ``β_ctrl`` (``beta_ctrl[j]`` for several)
============== ================ ======================================================

With several sensor points each one is also the output ``alpha_ctrl@<ε>`` / ``dp@<ε>``, its
``'.'`` written ``'_'`` (python-control signal names cannot contain a dot): ``dp@-0_8``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import plain

__all__ = [
    "Signal",
    "DEFAULT_EPS_CTRL",
    "DEFAULT_EPS_P",
    "point_name",
    "sensor_points",
    "vector_names",
    "catalogue",
    "output_rows",
]

#: Default sensor points when the model's controller does not fix them.
DEFAULT_EPS_CTRL = -2.0
DEFAULT_EPS_P = -0.8


@dataclass(frozen=True)
class Signal:
    """One output signal: its name, unit and kind (``'state'``, ``'load'``, ``'downwash'``,
    ``'sensor'``, ``'actuator'``)."""

    name: str
    unit: str
    kind: str


def point_name(signal, eps) -> str:
    """``'dp@-0_8'``: python-control signal names cannot contain ``'.'``.

    Parameters
    ----------
    signal : str
        Base signal name (``'dp'``, ``'alpha_ctrl'``).
    eps : float
        Sensor point (half chords from mid-chord).

    Returns
    -------
    str
        The signal name at the point.
    """
    return f"{signal}@{eps:g}".replace(".", "_")


def vector_names(base, n) -> list:
    """``[base]`` for one, ``[base[0], .., base[n-1]]`` (a python-control vector signal).

    Parameters
    ----------
    base : str
        Base signal name.
    n : int
        Number of elements (flap modes).

    Returns
    -------
    list of str
    """
    return [base] if n == 1 else [f"{base}[{j}]" for j in range(n)]


def _points(value, default, what):
    """Sensor points as a tuple of floats; ``value`` a float, a sequence or None."""
    if value is None:
        return (float(default),)
    pts = tuple(float(v) for v in np.atleast_1d(np.asarray(value, dtype=float)))
    if not pts or not all(math.isfinite(p) for p in pts):
        raise ValueError(f"{what}={plain(value)} must be a finite number or a sequence of them")
    return pts


def sensor_points(model, eps_ctrl=None, eps_p=None):
    """``(eps_ctrl points, eps_p points)``; defaults: the model controller's, else -2, -0.8.

    Parameters
    ----------
    model : Model
        Its controllers (if any) set the default points.
    eps_ctrl, eps_p : float or sequence of float, optional
        Angle-of-attack and pressure sensor points (half chords from mid-chord).

    Returns
    -------
    tuple of tuple of float
        The angle-of-attack points and the pressure points.
    """
    d_ctrl, d_p = DEFAULT_EPS_CTRL, DEFAULT_EPS_P
    for c in model.controllers:
        d_ctrl = getattr(c, "eps_ctrl", d_ctrl)
        d_p = getattr(c, "eps_p", d_p)
    return _points(eps_ctrl, d_ctrl, "eps_ctrl"), _points(eps_p, d_p, "eps_p")


def catalogue(model, eps_ctrl=None, eps_p=None) -> tuple:
    """The plant's output :class:`Signal` s in order (see the module table).

    Parameters
    ----------
    model : Model
        The section model with a flap.
    eps_ctrl, eps_p : float or sequence of float, optional
        Angle-of-attack and pressure sensor points (half chords from mid-chord); several
        points add ``alpha_ctrl@ε`` / ``dp@ε`` signals.

    Returns
    -------
    tuple of Signal
        Name, unit and kind of each output.
    """

    pc, pp = sensor_points(model, eps_ctrl, eps_p)
    units = {"y": "m", "alpha": "rad"}
    for j, name in enumerate(model.flap_names):
        units[name] = model.flaps[j].shape.unit
    dofs = model.dof_names
    out = [Signal(d, units[d], "state") for d in dofs]
    out += [Signal(f"{d}_dot", f"{units[d]}/s", "state") for d in dofs]
    out += [Signal(f"{d}_ddot", f"{units[d]}/s^2", "state") for d in dofs]
    gf = ["GF"] if model.nf == 1 else [f"GF{j + 1}" for j in range(model.nf)]
    out += [Signal("L", "N/m", "load"), Signal("M", "N", "load")]
    out += [Signal(g, "N", "load") for g in gf]
    out += [Signal("w34", "m/s", "downwash"), Signal("w_eff", "m/s", "downwash")]
    out += [Signal(f"z{i + 1}", "m/s", "wake") for i in range(model.nz)]
    for base, pts, unit in (("alpha_ctrl", pc, "rad"), ("dp", pp, "Pa")):
        out.append(Signal(base, unit, "sensor"))
        if len(pts) > 1:
            out += [Signal(point_name(base, e), unit, "sensor") for e in pts]
    out += [
        Signal(n, units[model.flap_names[0]], "actuator")
        for n in vector_names("beta_ctrl", model.nf)
    ]
    return tuple(out)


def output_rows(model, U, eps_ctrl=None, eps_p=None) -> dict:
    """Every output of :func:`catalogue` as a row over the signal basis, for speeds ``U``.

    Parameters
    ----------
    model : Model
        With a flap; its controller (if any) only sets the default sensor points.
    U : array_like, shape (k,)
        Flow speeds [m/s].
    eps_ctrl, eps_p : float or sequence of float, optional
        Angle-of-attack and pressure sensor points (half chords from mid-chord); the first
        point gives ``alpha_ctrl`` / ``dp``.

    Returns
    -------
    dict
        ``{name: ndarray (k, basis.size)}`` in catalogue order.
    """
    pc_ctrl, pc_p = sensor_points(model, eps_ctrl, eps_p)
    m0 = model if model.controller is None else model.replace(controller=None)
    points = {"alpha_ctrl": pc_ctrl[0], "dp": pc_p[0]}
    points.update({point_name("alpha_ctrl", e): e for e in pc_ctrl})
    points.update({point_name("dp", e): e for e in pc_p})
    names = [s.name for s in catalogue(m0, pc_ctrl, pc_p)]
    R = m0.signal_rows(U, names, points)
    return {name: R[:, i] for i, name in enumerate(names)}


def controller_sensors(model) -> dict:
    """The controllers' sensor points and their closed-loop signal names.

    One point of a kind keeps the plain name (``alpha_ctrl``, ``dp``); several points are
    ``alpha_ctrl@<ε>``, ``dp@<ε>`` (:func:`point_name`), as in the block assembly.

    Parameters
    ----------
    model : Model
        Its controllers set the points.

    Returns
    -------
    dict
        ``{(signal, ε): name}`` with ``signal`` ``'alpha_ctrl'`` or ``'dp'``.
    """
    out = {}
    for signal, field in (("alpha_ctrl", "eps_ctrl"), ("dp", "eps_p")):
        pts = []
        for c in model.controllers:
            if signal in c.signals and float(getattr(c, field)) not in pts:
                pts.append(float(getattr(c, field)))
        for e in pts:
            out[(signal, e)] = signal if len(pts) == 1 else point_name(signal, e)
    return out


def closed_loop_names(model) -> tuple:
    """The outputs of the model's closed loop, in order: displacements, velocities,
    accelerations, loads, downwashes, wake states, the controllers' sensors, ``beta_set``
    (with a controller) and ``beta_ctrl`` (with a flap), the outputs of the block assembly.

    Parameters
    ----------
    model : Model
        The section model, with or without flap modes and controllers.

    Returns
    -------
    tuple of str
    """
    dofs = model.dof_names
    names = list(dofs) + [f"{d}_dot" for d in dofs] + [f"{d}_ddot" for d in dofs]
    gf = ["GF"] if model.nf == 1 else [f"GF{j + 1}" for j in range(model.nf)]
    names += ["L", "M"] + gf + ["w34", "w_eff"]
    names += [f"z{i + 1}" for i in range(model.nz)]
    names += list(controller_sensors(model).values())
    if model.controllers:
        names += vector_names("beta_set", model.nf)
    if model.flap is not None:
        names += vector_names("beta_ctrl", model.nf)
    return tuple(names)
