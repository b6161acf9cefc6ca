"""Illumination of the scene: the LED of the vision module and a uniform ambient light.

Photometric units: luminous intensity [cd], illuminance [lx = lm/m^2].

The LED is a point source at ``position_E`` on the end effector emitting into a cone
about ``axis_E``. Its intensity at an angle ``theta`` from the axis is
``I(theta) = I_0 cos^m(theta)`` for ``theta <= theta_c`` and 0 outside (``m = 1`` is a
Lambertian emitter, the usual bare LED). The illuminance it gives on a surface point at
distance ``r`` whose normal makes the angle ``theta_i`` with the direction to the LED is
the inverse-square cosine law

    E_led = I(theta) cos(theta_i) / r^2          (0 when the surface faces away).

The ambient light is a uniform diffuse illuminance ``E_amb`` on every surface (a dark
on-orbit scene has ``E_amb ~ 0``; an office ~ 300 lx). Shadows and inter-reflections
are not modelled (a marker on a flat module face cannot shadow itself).

Default LED (an assumption, the paper names no part): a 1 W white power LED of about
95 lm with a Lambertian pattern, ``Phi = pi I_0`` so ``I_0 = 30 cd``, cut at 60 deg by
its reflector; at the 0.1-0.5 m working range it gives 3000-120 lx on axis.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Led", "Lighting"]


@dataclass(frozen=True)
class Led:
    """Point LED on the end effector (frame E). ``intensity_cd`` is ``I_0`` [cd]."""

    intensity_cd: float = 30.0
    half_angle: float = np.radians(60.0)
    exponent: float = 1.0
    position_E: tuple[float, float, float] = (0.0, 0.0, 0.0)
    axis_E: tuple[float, float, float] = (0.0, 0.0, 1.0)

    def intensity(self, cos_theta: np.ndarray) -> np.ndarray:
        """``I(theta)`` [cd] from ``cos(theta)`` to the LED axis (cone, ``cos^m`` profile)."""
        c = np.clip(cos_theta, 0.0, 1.0)
        inside = cos_theta >= np.cos(self.half_angle)
        return np.where(inside, self.intensity_cd * c**self.exponent, 0.0)


@dataclass(frozen=True)
class Lighting:
    """LED (on or off) and a uniform ambient illuminance ``ambient_lux`` [lx]."""

    led: Led = Led()
    led_on: bool = True
    ambient_lux: float = 0.0

    def illuminance(self, X_W: np.ndarray, n_W: np.ndarray, T_E_W: np.ndarray) -> np.ndarray:
        """Illuminance [lx] at surface points ``X_W`` ``(N, 3)`` with unit normals ``n_W``.

        ``n_W`` is ``(3,)`` (one plane) or ``(N, 3)``; ``T_E_W`` places the LED.
        """
        X_W = np.asarray(X_W, dtype=float)
        E = np.full(X_W.shape[0], float(self.ambient_lux))
        if not self.led_on or self.led.intensity_cd <= 0.0:
            return E
        p_led = T_E_W[:3, :3] @ np.asarray(self.led.position_E) + T_E_W[:3, 3]
        a_led = T_E_W[:3, :3] @ np.asarray(self.led.axis_E, dtype=float)
        a_led = a_led / np.linalg.norm(a_led)
        d = X_W - p_led  # LED -> surface
        r2 = np.einsum("ij,ij->i", d, d)
        r = np.sqrt(r2)
        cos_theta = (d @ a_led) / r
        n = np.broadcast_to(np.asarray(n_W, dtype=float), X_W.shape)
        cos_i = -np.einsum("ij,ij->i", d, n) / r  # normal towards the LED is lit
        E_led = self.led.intensity(cos_theta) * np.clip(cos_i, 0.0, None) / r2
        return E + E_led
