"""Import paths of release 0.1 (flat modules), kept working for one release.

``import aeroservo.section`` and the like still work and warn with a
:class:`DeprecationWarning` naming the new module; see ``CHANGELOG.md``.  So does
``aeroservo.model.sectionfile``, now the package :mod:`aeroservo.files`.
"""

from __future__ import annotations

import importlib
import importlib.machinery
import sys
import types
import warnings

#: Old module -> the new modules that now hold its names (first match wins).
OLD_MODULES = {
    "shapes": ("model.shapes",),
    "section": ("model.section", "paper.reference"),
    "structure": ("model.structure",),
    "aerodynamics": ("model.aerodynamics",),
    "integrals": ("model.integrals",),
    "control": ("model.controllers",),
    "assembly": ("model.blocks",),
    "design": ("model.plant", "paper.reference"),
    "streamwise": ("model.streamwise", "analysis.streamwise"),
    "_validation": ("_checks",),
    "stability": ("analysis.stability",),
    "sweeps": ("analysis.sweeps",),
    "loci": ("analysis.loci",),
    "tuning": ("analysis.tuning",),
    "gust": ("analysis.gust",),
    "marching": ("analysis.marching", "paper.validation"),
    "reference": ("paper.reference",),
    "studies": ("paper.studies",),
    "validation": ("paper.validation",),
    "theodorsen": ("paper.theodorsen",),
    # release 0.2: the section files left the model layer
    "model.sectionfile": ("files",),
}


class _Shim(types.ModuleType):
    """A module whose attributes are those of its new modules."""

    def __getattr__(self, name):
        for target in self.__dict__["_targets"]:
            mod = importlib.import_module(target)
            if hasattr(mod, name):
                return getattr(mod, name)
        raise AttributeError(f"module {self.__name__!r} has no attribute {name!r}")

    def __dir__(self):
        names = set()
        for target in self.__dict__["_targets"]:
            names.update(dir(importlib.import_module(target)))
        return sorted(names)


class _Finder:
    """Meta path finder and loader of the old paths (the protocols of
    ``importlib.abc.MetaPathFinder`` and ``Loader``, without importing ``importlib.abc``,
    which loads ``importlib.resources``: most of the cost of ``import aeroservo``)."""

    def find_spec(self, fullname, path=None, target=None):
        pkg, _, old = fullname.partition(".")
        if pkg != "aeroservo" or old not in OLD_MODULES:
            return None
        return importlib.machinery.ModuleSpec(fullname, self)

    def create_module(self, spec):
        mod = _Shim(spec.name)
        old = spec.name.partition(".")[2]
        mod._targets = tuple(f"aeroservo.{t}" for t in OLD_MODULES[old])
        return mod

    def exec_module(self, module):
        new = ", ".join(module._targets)
        warnings.warn(
            f"{module.__name__} is deprecated and will be removed in aeroservo 0.3; "
            f"import from {new}",
            DeprecationWarning,
            stacklevel=2,
        )


def install():
    """Put the finder of the old module paths on ``sys.meta_path`` (once)."""
    if not any(isinstance(f, _Finder) for f in sys.meta_path):
        sys.meta_path.append(_Finder())
