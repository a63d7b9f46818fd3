"""A design-space map of the flapped rotating blade on a dask cluster (docs/rotor.md §4).

The blade of ``test_rotor_aero.py`` (soft torsion, cg aft of the elastic axis) with one
2.5 m flap segment centred at several span stations, a Δp controller reading its sensor at
the segment's centre at several gains, each a ``RotorAeroModel`` swept over the rotor speed
by :func:`aeroservo.analysis.sweeps.sweep` (a builder ``build(centre, gain)``).

Independent sources: (i) the serial run (the same chunks analysed in the calling process)
against a ``dask.distributed`` LocalCluster, equal bit for bit; (ii) the zero-gain column
against the Campbell diagram's interpolated flutter onset of the same blade on a grid of
rotor speeds (a second algorithm, as in ``test_rotor_aero.py``).
"""

import warnings

import numpy as np
import pytest

from aeroservo.analysis.campbell import campbell
from aeroservo.analysis.sweeps import sweep
from aeroservo.model.beam import BeamTable
from aeroservo.model.controllers import PressureDifference
from aeroservo.model.rotor import rotor_aero_model
from aeroservo.model.section import Flap
from aeroservo.model.shapes import cubic_flap
from aeroservo.model.strips import FlapSegment
from aeroservo.model.wing import SpanController

HALF = 1.25  # half span of the flap segment [m]
OMEGA = dict(U_range=(0.5, 8.0), n=60)  # rotor speeds [rad/s], as test_rotor_aero.py


def build(centre, gain):
    """The flapped blade with its segment centred at ``centre`` [m] and Δp gain ``gain``."""
    flap = Flap.from_mass_distribution(
        cubic_flap(0.6, 1.0), 0.5, 2 * np.pi * 100, Flap.linear_density(0.5, 0.5, 0.6, 1.0, 1.0)
    )
    table = BeamTable.uniform(
        10.0, hub_radius=2.0, chord=1.0, mass=20.0, I_ea=2.0, EI_flap=2e5, GJ=2e4,
        x_ea=0.25, x_cg=0.40,
    )  # fmt: skip
    segs = (FlapSegment(centre - HALF, centre + HALF, flap),)
    ctr = (SpanController(PressureDifference(gain, -0.8), centre),)
    return rotor_aero_model(
        table, n_modes=4, edgewise=False, n_strips=12, flaps=segs, controllers=ctr
    )


def onset(point):
    """The first loss of stability along the rotor speed: (Ω [rad/s], frequency [rad/s])."""
    c = [x for x in point.crossings if x.direction == 1][0]
    return c.value, c.frequency


def run(**kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return sweep(build, {"centre": [5.0, 8.25], "gain": [0.0, -1.0]}, quiet=True, **OMEGA, **kw)


def test_map_on_dask_equals_serial_bit_for_bit():
    distributed = pytest.importorskip("distributed")
    serial = run(n_jobs=1)
    with (
        distributed.LocalCluster(
            n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        dask = run(client=client)
    assert len(dask.points) == len(serial.points) == 4
    for p, q in zip(serial.points, dask.points):
        assert p.values == q.values and len(p.crossings) == len(q.crossings) > 0
        for a, b in zip(p.crossings, q.crossings):
            assert a.value == b.value and a.frequency == b.frequency and a.kind == b.kind
        assert p == q
    on = {p.values: onset(p) for p in serial.points}
    # the zero-gain column: the Campbell diagram's onset of the same blade (second algorithm)
    for centre in (5.0, 8.25):
        first = campbell(build(centre, 0.0), np.linspace(1.0, 5.0, 161)).onsets[0]
        assert first["kind"] == "flutter"
        np.testing.assert_allclose(on[centre, 0.0], [first["Omega"], first["frequency"]], rtol=2e-3)
    # control raises the onset more with the flap outboard (measured 3.065 and 4.588 rad/s
    # against 2.844 without control)
    assert on[5.0, 0.0][0] < on[5.0, -1.0][0] < on[8.25, -1.0][0]
