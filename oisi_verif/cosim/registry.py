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

#: Type-name prefix -> modules whose import registers the project's own units. Only the
#: modules of the prefix asked for are imported (a two-mass test needs no OpenCV).
BUILTIN_MODULES: dict[str, tuple[str, ...]] = {
    "oisi.lib.": ("oisi_verif.library.basic", "oisi_verif.library.bench"),
    "oisi.interface.": ("oisi_verif.interface.units", "oisi_verif.interface.design_unit"),
    "oisi.arm.": ("oisi_verif.arm.units",),
    "oisi.control.": ("oisi_verif.control.units",),
    "oisi.vision.": ("oisi_verif.vision.unit", "oisi_verif.vision.pbvs"),
    "oisi.crawling.": ("oisi_verif.crawling.units",),
}


class _Registry:
    """Holds the name -> class map; one instance per process (see ``REGISTRY``)."""

    def __init__(self) -> None:
        self._classes: dict[str, type[Unit]] = {}
        self._imported: set[str] = set()
        self._entry_points_loaded = False
        self._loaded = False

    def register(self, cls: type[Unit]) -> type[Unit]:
        name = cls.type_name
        if not name:
            raise TypeError(f"{cls.__name__} has no type_name to register under")
        prev = self._classes.get(name)
        if prev is not None and prev is not cls and prev.__qualname__ != cls.__qualname__:
            raise TypeError(
                f"unit type '{name}' registered twice ({prev.__qualname__}, {cls.__qualname__})"
            )
        self._classes[name] = cls
        return cls

    def _import(self, mod: str, *, strict: bool) -> None:
        if mod in self._imported:
            return
        self._imported.add(mod)
        try:
            importlib.import_module(mod)
        except ModuleNotFoundError as exc:
            # a layer that is not part of this installation
            if exc.name and (exc.name == mod or mod.startswith(exc.name + ".")):
                return
            if strict:
                raise
            log.warning("units of %s unavailable: %s", mod, exc)
        except Exception as exc:
            if strict:
                raise
            log.warning("units of %s unavailable: %s: %s", mod, type(exc).__name__, exc)

    def load_prefix(self, name: str) -> None:
        for prefix, mods in BUILTIN_MODULES.items():
            if name.startswith(prefix):
                for mod in mods:
                    self._import(mod, strict=True)

    def load(self) -> None:
        """Import every built-in unit module and the entry points (for listings)."""
        if self._loaded:
            return
        self._loaded = True
        for mods in BUILTIN_MODULES.values():
            for mod in mods:
                self._import(mod, strict=False)
        self.load_entry_points()

    def load_entry_points(self) -> None:
        if self._entry_points_loaded:
            return
        self._entry_points_loaded = True
        for ep in entry_points(group=ENTRY_POINT_GROUP):
            try:
                obj = ep.load()
            except Exception as exc:  # a broken plug-in must not break the others
                log.warning(
                    "entry point %s of group %s failed to load: %s", ep.name, ENTRY_POINT_GROUP, exc
                )
                continue
            if isinstance(obj, type) and issubclass(obj, Unit):
                if not obj.type_name:
                    obj.type_name = ep.name
                self.register(obj)

    def get(self, name: str, *, source: str | None = None, field: str | None = None) -> type[Unit]:
        if name not in self._classes:
            self.load_prefix(name)
        if name not in self._classes:
            self.load_entry_points()
        if name not in self._classes:
            self.load()
        try:
            return self._classes[name]
        except KeyError:
            known = ", ".join(sorted(self._classes)) or "none"
            raise ConfigError(
                f"unknown unit type '{name}' (registered: {known})", source=source, field=field
            ) from None

    def names(self) -> list[str]:
        self.load()
        return sorted(self._classes)


REGISTRY = _Registry()


def register_unit(cls: type[Unit]) -> type[Unit]:
    """Class decorator: register ``cls`` under ``cls.type_name``."""
    return REGISTRY.register(cls)


def get_unit_class(name: str, **where) -> type[Unit]:
    return REGISTRY.get(name, **where)
