"""The shipped example section files (``aeroservo/data``) and the template of
``aeroservo init``."""

from __future__ import annotations

import os

__all__ = ["examples", "example_path", "template"]


def _data_dir():
    return os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "data")


def examples() -> tuple:
    """Names of the shipped example section files (``example_path(name)`` opens one)."""
    return tuple(sorted(f[:-5] for f in os.listdir(_data_dir()) if f.endswith(".toml")))


def example_path(name) -> str:
    """Path of a shipped example section file, by name (see :func:`examples`).

    Parameters
    ----------
    name : str
        One of :func:`examples` (``.toml`` may be added).

    Returns
    -------
    str
    """
    if not isinstance(name, str):
        raise TypeError(f"name must be a string, got {type(name).__name__}")
    stem = name[:-5] if name.endswith(".toml") else name
    if stem not in examples():
        raise ValueError(f"example {name!r} unknown; choose one of {', '.join(examples())}")
    return os.path.join(_data_dir(), stem + ".toml")


def template() -> str:
    """The commented template ``aeroservo init`` writes (the reference section, Δp at -0.8)."""
    with open(example_path("reference_dp_08"), encoding="utf-8") as fh:
        return fh.read()
