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

The zero shift is estimated at the start ("tare") as the mean of F_s - G_est(R) over
``tare_samples`` samples after the first ``tare_delay`` ones (let a payload that starts
swinging settle), taken in free space and at rest; until the tare is done F_r is zero. With ``tare_samples = 0`` the given ``zero_shift_est`` is used instead.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit
from scipy.signal import butter, sosfilt_zi

from ..cosim.kernel import FALLBACK, OK
from ..rotations import quat_rot
from .dynamics import cross

__all__ = ["FTSensorParams", "FTSensorModel", "payload_gravity_wrench", "shift_wrench"]


@dataclass(frozen=True)
class FTSensorParams:
    """Sensor and processing parameters (SI). Vectors are tuples (frozen)."""

    rate: float = 1000.0  # [Hz]
    noise_force: float = 0.05  # [N] sigma
    noise_torque: float = 0.002  # [N m] sigma
    filter_order: int = 2
    cutoff: float = 200.0  # [Hz]
    zero_shift: tuple = (0.0,) * 6  # [N, N m] in S
    payload_mass: float = 1.0  # [kg] true
    payload_com: tuple = (0.0, 0.0, 0.043)  # [m] in S, true
    payload_mass_est: float = 1.0  # [kg] used by the compensation
    payload_com_est: tuple = (0.0, 0.0, 0.043)  # [m] in S, used by the compensation
    tool_offset: tuple = (0.0, 0.0, 0.086)  # [m] tool origin in S
    gravity: tuple = (0.0, 0.0, -9.81)  # [m/s^2] world
    tare_samples: int = 20
    tare_delay: int = 0  # samples skipped before the tare
    zero_shift_est: tuple = (0.0,) * 6

    def __post_init__(self):
        if self.rate <= 0:
            raise ValueError(f"rate = {self.rate} Hz: expected > 0")
        if self.filter_order < 0:
            raise ValueError(f"filter_order = {self.filter_order}: expected >= 0")
        if self.filter_order and not 0 < self.cutoff < 0.5 * self.rate:
            raise ValueError(
                f"cutoff = {self.cutoff} Hz: expected between 0 and the Nyquist "
                f"frequency {0.5 * self.rate} Hz"
            )
        if self.noise_force < 0 or self.noise_torque < 0:
            raise ValueError("noise sigmas must be >= 0")
        if self.tare_samples < 0 or self.tare_delay < 0:
            raise ValueError(
                f"tare_samples = {self.tare_samples}, tare_delay = {self.tare_delay}: expected >= 0"
            )


def payload_gravity_wrench(
    R: np.ndarray, mass: float, com_s: np.ndarray, g: np.ndarray
) -> np.ndarray:
    """Wrench [N, N m] that a payload of ``mass`` with centre of mass ``com_s`` (sensor
    frame) exerts on the sensor under gravity ``g`` (world) at orientation ``R``: in S."""
    f_s = R.T @ (mass * g)
    return np.concatenate([f_s, cross(com_s, f_s)])


def shift_wrench(w: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Move the reduction point of wrench ``w`` = (f, tau) by ``r`` (new point = old + r):
    tau' = tau - r x f (same axes)."""
    f = w[:3]
    return np.concatenate([f, w[3:] - cross(r, f)])


@njit(cache=True)
def _rot_wxyz(q, R):
    """Rotation matrix of the quaternion q = (w, x, y, z) (normalised)."""
    if not quat_rot(q[0], q[1], q[2], q[3], R):
        raise ValueError("zero quaternion on tool.quat")


@njit(cache=True)
def _cross(a, b, out):
    out[0] = a[1] * b[2] - a[2] * b[1]
    out[1] = a[2] * b[0] - a[0] * b[2]
    out[2] = a[0] * b[1] - a[1] * b[0]


@njit(cache=True)
def _sample_kernel(flags, inp, noise, P, sos, zi, zi_unit, out):
    """One sample. ``inp`` = wrench (6), tool position (3, unused), quaternion w,x,y,z (4),
    tool acceleration (6). ``P`` = m, m_est, g (3), com (3), com_est (3), r_t (3), shift (6),
    shift_est (6). ``flags`` = (transmitted, filter start, tare). ``out`` = F_s (6, S),
    F_r (6, tool axes at the tool origin), F_r (6, world axes at the tool origin),
    F_s - G_est (6, S; for the tare)."""
    transmitted, start, tare = flags[0], flags[1], flags[2]
    m, m_est = P[0], P[1]
    g, com, com_est, r_t = P[2:5], P[5:8], P[8:11], P[11:14]
    shift, shift_est = P[14:20], P[20:26]
    R = np.empty((3, 3))
    _rot_wxyz(inp[9:13], R)
    f = np.empty(3)
    tau = np.empty(3)
    tmp = np.empty(3)
    if transmitted:
        # wrench of the payload on the sensor, world axes about the sensor origin
        for i in range(3):
            f[i] = inp[i]
            tau[i] = inp[3 + i]
    else:
        # contact wrench on the payload at the tool origin + payload gravity and inertia
        rt = np.empty(3)
        rc = np.empty(3)
        for i in range(3):
            rt[i] = R[i, 0] * r_t[0] + R[i, 1] * r_t[1] + R[i, 2] * r_t[2]
            rc[i] = R[i, 0] * com[0] + R[i, 1] * com[1] + R[i, 2] * com[2]
        d = rc - rt
        _cross(inp[16:19], d, tmp)
        fm = np.empty(3)
        for i in range(3):
            fm[i] = m * (g[i] - (inp[13 + i] + tmp[i]))
            f[i] = inp[i] + fm[i]
        _cross(rt, inp[0:3], tmp)
        t2 = np.empty(3)
        _cross(rc, fm, t2)
        for i in range(3):
            tau[i] = inp[3 + i] + tmp[i] + t2[i]
    x = np.empty(6)
    for i in range(3):
        x[i] = R[0, i] * f[0] + R[1, i] * f[1] + R[2, i] * f[2] + shift[i] + noise[i]
        x[3 + i] = (
            R[0, i] * tau[0] + R[1, i] * tau[1] + R[2, i] * tau[2] + shift[3 + i] + noise[3 + i]
        )
    ns = sos.shape[0]
    if ns > 0:
        if start:
            for k in range(ns):
                for c in range(6):
                    zi[k, 0, c] = zi_unit[k, 0] * x[c]
                    zi[k, 1, c] = zi_unit[k, 1] * x[c]
        for k in range(ns):
            b0, b1, b2, a1, a2 = sos[k, 0], sos[k, 1], sos[k, 2], sos[k, 4], sos[k, 5]
            for c in range(6):
                y = b0 * x[c] + zi[k, 0, c]
                zi[k, 0, c] = b1 * x[c] - a1 * y + zi[k, 1, c]
                zi[k, 1, c] = b2 * x[c] - a2 * y
                x[c] = y
    # processing: gravity compensation with the payload model, zero-shift removal
    for i in range(3):
        tmp[i] = R[2, i] * m_est * g[2] + R[1, i] * m_est * g[1] + R[0, i] * m_est * g[0]
    Gt = np.empty(3)
    _cross(com_est, tmp, Gt)
    for i in range(3):
        out[i] = x[i]
        out[3 + i] = x[3 + i]
        out[18 + i] = x[i] - tmp[i]
        out[21 + i] = x[3 + i] - Gt[i]
    for i in range(12):
        out[6 + i] = 0.0
    if tare:
        return
    fr = np.empty(3)
    tr = np.empty(3)
    for i in range(3):
        fr[i] = out[18 + i] - shift_est[i]
        tr[i] = out[21 + i] - shift_est[3 + i]
    _cross(r_t, fr, tmp)
    for i in range(3):
        out[6 + i] = fr[i]
        out[9 + i] = tr[i] - tmp[i]
    for i in range(3):
        out[12 + i] = R[i, 0] * out[6] + R[i, 1] * out[7] + R[i, 2] * out[8]
        out[15 + i] = R[i, 0] * out[9] + R[i, 1] * out[10] + R[i, 2] * out[11]


_NOISE_BLOCK = 256


@njit(cache=True)
def sensor_unit_kernel(
    t, h, x, i_in, i_out, rate, noisy, flags, noise, kn, P, sos, zi, zi_unit, out, zero6
):
    """One sample of the F/T sensor unit over its value array ``x`` (the compiled
    execution, :mod:`oisi_verif.cosim.compiled`): :func:`_sample_kernel` on the input
    block ``x[i_in:i_in + 19]``, outputs into ``x[i_out:i_out + 18]``. Returns 1 (the
    Python step does it: FALLBACK) during the tare, when the noise block is used up, or
    when ``h`` is not the sample period; else OK."""
    if abs(h * rate - 1.0) > 1e-6 or flags[2]:
        return FALLBACK
    if noisy:
        k = kn[0]
        if k >= noise.shape[0]:
            return FALLBACK
        kn[0] = k + 1
        _sample_kernel(flags, x[i_in : i_in + 19], noise[k], P, sos, zi, zi_unit, out)
    else:
        _sample_kernel(flags, x[i_in : i_in + 19], zero6, P, sos, zi, zi_unit, out)
    flags[1] = False
    x[i_out : i_out + 18] = out[:18]
    return OK


class FTSensorModel:
    """Sample-by-sample sensor + processing; get_state/set_state (arrays in place) are the
    unit's rollback state.

    ``transmitted = False``: the input wrench is the contact wrench on the payload (world
    axes at the tool origin) and the payload's gravity and inertia are added here.
    ``transmitted = True``: the input is the wrench the payload exerts on the sensor (world
    axes about the sensor origin), as computed by a contact model that carries the payload
    as its own body; nothing is added.
    """

    def __init__(self, p: FTSensorParams, rng: np.random.Generator, transmitted: bool = False):
        self.p = p
        self.rng = rng
        self.transmitted = bool(transmitted)
        self._g = np.asarray(p.gravity, dtype=float)
        self._shift = np.asarray(p.zero_shift, dtype=float)
        self._com = np.asarray(p.payload_com, dtype=float)
        self._com_est = np.asarray(p.payload_com_est, dtype=float)
        self._r_t = np.asarray(p.tool_offset, dtype=float)
        self._sigma = np.array([p.noise_force] * 3 + [p.noise_torque] * 3)
        self._noisy = bool(self._sigma.any())
        if p.filter_order:
            self._sos = butter(p.filter_order, p.cutoff, fs=p.rate, output="sos")
            self._zi_unit = sosfilt_zi(self._sos)
        else:
            self._sos = np.zeros((0, 6))
            self._zi_unit = np.zeros((0, 2))
        self._zi = np.zeros((self._sos.shape[0], 2, 6))
        self._n_tare = 0
        self._n_skip = 0
        self._tare_sum = np.zeros(6)
        self.shift_est = (
            np.asarray(p.zero_shift_est, dtype=float) if p.tare_samples == 0 else np.zeros(6)
        )
        self.out = np.zeros(24)
        self._zero6 = np.zeros(6)
        self._P = np.concatenate(
            [
                [p.payload_mass, p.payload_mass_est],
                self._g,
                self._com,
                self._com_est,
                self._r_t,
                self._shift,
                self.shift_est,
            ]
        )
        # transmitted, filter start, tare running
        self._flags = np.array([self.transmitted, True, p.tare_samples > 0])
        # the noise block and the index of its next row (arrays: shared with the kernel)
        self._kn = np.array([_NOISE_BLOCK], dtype=np.int64)
        self._noise = np.zeros((_NOISE_BLOCK, 6))

    def kernel_args(self) -> tuple:
        """The model's arguments of :func:`sensor_unit_kernel` after ``rate``."""
        return (
            self._noisy,
            self._flags,
            self._noise,
            self._kn,
            self._P,
            self._sos,
            self._zi,
            self._zi_unit,
            self.out,
            self._zero6,
        )

    #: the arrays the kernel changes: restored in place (the kernel keeps them)
    _STATE_ARRAYS = ("_flags", "_noise", "_kn", "_zi", "out", "_P", "_tare_sum")

    def get_state(self):
        """A copy of the model's state: its arrays, the tare counts and estimate, the
        noise generator's state."""
        import copy

        return (
            {a: getattr(self, a).copy() for a in self._STATE_ARRAYS},
            self._n_tare,
            self._n_skip,
            self.shift_est.copy(),
            copy.deepcopy(self.rng.bit_generator.state),
        )

    def set_state(self, state) -> None:
        """Restore :meth:`get_state`, the arrays in place."""
        import copy

        arrays, self._n_tare, self._n_skip, shift, rng = state
        for a, val in arrays.items():
            getattr(self, a)[...] = val
        self.shift_est = shift.copy()
        self.rng.bit_generator.state = copy.deepcopy(rng)

    @property
    def tare_done(self) -> bool:
        return self._n_tare >= self.p.tare_samples

    def step(self, inp: np.ndarray) -> np.ndarray:
        """One sensor cycle from the packed input (wrench 6, tool position 3, tool
        quaternion w,x,y,z 4, tool acceleration 6); returns the packed output (F_s in S,
        F_r in tool axes at the tool origin, F_r in world axes at the tool origin, each 6).
        During the tare F_r is zero."""
        if self._noisy:
            # drawn in blocks (the same stream as one draw per sample, far cheaper)
            kn = self._kn
            if kn[0] >= _NOISE_BLOCK:
                self._noise[:] = self._sigma * self.rng.standard_normal((_NOISE_BLOCK, 6))
                kn[0] = 0
            noise = self._noise[kn[0]]
            kn[0] += 1
        else:
            noise = self._zero6
        f = self._flags
        tare = f[2]
        _sample_kernel(f, inp, noise, self._P, self._sos, self._zi, self._zi_unit, self.out)
        f[1] = False
        if tare:
            if self._n_skip < self.p.tare_delay:
                self._n_skip += 1
                return self.out[:18]
            self._tare_sum += self.out[18:24]
            self._n_tare += 1
            if self._n_tare >= self.p.tare_samples:
                self.shift_est = self._tare_sum / self._n_tare
                self._P[20:26] = self.shift_est
                f[2] = False
        return self.out[:18]

    def sample(self, wrench: np.ndarray, R: np.ndarray, acc: np.ndarray | None = None):
        """Convenience form of :meth:`step`: returns (F_s, F_r tool axes, F_r world axes)."""
        inp = np.zeros(19)
        inp[0:6] = wrench
        inp[9:13] = _quat_wxyz(R)
        if acc is not None:
            inp[13:19] = acc
        o = self.step(inp)
        return o[0:6].copy(), o[6:12].copy(), o[12:18].copy()


def _quat_wxyz(R: np.ndarray) -> np.ndarray:
    from .model import quat_wxyz

    return quat_wxyz(np.asarray(R, dtype=float))
