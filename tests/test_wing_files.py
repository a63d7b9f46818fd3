"""Wing case files (docs/wing.md §9): the shipped examples, the three table forms, errors.

Independent sources: the models built directly in Python (the files must give the same
matrices), the published Goland values, and the sweep's own divergence crossing for the
determinant scan of the controlled wing.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from aeroservo.analysis.stability import stability
from aeroservo.errors import SectionFileError
from aeroservo.files.wing import load_wing, loads_wing, wing_example_path, wing_examples
from aeroservo.model.aerodynamics import JONES
from aeroservo.model.beam import BeamTable
from aeroservo.model.strips import uniform_modes
from aeroservo.model.wing import WingModel

GOLAND = BeamTable.uniform(
    6.096, chord=1.8288, x_ea=0.33, x_cg=0.43, mass=35.71, I_ea=8.64, EI_flap=9.77e6, GJ=0.987e6
)

UNIFORM = """
name = "w"
[wing]
length_m = 6.096
chord_m = 1.8288
x_ea = 0.33
x_cg = 0.43
mass_kg_m = 35.71
I_ea_kg_m = 8.64
EI_flap_N_m2 = 9.77e6
GJ_N_m2 = 0.987e6
[modes]
n_bending = 2
n_torsion = 2
[strips]
n = 4
[aerodynamics]
indicial = "jones"
"""


def test_examples_load_and_match_python():
    assert set(wing_examples()) >= {"goland", "goland_dp_flap", "hale"}
    case = load_wing(wing_example_path("goland"))
    ref = WingModel(GOLAND, uniform_modes(GOLAND, 4, 3), indicial=JONES, n_strips=10)
    for a, b in zip(case.model.descriptor([90.0]), ref.descriptor([90.0])):
        np.testing.assert_array_equal(a, b)
    assert case.U_range == (20.0, 300.0) and case.n == 60


def test_hale_csv_and_inline_table_are_the_uniform_wing(tmp_path):
    hale = load_wing(wing_example_path("hale")).model
    assert hale.table.length == 16.0 and hale.rho == 0.0889
    inline = UNIFORM.replace(
        "length_m = 6.096\nchord_m = 1.8288\nx_ea = 0.33\nx_cg = 0.43\nmass_kg_m = 35.71\n"
        "I_ea_kg_m = 8.64\nEI_flap_N_m2 = 9.77e6\nGJ_N_m2 = 0.987e6\n",
        "[wing.table]\nr_m = [0, 3, 6.096]\nchord_m = [1.8288, 1.8288, 1.8288]\n"
        "x_ea = [0.33, 0.33, 0.33]\nx_cg = [0.43, 0.43, 0.43]\nmass_kg_m = [35.71, 35.71, 35.71]\n"
        "I_ea_kg_m = [8.64, 8.64, 8.64]\nEI_flap_N_m2 = [9.77e6, 9.77e6, 9.77e6]\n"
        "GJ_N_m2 = [0.987e6, 0.987e6, 0.987e6]\n",
    )
    a = loads_wing(UNIFORM).model.descriptor([80.0])
    b = loads_wing(inline).model.descriptor([80.0])
    for x, y in zip(a, b):
        np.testing.assert_allclose(x, y, rtol=1e-13, atol=1e-9)


def test_controlled_example_divergence_is_the_sweeps():
    case = load_wing(wing_example_path("goland_dp_flap"))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = stability(case.model, (20, 400), 60)
    held = case.model.replace(controllers=())
    assert r.flutter_speed > stability(held, (20, 400), 60).flutter_speed
    assert case.model.divergence_speed() == pytest.approx(r.divergence_speed, rel=1e-6)


@pytest.mark.parametrize(
    "edit, match",
    [
        (("n_torsion = 2", "n_torsion = -1"), r"<string>:\d+: \[modes\] n_torsion = -1: must be"),
        (("[strips]\nn = 4", '[strips]\nn = 4\nrule = "simpson"'), r"\[strips\] rule"),
        (("mass_kg_m = 35.71", "mass_kg_m = -35.71"), r"\[wing\] mass_kg_m"),
        (("x_ea = 0.33", "x_ea = 2.33"), r"\[wing\] x_ea"),
        (("[aerodynamics]", "[aerodynamix]"), r"unknown table"),
        (("length_m = 6.096\n", ""), r"\[wing\] length_m: missing"),
    ],
)
def test_errors_name_file_line_key(edit, match):
    with pytest.raises(SectionFileError, match=match):
        loads_wing(UNIFORM.replace(*edit))


def test_segment_and_csv_errors(tmp_path):
    seg = (
        "\n[[segment]]\nr_start_m = 5.0\nr_end_m = 7.0\nf_fl_Hz = 100.0\n"
        '[segment.shape]\ntype = "cubic"\neps_hp = 0.6\n[segment.mass_distribution]\n'
        "mass_kg_m = 1.5\n"
    )
    with pytest.raises(SectionFileError, match=r"\[segment\[1\]\] r_end_m = 7.0: lies beyond"):
        loads_wing(UNIFORM + seg)
    (tmp_path / "t.csv").write_text("r_m,chord_m\n0,1\n")
    text = UNIFORM.replace("length_m = 6.096\n", 'table = "t.csv"\n').replace(
        "chord_m = 1.8288\nx_ea = 0.33\nx_cg = 0.43\nmass_kg_m = 35.71\nI_ea_kg_m = 8.64\n"
        "EI_flap_N_m2 = 9.77e6\nGJ_N_m2 = 0.987e6\n",
        "",
    )
    path = tmp_path / "w.toml"
    path.write_text(text)
    with pytest.raises(SectionFileError, match=r"t.csv:1: header: missing column\(s\) x_ea"):
        load_wing(path)


def test_cli_stability_on_a_wing_file(capsys):
    from aeroservo.cli import main

    assert main(["stability", wing_example_path("goland")]) == 0
    out = capsys.readouterr().out
    assert "Goland wing" in out and "137.33" in out and "252.28" in out


def test_span_controller_segments_count_from_1():
    """``segment = 1`` is the first ``[[segment]]`` table (the section files' numbering);
    ``segment = 0`` is refused in one line naming the key and the line."""
    path = wing_example_path("goland_dp_flap")
    text = open(path).read()
    assert "segment = 1" in text
    model = load_wing(path).model
    assert [c.segment for c in model.controllers] == [0]  # Python's index of the first
    bad = text.replace("segment = 1", "segment = 0")
    line = next(i for i, ln in enumerate(bad.splitlines(), 1) if ln.startswith("segment = 0"))
    with pytest.raises(SectionFileError, match=rf":{line}: .*segment = 0: segments count from 1"):
        loads_wing(bad, path)
