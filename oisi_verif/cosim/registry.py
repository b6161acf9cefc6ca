"""Unit registry: registered names -> unit classes.

Units register by import (``@register_unit``). Which modules to import comes from two
entry-point groups, so that the engine holds no list of the models built on it:

- ``oisi_verif.unit_modules``: entries named ``<type-name prefix>:<label>`` whose value
  is a module that registers units when imported; the modules of a prefix are imported
  when a unit type of that prefix is asked for (a two-mass test needs no OpenCV). The
  project's own models are declared so in pyproject.toml (``oisi.interface:contact =
  oisi_verif.interface.units``, ...); a package of the user's may add its own.
- ``oisi_verif.units``: entries whose object is a ``Unit`` subclass (or a module that
  registers units), loaded when a name is not found among the prefixes.
"""

from __future__ import annotations

import importlib
import logging
from importlib.metadata import entry_points

from ..errors import ConfigError
from .unit import Unit

log = logging.getLogger(__name__)

ENTRY_POINT_GROUP = "oisi_verif.units"
MODULES_GROUP = "oisi_verif.unit_modules"


def unit_modules() -> dict[str, tuple[str, ...]]:
    """Type-name prefix (with its trailing dot) -> the modules that register its units,
    from the entry points of ``oisi_verif.unit_modules``, in a fixed (sorted) order."""
    out: dict[str, list[str]] = {}
    for ep in sorted(entry_points(group=MODULES_GROUP), key=lambda e: e.name):
        prefix = ep.name.split(":", 1)[0].rstrip(".") + "."
        out.setdefault(prefix, []).append(ep.value)
    return {k: tuple(v) for k, v in out.items()}


class _Registry:
    """Holds the name -> class map; one instance per process (see ``REGISTRY``)."""

    def __init__(self) -> None:
        self._classes: dict[str, type[Unit]] = {}
        self._imported: set[str] = set()
        self._entry_points_loaded = False
        self._loaded = False
        self._modules: dict[str, tuple[str, ...]] | None = None

    @property
    def modules(self) -> dict[str, tuple[str, ...]]:
        if self._modules is None:
            self._modules = unit_modules()
        return self._modules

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
        for prefix, mods in self.modules.items():
            if name.startswith(prefix):
                for mod in mods:
                    self._import(mod, strict=True)

    def load(self) -> None:
        """Import every built-in unit module and the entry points (for listings)."""
        if self._loaded:
            return
        self._loaded = True
        for mods in self.modules.values():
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
            hint = ""
            if not self.modules:
                hint = (
                    f"; no entry points of '{MODULES_GROUP}' are installed (the package's "
                    "metadata is missing or stale: reinstall it, e.g. pip install -e .)"
                )
            raise ConfigError(
                f"unknown unit type '{name}' (registered: {known}){hint}",
                source=source,
                field=field,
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
