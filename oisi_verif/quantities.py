"""Units of measure at the edges: conversion of file/CLI values (mm, deg, ...) to SI.

Inside the program every quantity is SI (m, s, N, rad, kg). Requirement thresholds,
scenario parameters and metric outputs may be given in edge units; this table says
how to get to SI. A unit not in the table is accepted only where it matches the
target unit exactly (factor 1).
"""

from __future__ import annotations

import math

#: unit -> (factor to SI, SI unit)
TABLE: dict[str, tuple[float, str]] = {
    "m": (1.0, "m"),
    "mm": (1e-3, "m"),
    "cm": (1e-2, "m"),
    "um": (1e-6, "m"),
    "rad": (1.0, "rad"),
    "deg": (math.pi / 180.0, "rad"),
    "mrad": (1e-3, "rad"),
    "s": (1.0, "s"),
    "ms": (1e-3, "s"),
    "N": (1.0, "N"),
    "kN": (1e3, "N"),
    "N.m": (1.0, "N.m"),
    "Nm": (1.0, "N.m"),
    "kg": (1.0, "kg"),
    "g": (1e-3, "kg"),
    "Hz": (1.0, "Hz"),
    "N/m": (1.0, "N/m"),
    "m/s": (1.0, "m/s"),
    "mm/s": (1e-3, "m/s"),
    "rad/s": (1.0, "rad/s"),
    "deg/s": (math.pi / 180.0, "rad/s"),
    "1": (1.0, "1"),
    "": (1.0, "1"),
    "%": (0.01, "1"),
    "bool": (1.0, "1"),
    "px": (1.0, "px"),
    "fps": (1.0, "Hz"),
    "A": (1.0, "A"),
    "V": (1.0, "V"),
    "T": (1.0, "T"),
    "mT": (1e-3, "T"),
    "m/m": (1.0, "1"),
    "m/rad": (1.0, "m/rad"),
    "mm/deg": (1e-3 / (math.pi / 180.0), "m/rad"),
    "dB": (1.0, "dB"),
}


def to_si(unit: str) -> tuple[float, str]:
    """(factor, SI unit) for ``unit``; unknown units map to themselves with factor 1."""
    return TABLE.get(unit, (1.0, unit))


def known(unit: str) -> bool:
    return unit in TABLE


def factor(src: str, dst: str) -> float:
    """Multiply a value in ``src`` by this to get it in ``dst``; ``ValueError`` if the
    dimensions differ (``mm`` -> ``m`` is 1e-3; ``m`` -> ``mm`` is 1e3)."""
    fs, ss = to_si(src)
    fd, sd = to_si(dst)
    if ss != sd:
        raise ValueError(f"cannot convert {src or 'dimensionless'} to {dst or 'dimensionless'}")
    return fs / fd
