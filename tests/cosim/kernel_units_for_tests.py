"""Units with kernel steps (the compiled execution), for the engine's tests.

``test.kernel.integrator``: y <- y + h (a u + b) sin-free arithmetic, the same in the
kernel and in ``do_step``; a step counter drives the fallback (``fallback_every``), an
error code (``fail_at``) and a NaN output (``nan_at``).
``test.kernel.hooked``: a unit whose step is a Python ``prepare`` that reads its input,
a kernel, a Python ``finish`` and a compiled ``post`` -- the shape of the arm and the
controllers, where Pinocchio is called between compiled parts.
``test.kernel.python_only``: no kernel (the compiled execution must refuse the system).
"""

import math

import numpy as np
from numba import njit

from oisi_verif.cosim.kernel import KernelStep
from oisi_verif.cosim.registry import register_unit
from oisi_verif.cosim.unit import Input, Output, Parameter, Unit


@njit(cache=True)
def _integrate(t, h, x, i_u, i_y, i_n, a, b, every, fail_at, nan_at, count):
    if every > 0 and (count[0] + 1) % every == 0:
        return 1  # this step in Python
    if t >= fail_at:
        return 3  # StepCode.INVALID: on_code raises
    count[0] += 1
    x[i_y] = x[i_y] + h * (a * x[i_u] + b)
    if t >= nan_at:
        x[i_y] = math.nan
    x[i_n] = count[0]
    return 0


@register_unit
class Integrator(Unit):
    type_name = "test.kernel.integrator"
    feedthrough = {}
    state_attributes = ("_count",)
    a = Parameter(1.0)
    b = Parameter(0.0)
    fallback_every = Parameter(0, type="integer")
    fail_at = Parameter(math.inf)
    nan_at = Parameter(math.inf)
    u = Input(0.0)
    y = Output(0.0)
    n = Output(0, type="integer")

    def initialize(self, t0):
        self._count = np.zeros(1, dtype=np.int64)
        self.python_steps = 0

    def do_step(self, t, h):
        if t >= self.fail_at:
            raise ValueError("failing on purpose")
        self._count[0] += 1
        self.python_steps += 1
        self.y = self.y + h * (self.a * self.u + self.b)
        if t >= self.nan_at:
            self.y = math.nan
        self.n = int(self._count[0])
        return True

    def kernel_step(self, x):
        cls = type(self)

        def on_code(code, t, h):
            raise ValueError("failing on purpose")

        return KernelStep(
            _integrate,
            (
                cls.u.index,
                cls.y.index,
                cls.n.index,
                float(self.a),
                float(self.b),
                int(self.fallback_every),
                float(self.fail_at),
                float(self.nan_at),
                self._count,
            ),
            on_code=on_code,
        )


@njit(cache=True)
def _hooked_kernel(t, h, x, i_y, buf, state):
    state[0] += h * buf[0]
    x[i_y] = state[0]
    return 0


@njit(cache=True)
def _hooked_post(t, h, x, i_z, sq):
    x[i_z] = sq[0]
    return 0


@register_unit
class Hooked(Unit):
    """y = integral of 2 u (2 u taken in Python before the kernel); z = y^2 (in Python
    after it, published by a compiled continuation)."""

    type_name = "test.kernel.hooked"
    feedthrough = {}
    state_attributes = ()
    u = Input(0.0)
    y = Output(0.0)
    z = Output(0.0)

    def initialize(self, t0):
        self._state = np.zeros(1)

    def do_step(self, t, h):
        self._state[0] += h * (2.0 * self.u)
        self.y = float(self._state[0])
        self.z = self.y * self.y
        return True

    def kernel_step(self, x):
        cls = type(self)
        buf, sq = np.zeros(1), np.zeros(1)

        def prepare(t, h):
            buf[0] = 2.0 * x[cls.u.index]

        def finish(t, h):
            y = float(x[cls.y.index])
            sq[0] = y * y

        return KernelStep(
            _hooked_kernel,
            (cls.y.index, buf, self._state),
            prepare=prepare,
            finish=finish,
            post=_hooked_post,
            post_args=(cls.z.index, sq),
        )


@register_unit
class PythonOnly(Unit):
    type_name = "test.kernel.python_only"
    feedthrough = {}
    u = Input(0.0)
    y = Output(0.0)

    def do_step(self, t, h):
        self.y = self.u


@njit(cache=False)
def _broken(t, h, x, i_y):
    x[i_y] = len(object())  # numba cannot type this
    return 0


@register_unit
class Broken(Unit):
    """A kernel numba cannot compile."""

    type_name = "test.kernel.broken"
    feedthrough = {}
    u = Input(0.0)
    y = Output(0.0)

    def do_step(self, t, h):
        self.y = self.u

    def kernel_step(self, x):
        return KernelStep(_broken, (type(self).y.index,))


@njit(cache=True)
def _only_kernel(t, h, x, i_u, i_y, i_n, acc, n, discard_at):
    if t >= discard_at and h > 0.0015:
        return 2  # DISCARD: only steps of at most 1.5 ms
    if n[0] % 4 == 3:
        return 1  # FALLBACK: this step in Python
    acc[0] += h * x[i_u]
    n[0] += 1
    x[i_y] = acc[0]
    x[i_n] = n[0]
    return 0


@register_unit
class KernelOnly(Unit):
    """A unit with a kernel step and no ``do_step``: both executions run the kernel; every
    4th step goes through the named Python phase ``_in_python``; from ``discard_at`` on a
    step longer than 1.5 ms is discarded (rollback halves it). State: two arrays."""

    type_name = "test.kernel.only"
    feedthrough = {}
    state_attributes = ("_acc", "_n")
    may_discard = True
    discard_at = Parameter(math.inf)
    u = Input(0.0)
    y = Output(0.0)
    n = Output(0, type="integer")

    def initialize(self, t0):
        self._acc, self._n = np.zeros(1), np.zeros(1, dtype=np.int64)
        self.python_steps = 0

    def _in_python(self, t, h):
        self.python_steps += 1
        self._acc[0] += h * self.u
        self._n[0] += 1
        self.y = float(self._acc[0])
        self.n = int(self._n[0])

    def kernel_step(self, x):
        cls = type(self)
        return KernelStep(
            _only_kernel,
            (cls.u.index, cls.y.index, cls.n.index, self._acc, self._n, float(self.discard_at)),
            fallback=self._in_python,
        )
