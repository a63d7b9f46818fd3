"""The analysis layer: what is computed from a model.

:mod:`~aeroservo.analysis.stability` (eigenvalue continuation over the flow speed: crossings,
stable intervals), :mod:`~aeroservo.analysis.sweeps` (parameter studies, their result in
:mod:`~aeroservo.analysis.sweep_result`),
:mod:`~aeroservo.analysis.loci` (root locus over a gain, pole locus over the speed),
:mod:`~aeroservo.analysis.tuning` (Ziegler-Nichols), :mod:`~aeroservo.analysis.gust`
(gust loads; the wind inputs in :mod:`~aeroservo.analysis.turbulence`),
:mod:`~aeroservo.analysis.marching` (time marching) and
:mod:`~aeroservo.analysis.streamwise` (analyses of the streamwise-DOF section),
:mod:`~aeroservo.analysis.frequency` (the frequency-domain flutter solution with exact or
rational ``C(k)``) and :mod:`~aeroservo.analysis.modes` (flutter mode shapes, load spectra,
loop responses).
Modules are imported on first use (several need python-control).
"""

import importlib

__all__ = [
    "stability",
    "sweeps",
    "sweep_result",
    "loci",
    "tuning",
    "gust",
    "turbulence",
    "marching",
    "streamwise",
    "frequency",
    "modes",
]


def __getattr__(name):
    if name in __all__:
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(__all__)
