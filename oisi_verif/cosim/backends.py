"""Unit backends: how a registered unit class becomes the unit a system runs.

``native`` runs the class itself. Every other backend is a plug-in found through the
entry-point group ``oisi_verif.backends``, whose object is a factory
``factory(cls, name) -> Unit``; the project's own ``fmu`` backend (each unit run as its
FMU, :mod:`oisi_verif.fmus.backend`) is declared there in pyproject.toml, so the engine
does not import the FMU layer that builds on it.
"""

from __future__ import annotations

from collections.abc import Callable
from importlib.metadata import entry_points
from typing import TYPE_CHECKING

from ..errors import ConfigError

if TYPE_CHECKING:  # the CLI imports this module to list the backends: keep it light
    from .unit import Unit

__all__ = ["ENTRY_POINT_GROUP", "NATIVE", "backend_names", "unit_factory"]

ENTRY_POINT_GROUP = "oisi_verif.backends"
NATIVE = "native"

UnitFactory = Callable[[type["Unit"], str], "Unit"]


def _native(cls: type[Unit], name: str) -> Unit:
    return cls(name)


def backend_names() -> list[str]:
    """``native`` and the installed backends' names."""
    return [NATIVE] + sorted({ep.name for ep in entry_points(group=ENTRY_POINT_GROUP)})


def unit_factory(backend: str) -> UnitFactory:
    """The factory of ``backend``; a name no installed package declares is a
    :class:`ConfigError` on the field ``backend`` that lists the installed ones."""
    if backend == NATIVE:
        return _native
    for ep in entry_points(group=ENTRY_POINT_GROUP):
        if ep.name == backend:
            factory = ep.load()
            if not callable(factory):
                raise ConfigError(
                    f"backend '{backend}' ({ep.value}) is not a callable (cls, name) -> Unit",
                    field="backend",
                )
            return factory
    raise ConfigError(
        f"unknown backend '{backend}': expected one of {', '.join(backend_names())} "
        f"(plug-ins declare an entry point in the group '{ENTRY_POINT_GROUP}')",
        field="backend",
    )
