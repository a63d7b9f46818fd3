"""python-control blocks of the model and their interconnection (docs/theory.md §8).

At one flow speed ``U0`` each part of the model is a ``control.StateSpace`` with named
signals, sliced out of the same signal rows as the descriptor form
(:meth:`aeroservo.model.descriptor.Model.rows`):

============== ======================================= ==============================
block          inputs                                  outputs
============== ======================================= ==============================
kinematics     y_ddot, alpha_ddot, beta_ddot           y, alpha, beta, *_dot
structure      y.., y_dot.., L_r, M_r, GF_r, beta_ctrl y_ddot, alpha_ddot, beta_ddot
aerodynamics   y.., y_dot.., w_g                       L_r, M_r, GF_r, w34, w_eff, z..
loads          L_r, M_r, GF_r, y_ddot..                L, M, GF
aoa_sensor     y_dot, alpha, alpha_dot, w_g            alpha_ctrl
dp_sensor      y.., y_dot.., y_ddot.., w34, w_eff, w_g dp
controller     the sensor signal(s)                    beta_set
actuator       beta_set, beta_off                      beta_ctrl
============== ======================================= ==============================

With several controllers, ``controller1, controller2, ..`` output their shares
``beta_set_c<k>[j]`` on the modes ``j`` of their ``flap`` field and the summing junction
``beta_set_sum`` adds them into ``beta_set[j]``; several sensor points of one kind are the
blocks ``aoa_sensor@<ε>``, ``dp_sensor@<ε>`` with the outputs ``alpha_ctrl@<ε>``,
``dp@<ε>`` (the plant's names, :func:`aeroservo.model.signals.point_name`).

The algebraic loop of the acceleration-dependent loads is avoided exactly: the apparent
mass (the ``q̈`` terms of ``L, M, GF``) is moved to the left-hand side of the structure
block (Newton's law, static: accelerations from loads and motion), whose mass matrix is
``M_s - N_acc``, and the aerodynamic block feeds it the *reduced* loads ``L_r, M_r, GF_r``
(everything but the ``q̈`` terms); the ``loads`` block adds the apparent-mass terms back
for the user.  The integrators sit in their own ``kinematics`` block, so that every
feedthrough path visits each block once (``interconnect`` resolves feedthrough by
iterating once per block).  The remaining loops — a pressure sensor driving a mode with a
zero-lag actuator (``Δp`` depends on ``q̈``, ``q̈`` on ``β_ctrl,j = β_set,j``) — are
closed exactly with ``control.feedback`` around a static unit gain on those modes, never
with a fast pole (docs/theory.md §4.5, §8.1).
"""

from __future__ import annotations

import control as ct
import numpy as np

from ..errors import SingularLoopError
from .controllers import lag_rate
from .descriptor import Model
from .interface import sysname
from .signals import point_name, sensor_points, vector_names

__all__ = ["blocks", "closed_loop", "interconnect_plant", "plant", "sysname", "SingularLoopError"]


def _names(model, suffix=""):
    return [f"{d}{suffix}" for d in model.dof_names]


def _one(model, U):
    """Signal rows at a single speed (first axis removed)."""
    U = float(np.asarray(U, dtype=float).reshape(-1)[0])
    rows = model.rows([U])
    return U, {k: v[0] for k, v in rows.items()}


def _aoa_block(model, U, eps_ctrl, name, key):
    """Angle-of-attack sensor ``α_ctrl`` at ``ε_ctrl`` (paper P.18)."""
    Bs = model.basis
    r = model.aoa_row([U], eps_ctrl)[0]
    cols = [Bs.qd.start, Bs.q.start + 1, Bs.qd.start + 1, Bs.wg]
    return ct.ss(
        [],
        [],
        [],
        r[None, cols],
        name=sysname(key),
        outputs=[name],
        inputs=["y_dot", "alpha", "alpha_dot", "w_g"],
    )


def _dp_block(model, U, pc, name, key):
    """Pressure sensor ``Δp`` from the motion, accelerations and downwashes (paper P.16)."""
    q, qd, qdd = _names(model), _names(model, "_dot"), _names(model, "_ddot")
    t = pc.terms([U])
    D = np.concatenate(
        [t["q"][0], t["qd"][0], t["qdd"][0], [t["w34"][0], t["w_eff"][0], t["w_g"][0]]]
    )
    return ct.ss(
        [],
        [],
        [],
        D[None, :],
        name=sysname(key),
        outputs=[name],
        inputs=q + qd + qdd + ["w34", "w_eff", "w_g"],
    )


def blocks(model, U, sensors=None) -> dict:
    """The model's python-control blocks at flow speed ``U`` [m/s].

    ``sensors`` (optional) adds sensor blocks ``{block name: (output name, ε)}``; an
    output name starting with ``alpha_ctrl`` is an angle-of-attack sensor, else a pressure
    sensor.

    Parameters
    ----------
    model : Model
        The section model: any flap modes, lags and built-in controllers.
    U : float
        Flow speed U0 [m/s].
    sensors : dict, optional
        ``{block name: (output name, ε)}``, ``ε`` the sensor point in half chords from
        mid-chord.

    Returns
    -------
    dict
        ``'kinematics'``, ``'structure'``, ``'aerodynamics'`` (a static block with
        quasi-steady aerodynamics), ``'loads'`` and, as the configuration needs, the
        sensor blocks, ``'controller'`` (one controller) or ``'controller1'``, ..,
        ``'beta_set_sum'`` (several), ``'actuator'``.

    Raises
    ------
    TypeError
        For anything but a :class:`~aeroservo.model.descriptor.Model` (a
        ``ControlledModel`` has its own ``closed_loop``).
    ValueError
        Before any work, for a controller reading a signal no block outputs (only
        ``alpha_ctrl``, ``dp`` and the displacements and velocities are), two sensor points
        whose signal names coincide, or ``sensors`` reusing a controller sensor's name.
    """
    plan = _check(model, sensors)
    U, r = _one(model, U)
    Bs, nq = model.basis, model.nq
    q, qd, qdd = _names(model), _names(model, "_dot"), _names(model, "_ddot")
    load_names = ["L", "M"] + (["GF"] if nq == 3 else [f"GF{j + 1}" for j in range(nq - 2)])
    reduced = [f"{n}_r" for n in load_names]
    out = {}

    # Kinematics: the integrators q̈ -> q̇ -> q.
    Z, I = np.zeros((nq, nq)), np.eye(nq)
    out["kinematics"] = ct.ss(
        np.block([[Z, Z], [I, Z]]),
        np.vstack([I, Z]),
        np.block([[Z, I], [I, Z]]),
        np.zeros((2 * nq, nq)),
        name="kinematics",
        inputs=qdd,
        outputs=q + qd,
        states=qd + q,
    )

    # Structure (Newton's law) with the apparent mass on the left-hand side:
    # (M_s - N_acc) q̈ = F_r + k_ctrl β_ctrl - C_s q̇ - K_s q.
    Ms, Cs, Ks, kc = model.structure
    Mi = np.linalg.inv(Ms - model.loads.N_acc)
    flap_in = model.flap is not None
    kc = np.asarray(kc, dtype=float).reshape(model.nq, -1)[:, : model.nf]
    bctrl = vector_names("beta_ctrl", model.nf) if flap_in else []
    D = np.hstack([-Mi @ Ks, -Mi @ Cs, Mi] + ([Mi @ kc] if flap_in else []))
    out["structure"] = ct.ss(
        [],
        [],
        [],
        D,
        name="structure",
        outputs=qdd,
        inputs=q + qd + reduced + bctrl,
    )

    # Aerodynamics: wake lag states driven by the 3/4-chord downwash; reduced loads.
    out["aerodynamics"] = _aerodynamics_block(model, U, r, q + qd, reduced)
    F = r["F"]

    # Total loads: reduced loads plus the apparent-mass terms.
    out["loads"] = ct.ss(
        [],
        [],
        [],
        np.hstack([np.eye(nq), F[:, Bs.qdd]]),
        name="loads",
        inputs=reduced + qdd,
        outputs=load_names,
    )

    for key, blk in _sensor_blocks(model, U, plan, sensors).items():
        out[key] = blk
    ctrls = model.controllers
    out.update(_controller_blocks(model, U, plan))
    if flap_in:
        out["actuator"] = _actuator(model, with_set=bool(ctrls))
    return out


def _aerodynamics_block(model, U, r, motion, reduced):
    """Wake lag states ``z`` driven by ``w_3/4``; outputs the reduced loads, ``w34``,
    ``w_eff`` and ``z`` (docs/theory.md §8.1)."""
    Bs, nz = model.basis, model.nz
    ucols = list(range(Bs.q.start, Bs.q.stop)) + list(range(Bs.qd.start, Bs.qd.stop))
    ucols.append(Bs.wg)
    zcols = list(range(Bs.z.start, Bs.z.stop))
    Y = np.vstack([r["F"], r["w34"], r["w_eff"]])
    rate = (U / model.section.b) * np.asarray(model.indicial.b)
    Zr = (rate * np.asarray(model.indicial.A))[:, None] * r["w34"][None, :]
    Zr[:, Bs.z] -= np.diag(rate)
    zn = [f"z{i + 1}" for i in range(nz)]
    return ct.ss(
        Zr[:, zcols].reshape(nz, nz),
        Zr[:, ucols].reshape(nz, len(ucols)),
        np.vstack([Y[:, zcols].reshape(Y.shape[0], nz), np.eye(nz)]),
        np.vstack([Y[:, ucols], np.zeros((nz, len(ucols)))]),
        name="aerodynamics",
        inputs=motion + ["w_g"],
        outputs=reduced + ["w34", "w_eff"] + zn,
        states=zn,
    )


def _controller_blocks(model, U, plan) -> dict:
    """The static gain blocks of the built-in controllers: ``'controller'`` for one, or
    ``'controller1'``, .. and the summing junction ``'beta_set_sum'`` for several."""
    out = {}
    ctrls = model.controllers
    if len(ctrls) == 1:
        ctrl = ctrls[0]
        g = ctrl.gains(model, np.array([U]))
        w = ctrl.weights(model.nf)
        out["controller"] = ct.ss(
            [],
            [],
            [],
            w[:, None] * np.array([[g[s][0] for s in ctrl.signals]]),
            name="controller",
            inputs=[_sensor_name(ctrl, s, plan) for s in ctrl.signals],
            outputs=vector_names("beta_set", model.nf),
        )
    elif ctrls:
        # One block per controller, its share of beta_set on the modes it drives, and a
        # summing junction into each mode's command (docs/theory.md §8.1, §12).
        shares, rows = [], []
        for k, ctrl in enumerate(ctrls, 1):
            g = ctrl.gains(model, np.array([U]))
            w = ctrl.weights(model.nf)
            modes = np.flatnonzero(w)
            names = [_share_name(k, j, model.nf) for j in modes]
            out[f"controller{k}"] = ct.ss(
                [],
                [],
                [],
                w[modes, None] * np.array([[g[s][0] for s in ctrl.signals]]),
                name=f"controller{k}",
                inputs=[_sensor_name(ctrl, s, plan) for s in ctrl.signals],
                outputs=names,
            )
            shares += names
            rows += list(modes)
        S = np.zeros((model.nf, len(shares)))
        S[rows, np.arange(len(shares))] = 1.0
        out["beta_set_sum"] = ct.ss(
            [],
            [],
            [],
            S,
            name="beta_set_sum",
            inputs=shares,
            outputs=vector_names("beta_set", model.nf),
        )
    return out


def _share_name(k, j, nf):
    """Controller ``k``'s (1-based) share of ``β_set,j``: ``beta_set_c1``, ``beta_set_c1[j]``."""
    return f"beta_set_c{k}" if nf == 1 else f"beta_set_c{k}[{j}]"


def _sensor_plan(model):
    """``{(kind, ε): (block name, signal name)}`` of the controllers' sensors.

    One point of a kind keeps the one-controller names (``aoa_sensor``/``alpha_ctrl``,
    ``dp_sensor``/``dp``); several points are ``aoa_sensor@<ε>``/``alpha_ctrl@<ε>`` and
    ``dp_sensor@<ε>``/``dp@<ε>``, the names of the plant's outputs at those points
    (:func:`aeroservo.model.signals.point_name`).
    """
    plan = {}
    for kind, signal, field, key in (
        ("aoa", "alpha_ctrl", "eps_ctrl", "aoa_sensor"),
        ("dp", "dp", "eps_p", "dp_sensor"),
    ):
        pts = []
        for c in model.controllers:
            if signal in c.signals and float(getattr(c, field)) not in pts:
                pts.append(float(getattr(c, field)))
        if len(pts) == 1:
            plan[(kind, pts[0])] = (key, signal)
            continue
        for e in pts:
            name = point_name(signal, e)
            plan[(kind, e)] = (point_name(key, e), name)
    return plan


def _sensor_name(ctrl, signal, plan):
    """The block signal a controller reads for one of its :attr:`Controller.signals`."""
    if signal == "alpha_ctrl":
        return plan[("aoa", float(ctrl.eps_ctrl))][1]
    if signal == "dp":
        return plan[("dp", float(ctrl.eps_p))][1]
    return signal


def _sensor_blocks(model, U, plan, sensors):
    """The user's ``sensors`` blocks, then one block per controller sensor point."""
    out = {}
    for key, (name, e) in (sensors or {}).items():
        if name.startswith("alpha_ctrl"):
            out[key] = _aoa_block(model, U, e, name, key)
        else:
            out[key] = _dp_block(model, U, model.pressure_at(e), name, key)
    for (kind, e), (key, name) in plan.items():
        if kind == "aoa":
            out[key] = _aoa_block(model, U, e, name, key)
        else:
            pc = model.pressure if len(model.controllers) == 1 else model.pressure_at(e)
            out[key] = _dp_block(model, U, pc, name, key)
    return out


def _check(model, sensors):
    """Everything the block assembly cannot build, as a ``TypeError`` or ``ValueError``
    before any work; returns :func:`_sensor_plan`."""
    if not isinstance(model, Model):
        raise TypeError(
            f"the block assembly takes a Model, got {type(model).__name__}; a ControlledModel "
            "has its own closed_loop"
        )
    known = {"alpha_ctrl", "dp", *model.sensor_columns}
    for c in model.controllers:
        bad = [s for s in c.signals if s not in known]
        if bad:
            raise ValueError(
                f"controller {c!r} reads {bad}: the block assembly has a block for "
                f"{sorted(known)} only"
            )
        for signal, field in (("alpha_ctrl", "eps_ctrl"), ("dp", "eps_p")):
            if signal in c.signals and not hasattr(c, field):
                raise ValueError(
                    f"controller {c!r} reads {signal!r} but has no sensor point {field!r}"
                )
    plan = _sensor_plan(model)
    names = [n for _, n in plan.values()]
    twins = [(e, n) for (_, e), (_, n) in plan.items() if names.count(n) > 1]
    if twins:
        raise ValueError(
            f"the controllers' sensor points and signal names {twins} give one signal name "
            "to several points: points closer than the 6 digits of the name cannot be told "
            "apart"
        )
    if sensors:
        taken = set(plan.values())
        clash = [
            (k, n) for k, (n, _) in sensors.items() if k in {b for b, _ in taken} or n in names
        ]
        if clash:
            raise ValueError(
                f"sensors {clash} reuse a block or signal name of the controllers' sensors "
                f"({sorted(taken)})"
            )
    return plan


def _actuator(model, with_set, modes=None):
    """``β̇_ctrl,j = λ_j (β_ctrl,j - β_set,j - β_off,j)``, or ``β_ctrl,j = β_set,j + β_off,j``
    for ``t½_j = 0``, one channel per flap mode (``modes``: these channels only)."""
    nf = model.nf
    modes = list(range(nf)) if modes is None else list(modes)
    n = len(modes)
    sets = [vector_names("beta_set", nf)[j] for j in modes]
    offs = [vector_names("beta_off", nf)[j] for j in modes]
    ins = (sets if with_set else []) + offs
    I = np.eye(n)
    d = np.hstack([I, I]) if with_set else I
    lags = [m for m, j in enumerate(modes) if j in model.lag_flaps]
    outs = [vector_names("beta_ctrl", nf)[j] for j in modes]
    if not lags:
        return ct.ss([], [], [], d, name="actuator", inputs=ins, outputs=outs)
    lam = np.array([lag_rate(model.t_halves[modes[m]]) for m in lags])
    A = np.diag(lam)
    B = -lam[:, None] * d[lags]
    C = np.zeros((n, len(lags)))
    C[lags, np.arange(len(lags))] = 1.0
    D = d.copy()
    D[lags] = 0.0
    states = model.state_names[-len(model.lag_flaps) :]
    states = [states[model.lag_flaps.index(modes[m])] for m in lags]
    return ct.ss(A, B, C, D, name="actuator", inputs=ins, outputs=outs, states=states)


def _outputs(model, blks):
    names = _names(model) + _names(model, "_dot") + _names(model, "_ddot")
    names += blks["loads"].output_labels + ["w34", "w_eff"]
    names += [f"z{i + 1}" for i in range(model.nz)]
    names += [
        n
        for key, blk in blks.items()
        if key.startswith(("aoa_sensor", "dp_sensor", "sensor "))
        for n in blk.output_labels
    ]
    for key in ("controller", "beta_set_sum"):
        if key in blks:
            names += blks[key].output_labels
    if "actuator" in blks:
        names += blks["actuator"].output_labels
    return names


def _loop_modes(model):
    """The zero-lag modes driven by a pressure sensor: the algebraic loops
    ``β_ctrl,j -> q̈ -> Δp -> β_set,j`` (docs/theory.md §4.5, §8.1)."""
    J = set()
    for c in model.controllers:
        if "dp" in c.signals:
            J.update(int(j) for j in np.flatnonzero(c.weights(model.nf)))
    return [j for j in range(model.nf) if j in J and j not in model.lag_flaps]


def closed_loop(model, U) -> ct.StateSpace:
    """The closed loop at flow speed ``U`` [m/s], joined with ``control.interconnect``.

    Inputs ``beta_off`` (actuator command offset, flap units, ``beta_off[j]`` per mode;
    absent for the rigid airfoil) and ``w_g`` (uniform vertical gust, m/s).  Outputs:
    displacements, velocities and accelerations of every DOF, the loads ``L, M, GF``
    (N/m, N, N per unit span), ``w34`` and ``w_eff`` (m/s), the controllers' sensor
    signals (``alpha_ctrl`` in rad, ``dp`` in Pa; ``alpha_ctrl@<ε>``, ``dp@<ε>`` for
    several points), ``beta_set`` and ``beta_ctrl``.  States are in the order of
    :meth:`Model.state_names`.  A zero-lag mode driven by a pressure sensor is an
    algebraic loop, closed exactly (docs/theory.md §8.1).

    Parameters
    ----------
    model : Model
        The section model, with or without flap modes and controllers.
    U : float
        Flow speed U0 [m/s].

    Returns
    -------
    control.StateSpace
        The named closed loop.

    Raises
    ------
    SingularLoopError
        For the zero-lag pressure loop at a speed where it is singular; TypeError or
        ValueError for a model the blocks cannot express (see :func:`blocks`).
    """
    blks = blocks(model, U)
    U = float(np.asarray(U, dtype=float).reshape(-1)[0])
    outs = _outputs(model, blks)
    inputs = [n for n in model.input_names if model.flap is not None or n != "beta_off"]
    J = _loop_modes(model)
    if not J:
        return ct.interconnect(
            list(blks.values()),
            inplist=inputs,
            outlist=outs,
            inputs=inputs,
            outputs=outs,
            name=sysname(model.label),
            states=list(model.state_names),
        )
    # Zero-lag pressure loops: interconnect with the actuator channels J open (inputs
    # beta_ctrl[j]), then close beta_ctrl_J = beta_set_J + beta_off_J exactly.
    nf = model.nf
    set_n, ctrl_n = vector_names("beta_set", nf), vector_names("beta_ctrl", nf)
    off_n = vector_names("beta_off", nf)
    rest = [j for j in range(nf) if j not in J]
    open_blocks = [b for k, b in blks.items() if k != "actuator"]
    if rest:
        open_blocks.append(_actuator(model, with_set=True, modes=rest))
    open_in = [ctrl_n[j] for j in J] + [off_n[j] for j in rest] + ["w_g"]
    open_outs = [o for o in outs if o not in {ctrl_n[j] for j in J}]
    sys = ct.interconnect(
        open_blocks,
        inplist=open_in,
        outlist=open_outs,
        inputs=open_in,
        outputs=open_outs,
    )
    nJ = len(J)
    i_set = [open_outs.index(set_n[j]) for j in J]
    K = np.zeros((len(open_in), len(open_outs)))
    K[np.arange(nJ), i_set] = 1.0
    loop = np.eye(nJ) - sys.D[np.ix_(i_set, range(nJ))]
    if np.linalg.svd(loop, compute_uv=False).min() < 1e-12:
        what = "1 - dβ_set/dβ_ctrl = 0" if nJ == 1 else f"I - dβ_set/dβ_ctrl singular, modes {J}"
        raise SingularLoopError(
            f"the zero-lag pressure loop is singular at U0={U} m/s ({what}); "
            "one eigenvalue is at infinity here"
        )
    cl = ct.feedback(sys, K, sign=1)  # β_ctrl_J = β_off_J + β_set_J, exactly
    # The open inputs beta_ctrl[j], j in J, are now beta_off[j]; beta_ctrl_J an output.
    names_in = [off_n[j] for j in J] + open_in[nJ:]
    cols = [names_in.index(n) for n in inputs]
    C, D = list(cl.C), list(cl.D)
    by_name = dict(zip(open_outs, range(len(open_outs))))
    rows_C, rows_D = [], []
    for o in outs:
        if o in by_name:
            rows_C.append(C[by_name[o]])
            rows_D.append(D[by_name[o]])
        else:
            m = J.index(ctrl_n.index(o))
            rows_C.append(C[i_set[m]])
            rows_D.append(D[i_set[m]] + np.eye(len(open_in))[m])
    return ct.ss(
        cl.A,
        cl.B[:, cols],
        np.array(rows_C),
        np.array(rows_D)[:, cols],
        inputs=inputs,
        outputs=outs,
        states=list(model.state_names),
        name=sysname(model.label),
    )


def interconnect_plant(model, U, eps_ctrl=None, eps_p=None) -> ct.StateSpace:
    """The open-loop plant at ``U`` [m/s] joined from the literal blocks by ``interconnect``.

    The same system as :func:`aeroservo.model.plant.plant` (inputs ``beta_set, beta_off,
    w_g``, every output of :mod:`aeroservo.model.signals`, sensors at ``eps_ctrl`` and
    ``eps_p``), built independently; the tests use it as the oracle of the fast plant.

    Parameters
    ----------
    model : Model
        With a flap; its controller (if any) is removed, it only sets the default sensor
        points.
    U : float
        Flow speed U0 [m/s].
    eps_ctrl, eps_p : float or sequence of float, optional
        Angle-of-attack and pressure sensor points (half chords from mid-chord).

    Returns
    -------
    control.StateSpace
        The named open-loop plant.
    """
    if model.flap is None:
        raise ValueError("the rigid airfoil has no flap to command: there is no plant input")
    pc, pp = sensor_points(model, eps_ctrl, eps_p)
    m0 = model.replace(controller=None)
    sensors = {}
    for base, pts in (("alpha_ctrl", pc), ("dp", pp)):
        sensors[f"sensor {base}"] = (base, pts[0])
        if len(pts) > 1:
            for e in pts:
                sensors[f"sensor {point_name(base, e)}"] = (point_name(base, e), e)
    blks = blocks(m0, U, sensors)
    blks["actuator"] = _actuator(m0, with_set=True)
    outs = _outputs(m0, blks)
    nf = m0.nf
    ins = vector_names("beta_set", nf) + vector_names("beta_off", nf) + ["w_g"]
    return ct.interconnect(
        list(blks.values()),
        inplist=ins,
        outlist=outs,
        inputs=ins,
        outputs=outs,
        states=list(m0.state_names),
        name=sysname(model.label + " plant"),
    )


def plant(model, U) -> ct.StateSpace:
    """Deprecated alias of :func:`interconnect_plant`; the plant is
    :func:`aeroservo.model.plant.plant`.

    Parameters
    ----------
    model : Model
        The section model with a flap.
    U : float
        Flow speed U0 [m/s].

    Returns
    -------
    control.StateSpace
        The open-loop plant, default sensor points.
    """
    import warnings

    warnings.warn(
        "aeroservo.model.blocks.plant is deprecated: use aeroservo.model.plant.plant (the "
        "plant) or aeroservo.model.blocks.interconnect_plant (its block assembly)",
        DeprecationWarning,
        stacklevel=2,
    )
    return interconnect_plant(model, U)
