"""``--backend fmu``: a scenario's registered units replaced by their FMUs.

``fmu_unit_for(cls, name)`` returns an ``FmuUnit`` of the FMU of ``cls`` (built by
``export.build_fmu``), with the same variable names as the native unit, so scenarios,
connections, events and records work unchanged. FMUs are cached in
``$OISI_FMU_CACHE`` (default ``$XDG_CACHE_HOME/oisi-verif/fmus``, i.e.
``~/.cache/oisi-verif/fmus``) under ``<interface digest>/<model identifier>.fmu``: the
FMU freezes only the unit's interface (its code is imported from the installed
``oisi_verif`` at run time), so it is rebuilt when that interface changes.
"""

from __future__ import annotations

import os
from pathlib import Path

from ..cosim.fmu import FmuUnit
from ..cosim.unit import Unit
from .export import build_fmu, interface_digest
from .slave import model_identifier

__all__ = ["fmu_unit_for", "fmu_path_for", "cache_dir"]


def cache_dir() -> Path:
    """Folder of the FMU cache (``$OISI_FMU_CACHE`` or ``~/.cache/oisi-verif/fmus``)."""
    env = os.environ.get("OISI_FMU_CACHE")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "oisi-verif" / "fmus"


def fmu_path_for(cls: type[Unit]) -> Path:
    """The cached FMU of the unit class ``cls``, built on first use."""
    assert cls.type_name is not None  # a registered unit class has its type name
    folder = cache_dir() / interface_digest(cls)
    path = folder / f"{model_identifier(cls.type_name)}.fmu"
    if not path.exists():
        build_fmu(cls.type_name, folder)
    return path


def fmu_unit_for(cls: type[Unit], name: str) -> FmuUnit:
    """An ``FmuUnit`` named ``name`` running the FMU of ``cls`` (built and cached)."""
    return FmuUnit(name, fmu_path_for(cls))
