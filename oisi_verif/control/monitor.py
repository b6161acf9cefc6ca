"""Docking monitor: the quasi-static part of the contact force and the contact phase.

``oisi.control.docking_monitor`` reads the processed contact wrench F_r (world axes at the
tool origin, from ``oisi.arm.ft_sensor``) and outputs

- ``F_qs.*``: the wrench averaged over the last ``window`` seconds (a causal boxcar).
  Contact transients shorter than the window (the impact when a guide vertex lands, a
  vertex slipping over an edge) are averaged out; what stays is the quasi-static force
  the controller presses with. The docking metrics split the peak of |F_z| into the
  impact peak (the raw force just after first contact) and the quasi-static peak (the
  peak of this average);
- ``in_contact``: latched from the first sample with a contact (input ``n_contacts``,
  the contact model's count of force-carrying contacts), so that a metric window opened
  by it stays open; ``t_contact``: the time since then [s] (with a stop rule on
  ``docked``, its final value is the docking duration from first contact).

Nothing here feeds back into the loop: it is a monitor, stepped at the sensor's rate.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..arm.units import WRENCH
from ..cosim.compiled import KernelStep
from ..cosim.registry import register_unit
from ..cosim.unit import Causality, Input, Output, Parameter, Unit, Vector
from ..errors import ConfigError

__all__ = ["DockingMonitor"]


@register_unit
class DockingMonitor(Unit):
    """Quasi-static contact force (boxcar average) and contact phase of a docking run."""

    type_name = "oisi.control.docking_monitor"
    feedthrough = {}
    state_attributes = ("_buf", "_sum", "_k", "_tf")

    window = Parameter(0.05, unit="s", description="averaging window of the quasi-static force")
    rate = Parameter(1000.0, unit="Hz", description="sampling rate (the unit's step is 1/rate)")

    F_r = Vector(Causality.INPUT, "F_r", WRENCH, 0.0, unit="N|N.m",
                 description="processed contact wrench, world axes at the tool origin")

    n_contacts = Input(0.0, unit="1", description="contacts carrying force (contact model)")

    F_qs = Vector(Causality.OUTPUT, "F_qs", WRENCH, 0.0, unit="N|N.m",
                  description="F_r averaged over the window")
    in_contact = Output(False, type="boolean", description="latched: contact has begun")
    t_contact = Output(0.0, unit="s", description="time since the first contact")

    def setup(self, parameters):
        super().setup(parameters)
        n = int(round(self.window * self.rate))
        if n < 1:
            raise ConfigError(f"window = {self.window} s is shorter than one sample at "
                              f"{self.rate} Hz", field=f"{self.name}.window")
        self._n = n

    def initialize(self, t0):
        self._buf = np.zeros((self._n, 6))
        self._sum = np.zeros(6)
        self._k = np.zeros(1, dtype=np.int64)     # samples taken (ring index = k mod n)
        self._out = np.zeros(6)
        self._tf = np.array([math.nan])        # time of the first contact [s]
        self.F_qs = np.zeros(6)
        self._i_in = DockingMonitor.F_r.index
        self._i_out = DockingMonitor.F_qs.index

    def do_step(self, t, h):
        v = self.v
        i = self._i_in
        _boxcar(self._buf, self._sum, self._k, np.array(v[i:i + 6]), self._out)
        o = self._i_out
        v[o:o + 6] = self._out.tolist()
        tn = t + h
        tf = self._tf
        if math.isnan(tf[0]) and self.n_contacts > 0.5:
            tf[0] = tn
        if not math.isnan(tf[0]):
            self.in_contact = True
            self.t_contact = tn - tf[0]
        return True

    def kernel_step(self, x):
        """The step of :meth:`do_step` over ``x`` (:func:`_monitor_kernel`)."""
        cls = type(self)
        return KernelStep(_monitor_kernel, (
            self._i_in, self._i_out, cls.n_contacts.index, cls.in_contact.index,
            cls.t_contact.index, self._buf, self._sum, self._k, self._out, self._tf))


@njit(cache=True)
def _monitor_kernel(t, h, x, i_in, i_out, i_n, i_in_contact, i_t_contact, buf, acc, k, out,
                    tf):
    """:meth:`DockingMonitor.do_step` over the unit's value array ``x`` (the compiled
    execution, :mod:`oisi_verif.cosim.compiled`)."""
    _boxcar(buf, acc, k, x[i_in:i_in + 6], out)
    x[i_out:i_out + 6] = out
    tn = t + h
    if math.isnan(tf[0]) and x[i_n] > 0.5:
        tf[0] = tn
    if not math.isnan(tf[0]):
        x[i_in_contact] = 1.0
        x[i_t_contact] = tn - tf[0]
    return 0


@njit(cache=True)
def _boxcar(buf, acc, k, x, out):
    """Running mean of the last len(buf) samples (ring buffer, running sum)."""
    n = buf.shape[0]
    j = k[0] % n
    for c in range(6):
        acc[c] += x[c] - buf[j, c]
        buf[j, c] = x[c]
    k[0] += 1
    m = min(k[0], n)
    for c in range(6):
        out[c] = acc[c] / m
