"""Unit registry: registered names -> unit classes.

The project's own units register by import (``@register_unit``) from the modules
in ``BUILTIN_MODULES``; third-party packages declare an entry point in the group
``oisi_verif.units`` whose object is a ``Unit`` subclass (or a module that
registers units when imported).
"""

from __future__ import annotations

import importlib
import logging
from importlib.metadata import entry_points

from ..errors import ConfigError
from .unit import Unit

log = logging.getLogger(__name__)

ENTRY_POINT_GROUP = "oisi_verif.units"

#: Modules whose import registers the project's own units. Model packages add theirs here.
BUILTIN_MODULES: tuple[str, ...] = (
    "oisi_verif.library.basic",
    "oisi_verif.interface.units",
    "oisi_verif.arm.units",
    "oisi_verif.control.units",
    "oisi_verif.vision.unit",
    "oisi_verif.crawling.units",
)


class _Registry:
    """Holds the name -> class map; one instance per process (see ``REGISTRY``)."""

    def __init__(self) -> None:
        self._classes: dict[str, type[Unit]] = {}
        self._loaded = False

    def register(self, cls: type[Unit]) -> type[Unit]:
        name = cls.type_name
        if not name:
            raise TypeError(f"{cls.__name__} has no type_name to register under")
        prev = self._classes.get(name)
        if prev is not None and prev is not cls and prev.__qualname__ != cls.__qualname__:
            raise TypeError(f"unit type '{name}' registered twice ({prev.__qualname__}, "
                            f"{cls.__qualname__})")
        self._classes[name] = cls
        return cls

    def load(self) -> None:
        if self._loaded:
            return
        self._loaded = True
        for mod in BUILTIN_MODULES:
            try:
                importlib.import_module(mod)
            except ModuleNotFoundError as exc:
                # a model package that is not there yet (or an optional extra not installed)
                if exc.name and (exc.name == mod or mod.startswith(exc.name + ".")):
                    continue
                raise
        for ep in entry_points(group=ENTRY_POINT_GROUP):
            try:
                obj = ep.load()
            except Exception as exc:  # a broken plug-in must not break the others
                log.warning("entry point %s of group %s failed to load: %s", ep.name,
                            ENTRY_POINT_GROUP, exc)
                continue
            if isinstance(obj, type) and issubclass(obj, Unit):
                if not obj.type_name:
                    obj.type_name = ep.name
                self.register(obj)

    def get(self, name: str, *, source: str | None = None, field: str | None = None) -> type[Unit]:
        self.load()
        try:
            return self._classes[name]
        except KeyError:
            known = ", ".join(sorted(self._classes)) or "none"
            raise ConfigError(f"unknown unit type '{name}' (registered: {known})",
                              source=source, field=field) from None

    def names(self) -> list[str]:
        self.load()
        return sorted(self._classes)


REGISTRY = _Registry()


def register_unit(cls: type[Unit]) -> type[Unit]:
    """Class decorator: register ``cls`` under ``cls.type_name``."""
    return REGISTRY.register(cls)


def get_unit_class(name: str, **where) -> type[Unit]:
    return REGISTRY.get(name, **where)
