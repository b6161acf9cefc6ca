"""6-axis force/torque sensor model and the paper's processing stage (Section IV-B, Fig. 6).

Measurement, in the sensor frame S (origin on the measuring plane, axes = tool axes)::

    W_load = [ R^T (F_c + m (g - a_c)) ;
               R^T (tau_c + r_t x F_c + r_c x m (g - a_c)) ]        (r_t, r_c in world axes)
    F_s    = LPF( W_load + zero_shift + noise )

``F_c, tau_c``: contact wrench acting on the payload at the tool origin, world axes;
``m``: payload mass (the active interface beyond the measuring plane); ``r_t``, ``r_c``:
tool origin and payload centre of mass measured from the sensor origin; ``g``: gravity;
``a_c = a_tool + alpha x (r_c - r_t)``: the payload centre of mass acceleration (the
centripetal term and the payload's own rotational inertia are neglected: < 1e-3 N at
docking speeds). ``R``: sensor orientation in world. Noise: white, Gaussian, from a seeded
``numpy.random.Generator``. LPF: a digital Butterworth low-pass (``filter_order``,
``cutoff``), as the sensor electronics apply, started at the steady state of the first
sample so that it shows no start-up transient.

Processing (what the paper calls the additional processing that yields F_r)::

    G_est(R)   = gravity wrench of the payload model (m_est, r_c,est) at orientation R
    F_r,S      = F_s - G_est(R) - zero_shift_est
    F_r        = F_r,S moved to the tool origin (tool axes);  F_r_world = same, world axes

The zero shift is estimated at the start ("tare") as the mean of F_s - G_est(R) over the
first ``tare_samples`` samples, which must be taken in free space; during the tare F_r is
zero. With ``tare_samples = 0`` the given ``zero_shift_est`` is used instead.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.signal import butter, sosfilt_zi

from .dynamics import cross

__all__ = ["FTSensorParams", "FTSensorModel", "payload_gravity_wrench", "shift_wrench"]


@dataclass(frozen=True)
class FTSensorParams:
    """Sensor and processing parameters (SI). Vectors are tuples (frozen)."""

    rate: float = 1000.0                       # [Hz]
    noise_force: float = 0.05                  # [N] sigma
    noise_torque: float = 0.002                # [N m] sigma
    filter_order: int = 2
    cutoff: float = 200.0                      # [Hz]
    zero_shift: tuple = (0.0,) * 6             # [N, N m] in S
    payload_mass: float = 1.0                  # [kg] true
    payload_com: tuple = (0.0, 0.0, 0.043)     # [m] in S, true
    payload_mass_est: float = 1.0              # [kg] used by the compensation
    payload_com_est: tuple = (0.0, 0.0, 0.043) # [m] in S, used by the compensation
    tool_offset: tuple = (0.0, 0.0, 0.086)     # [m] tool origin in S
    gravity: tuple = (0.0, 0.0, -9.81)         # [m/s^2] world
    tare_samples: int = 20
    zero_shift_est: tuple = (0.0,) * 6

    def __post_init__(self):
        if self.rate <= 0:
            raise ValueError(f"rate = {self.rate} Hz: expected > 0")
        if self.filter_order < 0:
            raise ValueError(f"filter_order = {self.filter_order}: expected >= 0")
        if self.filter_order and not 0 < self.cutoff < 0.5 * self.rate:
            raise ValueError(f"cutoff = {self.cutoff} Hz: expected between 0 and the Nyquist "
                             f"frequency {0.5 * self.rate} Hz")
        if self.noise_force < 0 or self.noise_torque < 0:
            raise ValueError("noise sigmas must be >= 0")
        if self.tare_samples < 0:
            raise ValueError(f"tare_samples = {self.tare_samples}: expected >= 0")


def payload_gravity_wrench(R: np.ndarray, mass: float, com_s: np.ndarray,
                           g: np.ndarray) -> np.ndarray:
    """Wrench [N, N m] that a payload of ``mass`` with centre of mass ``com_s`` (sensor
    frame) exerts on the sensor under gravity ``g`` (world) at orientation ``R``: in S."""
    f_s = R.T @ (mass * g)
    return np.concatenate([f_s, cross(com_s, f_s)])


def shift_wrench(w: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Move the reduction point of wrench ``w`` = (f, tau) by ``r`` (new point = old + r):
    tau' = tau - r x f (same axes)."""
    f = w[:3]
    return np.concatenate([f, w[3:] - cross(r, f)])


class FTSensorModel:
    """Sample-by-sample sensor + processing. Deep-copyable (the unit's rollback state)."""

    def __init__(self, p: FTSensorParams, rng: np.random.Generator):
        self.p = p
        self.rng = rng
        self._g = np.asarray(p.gravity, dtype=float)
        self._shift = np.asarray(p.zero_shift, dtype=float)
        self._com = np.asarray(p.payload_com, dtype=float)
        self._com_est = np.asarray(p.payload_com_est, dtype=float)
        self._r_t = np.asarray(p.tool_offset, dtype=float)
        self._sigma = np.array([p.noise_force] * 3 + [p.noise_torque] * 3)
        if p.filter_order:
            self._sos = butter(p.filter_order, p.cutoff, fs=p.rate, output="sos")
            self._zi_unit = sosfilt_zi(self._sos)
            self._zi = np.zeros((self._sos.shape[0], 2, 6))
        else:
            self._sos = None
        self._started = False
        self._n_tare = 0
        self._tare_sum = np.zeros(6)
        self.shift_est = (np.asarray(p.zero_shift_est, dtype=float) if p.tare_samples == 0
                          else np.zeros(6))

    # ------------------------------------------------------------ measurement
    def load_wrench(self, wrench_c: np.ndarray, R: np.ndarray,
                    acc: np.ndarray | None = None) -> np.ndarray:
        """Noise-free, unfiltered wrench on the sensor, in S [N, N m]."""
        p = self.p
        f_c = wrench_c[:3]
        r_t = R @ self._r_t
        r_c = R @ self._com
        a_c = np.zeros(3) if acc is None else acc[:3] + cross(acc[3:], r_c - r_t)
        f_m = p.payload_mass * (self._g - a_c)
        f = f_c + f_m
        tau = wrench_c[3:] + cross(r_t, f_c) + cross(r_c, f_m)
        return np.concatenate([R.T @ f, R.T @ tau])

    def _filter(self, x: np.ndarray) -> np.ndarray:
        if self._sos is None:
            return x
        sos, zi = self._sos, self._zi
        if not self._started:
            # start at the steady state of the first sample: no start-up transient
            self._zi = self._zi_unit[:, :, None] * x[None, None, :]
            zi = self._zi
        y = x
        for k in range(sos.shape[0]):
            b0, b1, b2, _, a1, a2 = sos[k]
            out = b0 * y + zi[k, 0]
            zi[k, 0] = b1 * y - a1 * out + zi[k, 1]
            zi[k, 1] = b2 * y - a2 * out
            y = out
        return y

    def measure(self, wrench_c: np.ndarray, R: np.ndarray,
                acc: np.ndarray | None = None) -> np.ndarray:
        """One raw sample F_s in S [N, N m] (advances the noise generator and the filter)."""
        x = self.load_wrench(wrench_c, R, acc) + self._shift
        if self._sigma.any():
            x = x + self._sigma * self.rng.standard_normal(6)
        y = self._filter(x)
        self._started = True
        return y

    # ------------------------------------------------------------- processing
    def compensate(self, F_s: np.ndarray, R: np.ndarray) -> np.ndarray:
        """F_s minus the payload-model gravity wrench (no zero-shift removal), in S."""
        G = payload_gravity_wrench(R, self.p.payload_mass_est, self._com_est, self._g)
        return F_s - G

    @property
    def tare_done(self) -> bool:
        return self._n_tare >= self.p.tare_samples

    def sample(self, wrench_c: np.ndarray, R: np.ndarray, acc: np.ndarray | None = None):
        """One sensor cycle: returns (F_s in S, F_r at the tool in tool axes, F_r at the tool
        in world axes)."""
        F_s = self.measure(wrench_c, R, acc)
        comp = self.compensate(F_s, R)
        if not self.tare_done:
            self._tare_sum += comp
            self._n_tare += 1
            if self.tare_done:
                self.shift_est = self._tare_sum / self._n_tare
            return F_s, np.zeros(6), np.zeros(6)
        F_r_s = comp - self.shift_est
        F_r_tool = shift_wrench(F_r_s, self._r_t)
        F_r_world = np.concatenate([R @ F_r_tool[:3], R @ F_r_tool[3:]])
        return F_s, F_r_tool, F_r_world
