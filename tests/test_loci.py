"""Root locus over a controller gain and pole locus over U0 (aeroservo.analysis.loci).

Independent sources: the speed sweep (descriptor pencil, aeroservo.analysis.stability) against the
gain locus (python-control blocks of aeroservo.model.blocks); python-control's polynomial
root locus and gain margin against the state-space eigenvalues.
"""

import matplotlib

matplotlib.use("Agg")

import control as ct
import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

from aeroservo.analysis import loci
from aeroservo.analysis.stability import eigenvalues, stability
from aeroservo.model import blocks as assembly
from aeroservo.paper.reference import reference_model


def _match(p, q):
    cost = np.abs(p[:, None] - q[None, :])
    r, c = linear_sum_assignment(cost)
    return np.max(cost[r, c] / np.maximum(np.abs(q[c]), 1.0))


@pytest.fixture(scope="module")
def sweeps():
    names = ("heave", "aoa_le", "aoa_34", "dp_029", "dp_08")
    return {n: stability(reference_model(n), (1, 300), 300) for n in names}


# The sweep's upper stability limits with Table 1's gains (api summary: 75.28, 108.14,
# 95.83, 128.07, 143.40 m/s); the test takes the exact values from the sweep.
@pytest.mark.parametrize(
    "name,approx_U",
    [
        ("heave", 75.2809),
        ("aoa_le", 108.139),
        ("aoa_34", 95.834),
        ("dp_029", 128.067),
        ("dp_08", 143.402),
    ],
)
def test_root_locus_crosses_at_reference_gain_at_flutter_speed(sweeps, name, approx_U):
    r = sweeps[name]
    c = next(
        c
        for c in r.crossings
        if c.kind == "flutter" and c.direction > 0 and abs(c.U - approx_U) < 1e-2
    )
    rl = loci.root_locus(reference_model(name), c.U)
    k = rl.nearest_crossing(1.0)
    assert k.kind == "flutter"
    assert abs(k.k - 1.0) < 1e-3  # the requirement
    assert abs(k.k - 1.0) < 1e-6  # what the 1e-10 speed tolerance actually gives
    assert k.frequency == pytest.approx(c.frequency, rel=1e-6)
    assert k.dominant == c.dominant  # the group at the crossing, one point of both


def test_lower_band_edge_and_lagged_loop(sweeps):
    """The lower edge of the AoA ε=-2 band and a lagged Δp loop cross at k = 1 too."""
    c = sweeps["aoa_le"].crossings[0]
    assert c.direction < 0 and c.U == pytest.approx(11.64, abs=0.01)
    assert loci.root_locus(reference_model("aoa_le"), c.U).nearest_crossing(1).k == pytest.approx(
        1.0, abs=1e-6
    )
    m = reference_model("dp_08", t_half=0.01)
    U = stability(m, (100, 200), 200).flutter_speed
    assert loci.root_locus(m, U).nearest_crossing(1).k == pytest.approx(1.0, abs=1e-6)


@pytest.mark.parametrize("name,t_half", [("heave", 0.0), ("dp_029", 0.0), ("dp_08", 0.01)])
def test_sign_convention_reference_and_zero_gain(name, t_half):
    """k = 1 gives the model's closed loop, k = 0 the undeflected flap."""
    U = 60.0
    m = reference_model(name, t_half=t_half)
    G = loci.loop_transfer(m, U)
    p1 = loci.closed_loop_poles(G, [1.0])[0]
    assert _match(p1, assembly.closed_loop(m, U).poles()) < 1e-9
    assert _match(p1, eigenvalues(m, [U])[0]) < 1e-9
    flap = reference_model("flap", t_half=t_half)
    assert _match(loci.closed_loop_poles(G, [0.0])[0], eigenvalues(flap, [U])[0]) < 1e-9


def test_python_control_root_locus_agrees_with_state_space():
    rl = loci.root_locus(reference_model("dp_08"), 60.0)
    assert rl.tf_error < 1e-8  # polynomial roots vs eigenvalues at k = 1
    i = int(np.argmin(np.abs(rl.gains - 0.5)))
    tf_roots = rl.data.loci[i]
    assert _match(tf_roots[np.isfinite(tf_roots)], rl.poles[i]) < 1e-8


def test_critical_gain_equals_gain_margin():
    for name in ("heave", "dp_08"):
        rl = loci.root_locus(reference_model(name), 60.0)
        gm, _, wpc, _ = ct.margin(rl.loop)
        assert rl.critical_gain == pytest.approx(gm, rel=1e-8)
        crit = next(c for c in rl.boundaries if c.direction > 0)
        assert crit.frequency == pytest.approx(wpc, rel=1e-8)
        assert rl.stable_gain_intervals[0][0] == 0.0


def test_biproper_loop_singular_gain_is_the_det_E_event(sweeps):
    """Zero-lag Δp: the loop's feedthrough puts a pole at infinity at k = -1/d; at the
    speed where the sweep finds the det E event, that gain is the reference gain."""
    c = sweeps["dp_029"].crossings[0]
    assert c.kind == "singular"
    rl = loci.root_locus(reference_model("dp_029"), c.U)
    assert rl.singular_gain == pytest.approx(1.0, rel=1e-6)
    # python-control's locus at k = 1 against the finite closed-loop poles
    # at the singular gain the state-space reference has a pole at infinity: no error
    assert np.isnan(rl.tf_error) and not np.isfinite(rl.reference_poles).all()
    # K_ΔP ∝ 1/U0², the feedthrough is speed-independent: k_s scales as U0²
    rl60 = loci.root_locus(reference_model("dp_029"), 60.0)
    assert rl60.singular_gain == pytest.approx((60.0 / c.U) ** 2, rel=1e-6)
    assert rl60.tf_error < 1e-6  # python-control's polynomial roots against A_cl's poles
    assert loci.loop_transfer(reference_model("heave"), 60.0).D[0, 0] == 0.0


def test_speed_locus_data_and_plots():
    sl = loci.speed_locus(reference_model("aoa_le"), (1, 300), 150)
    data = sl.pole_zero_data()
    n_pts = sum(np.isfinite(d.loci).sum() for d in data.values())
    assert n_pts == np.isfinite(sl.result.eigenvalues).sum()  # each point in one group
    assert set(data) <= {"heave", "pitch", "flap", "wake"}
    ax = sl.plot()
    assert ax.get_legend() is not None
    ax = loci.root_locus(reference_model("heave"), 60.0).plot()
    assert "root locus" in ax.get_title()
    matplotlib.pyplot.close("all")


def test_errors():
    with pytest.raises(ValueError, match="no controller"):
        loci.loop_transfer(reference_model("flap"), 60.0)
    G = loci.loop_transfer(reference_model("heave"), 60.0)
    with pytest.raises(ValueError, match="k_max"):
        loci.gain_crossings(G, -1.0)
    with pytest.raises(ValueError, match="gains"):
        loci.root_locus(reference_model("heave"), 60.0, gains=[-1, 2])


def test_gain_locus_is_the_continuation_engine():
    """A gain crossing is the engine's Crossing over the parameter k; the zero-lag Δp
    loop's pole through infinity is a 'singular' crossing at k = -1/d (closed form)."""
    import json

    G = loci.loop_transfer(reference_model("dp_029"), 60.0)
    k_s = -1.0 / float(G.D[0, 0])
    res = loci.gain_continuation(G, 2 * k_s, 5, model=reference_model("dp_029"), U=60.0)
    sing = [c for c in res.crossings if c.kind == "singular"]
    assert len(sing) == 1 and sing[0].k == pytest.approx(k_s, rel=1e-10)
    assert loci.GainCrossing is type(sing[0]) and sing[0].parameter == "k"
    rl = loci.root_locus(reference_model("heave"), 60.0)
    d = json.loads(rl.to_json())
    assert d["critical_gain"] == pytest.approx(rl.critical_gain)


@pytest.fixture(scope="module")
def two_flaps():
    from aeroservo.files import example_path, load_case

    return load_case(example_path("two_flap_modes")).model  # Δp on mode 0, AoA on mode 1


def _scaled(model, i, k):
    ctrls = list(model.controllers)
    ctrls[i] = ctrls[i].scaled(k)
    return model.replace(controller=tuple(ctrls))


def test_several_loops_need_a_loop_named(two_flaps):
    for call in (
        lambda: loci.root_locus(two_flaps, 60.0),
        lambda: loci.loop_transfer(two_flaps, 60.0),
    ):
        with pytest.raises(ValueError, match=r"2 loops \['dp', 'aoa'\]: pass loop="):
            call()
    with pytest.raises(ValueError, match="loop='nope' is not a loop"):
        loci.loop_transfer(two_flaps, 60.0, loop="nope")
    with pytest.raises(ValueError, match="no controller"):
        loci.gain_scaling_locus(two_flaps.replace(controller=None), 60.0)


@pytest.mark.parametrize("loop", ["dp", "aoa", 0])
def test_one_loop_of_two_closed_at_k_1_is_the_model(two_flaps, loop):
    """1 + G = 0 of one loop with the other closed has the model's closed-loop poles: the
    literal python-control blocks (control.interconnect, an independent assembly) and the
    descriptor pencil."""
    U = 60.0
    G = loci.loop_transfer(two_flaps, U, loop=loop)
    poles = loci.closed_loop_poles(G, [1.0])[0]
    blk = np.linalg.eigvals(assembly.closed_loop(two_flaps, U).A)
    assert _match(poles, blk) < 1e-9
    assert _match(poles, eigenvalues(two_flaps, U)[0]) < 1e-9
    # without the other loop: the model with only this controller
    i = loci.loop_index(two_flaps, loop)
    alone = two_flaps.replace(controller=two_flaps.controllers[i])
    G0 = loci.loop_transfer(two_flaps, U, loop=loop, close_others=False)
    assert _match(loci.closed_loop_poles(G0, [1.0])[0], eigenvalues(alone, U)[0]) < 1e-9


def test_dp_loop_crossing_gain_against_blocks_and_margin(two_flaps):
    """The Δp loop's critical gain with the AoA loop closed: at that gain the literal block
    assembly (interconnect of the scaled model) has a pole on the imaginary axis at the
    crossing frequency, and control.margin's gain margin of the same loop agrees."""
    U = 60.0
    rl = loci.root_locus(two_flaps, U, loop="dp")
    kc = rl.critical_gain
    c = next(c for c in rl.crossings if c.k == kc)
    lam = np.linalg.eigvals(assembly.closed_loop(_scaled(two_flaps, 0, kc), U).A)
    top = lam[np.argmax(lam.real)]
    assert abs(top.real) < 1e-8 * abs(top)
    assert abs(top.imag) == pytest.approx(abs(c.frequency), rel=1e-8)
    gm, _, wpc, _ = ct.margin(rl.loop)
    assert gm == pytest.approx(kc, rel=1e-7)
    assert wpc == pytest.approx(abs(top.imag), rel=1e-7)
    assert "dp loop" in rl.label


def test_gain_scaling_locus_against_blocks(two_flaps):
    """Every gain times k: at k = 1 the model's poles; at the critical k the block assembly
    of the model with both controllers scaled has a pole on the imaginary axis."""
    U = 60.0
    rl = loci.gain_scaling_locus(two_flaps, U)
    assert _match(rl.reference_poles, eigenvalues(two_flaps, U)[0]) < 1e-9
    kc = rl.critical_gain
    both = two_flaps.replace(controller=tuple(c.scaled(kc) for c in two_flaps.controllers))
    lam = np.linalg.eigvals(assembly.closed_loop(both, U).A)
    top = lam[np.argmax(lam.real)]
    assert abs(top.real) < 1e-8 * abs(top)
    k = 0.5
    half = two_flaps.replace(controller=tuple(c.scaled(k) for c in two_flaps.controllers))
    i = int(np.argmin(np.abs(rl.gains - k)))
    p = rl.poles[i][np.isfinite(rl.poles[i])]
    assert _match(p, eigenvalues(half.replace(), U)[0]) < 1e-9 or rl.gains[i] != k
    ax = rl.plot()
    assert "all gains" in ax.get_title()
    matplotlib.pyplot.close("all")
