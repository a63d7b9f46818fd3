"""One numbering of flap modes in section files: ``flap = 1`` in a ``[[controller]]`` is the
first ``[[flap]]`` table, as the tables (``flap1``) and the command line (``--mode 1``) count;
``flap = 0`` is refused saying so.  Python sequences (``model.flaps[0]``) stay 0-based.

Independent sources: the controllers built directly in Python with the model's 0-based
index (what the file said as ``flap = 0`` / ``flap = 1`` before), and the shipped file's
own text (the hinge of its first ``[[flap]]`` table, ``eps_hp = 0.8``).
"""

from __future__ import annotations

import dataclasses
import json

import pytest

from aeroservo.errors import SectionFileError
from aeroservo.files import dumps_case, example_path, loads_case
from aeroservo.model import AngleOfAttack, PressureDifference


def _text():
    with open(example_path("two_flap_modes"), encoding="utf-8") as fh:
        return fh.read()


def test_file_flap_one_is_the_models_first_mode():
    """The shipped file's ``flap = 1`` / ``flap = 2`` give the model the controllers built
    here with Python's indices 0 and 1 (the old file's ``flap = 0`` / ``flap = 1``)."""
    text = _text()
    assert "flap = 1 " in text and "flap = 2\n" in text
    model = loads_case(text).model
    expected = (PressureDifference(0.13, -0.8, flap=0), AngleOfAttack(0.2, -1.0, flap=1))
    assert model.controller == expected
    assert model == dataclasses.replace(model, controller=expected)
    # the controller with flap = 1 drives the first [[flap]] table: hinge at 0.8 (the file)
    assert model.flaps[model.controller[0].flap].shape.eps_hp == pytest.approx(0.8)
    assert model.flaps[model.controller[1].flap].shape.eps_hp == pytest.approx(0.9)


def test_writer_counts_from_one_and_round_trips():
    model = loads_case(_text()).model
    text = dumps_case(model)
    assert "\nflap = 1\n" in text and "\nflap = 2\n" in text and "\nflap = 0\n" not in text
    assert loads_case(text).model == model


def test_flap_zero_is_refused_in_one_line():
    text = _text().replace("flap = 2\n", "flap = 0\n")
    with pytest.raises(SectionFileError) as exc:
        loads_case(text, "two.toml")
    msg = str(exc.value)
    assert "\n" not in msg
    assert "controller[2]" in msg and "count from 1" in msg and "flap = 1" in msg


def test_first_day_sensor_mode_one_is_the_files_flap_one(tmp_path, capsys):
    """A user reads ``flap1`` in a table, asks ``sensor --mode 1`` and writes ``flap = 1`` in
    a controller: all three are the first ``[[flap]]`` table (hinge 0.8 in the file)."""
    from aeroservo.cli import main

    path = example_path("two_flap_modes")
    js = tmp_path / "s.json"
    assert main(["sensor", str(path), "--mode", "1", "--json", str(js)]) == 0
    out = json.loads(js.read_text(encoding="utf-8"))
    assert out["mode"] == 1 and out["eps_hp"] == pytest.approx(0.8)
    model = loads_case(_text()).model
    assert model.flaps[model.controller[0].flap].shape.eps_hp == pytest.approx(out["eps_hp"])
