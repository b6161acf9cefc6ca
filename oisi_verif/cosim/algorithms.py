"""Co-simulation algorithms of the Python execution: how the due units of a tick take
their inputs and step, and what a discarded step does (libcosim's ``algorithm``).

The master (:mod:`.master`) keeps time, events, observers, stop rules and the wall
clock; per tick it hands the due units' stepping tuples to an :class:`Algorithm`
(:class:`GaussSeidel` or :class:`Jacobi`) through a :class:`StepPolicy` (:class:`Strict`:
a discard is an error; :class:`Rollback`: restore and retry as two halves). A stepping
tuple is ``(do_step, plain copies, scaled copies, step multiple, unit name)``; ``hk[k]``
is the length [s] of a macro step of ``k`` base steps from ``t``, and ``[a, a + b)`` the
fraction of it to step (``a = 0, b = 1``: the whole step).
"""

from __future__ import annotations

from ..errors import SimulationError

__all__ = [
    "Algorithm",
    "GaussSeidel",
    "Jacobi",
    "ALGORITHM_CLASSES",
    "StepPolicy",
    "Strict",
    "Rollback",
]


class Algorithm:
    """Steps the due units of one tick; returns the name of a unit that discarded, or
    None. Errors other than SimulationError become one naming the unit."""

    name = ""

    def advance(self, steps, t: float, hk: dict, a: float, b: float) -> str | None:
        raise NotImplementedError


class GaussSeidel(Algorithm):
    """Each unit takes its inputs just before it steps (outputs of units already stepped
    are at the step's end)."""

    name = "gauss-seidel"

    def advance(self, steps, t, hk, a, b):
        name = ""
        try:
            if a == 0.0 and b == 1.0:
                for do_step, plain, scaled, k, name in steps:
                    for sv, si, dv, di in plain:
                        dv[di] = sv[si]
                    if scaled:
                        for sv, si, dv, di, g, o in scaled:
                            dv[di] = sv[si] * g + o
                    if do_step(t, hk[k]) is False:
                        return name
            else:
                for do_step, plain, scaled, k, name in steps:
                    transfer(plain, scaled)
                    kh = hk[k]
                    if do_step(t + a * kh, b * kh) is False:
                        return name
        except SimulationError:
            raise
        except Exception as exc:
            raise SimulationError(
                f"do_step failed: {type(exc).__name__}: {exc}", unit=name, time=t
            ) from exc
        return None


class Jacobi(Algorithm):
    """Every due unit takes its inputs (the outputs at the step's start), then all step."""

    name = "jacobi"

    def advance(self, steps, t, hk, a, b):
        name = ""
        try:
            for _, plain, scaled, _, _ in steps:
                for sv, si, dv, di in plain:
                    dv[di] = sv[si]
                for sv, si, dv, di, g, o in scaled:
                    dv[di] = sv[si] * g + o
            if a == 0.0 and b == 1.0:
                for do_step, _, _, k, name in steps:
                    if do_step(t, hk[k]) is False:
                        return name
            else:
                for do_step, _, _, k, name in steps:
                    kh = hk[k]
                    if do_step(t + a * kh, b * kh) is False:
                        return name
        except SimulationError:
            raise
        except Exception as exc:
            raise SimulationError(
                f"do_step failed: {type(exc).__name__}: {exc}", unit=name, time=t
            ) from exc
        return None


ALGORITHM_CLASSES: dict[str, type[Algorithm]] = {c.name: c for c in (GaussSeidel, Jacobi)}


class StepPolicy:
    """One tick's step through an algorithm, and what a discard does. ``counts``: the
    master (it counts ``unit_steps`` and ``rejected_steps``)."""

    def __init__(self, algorithm: Algorithm, counts):
        self.algorithm = algorithm
        self.counts = counts

    def step(self, steps, units, t: float, hk: dict) -> None:
        raise NotImplementedError


class Strict(StepPolicy):
    """A discarded step is an error (rollback off)."""

    def step(self, steps, units, t, hk):
        bad = self.algorithm.advance(steps, t, hk, 0.0, 1.0)
        if bad is not None:
            self.counts.rejected_steps += 1
            raise SimulationError(
                "discarded the step and rollback is off (it needs every unit to "
                "support get_state/set_state, and a unit that may discard to "
                "declare may_discard, or system.rollback: true)",
                unit=bad,
                time=t,
            )
        self.counts.unit_steps += len(steps)


class Rollback(StepPolicy):
    """The due units' states saved before each step; a discard restores them and retries
    the step as two halves, recursively (at most ``max_halvings``)."""

    def __init__(self, algorithm: Algorithm, counts, max_halvings: int):
        super().__init__(algorithm, counts)
        self.max_halvings = int(max_halvings)

    def step(self, steps, units, t, hk):
        self._step(steps, units, t, hk, 0.0, 1.0, 0)

    def _step(self, steps, units, t, hk, a, b, depth):
        states = [u.get_state() for u in units]
        bad = self.algorithm.advance(steps, t, hk, a, b)
        H = min(hk.values())
        if bad is None:
            self.counts.unit_steps += len(steps)
            return
        self.counts.rejected_steps += 1
        if depth >= self.max_halvings:
            raise SimulationError(
                f"discarded the step even after {depth} halvings (step {b * H:.3g} s)",
                unit=bad,
                time=t + a * H,
            )
        for u, s in zip(units, states):
            u.set_state(s)
        half = b * 0.5
        self._step(steps, units, t, hk, a, half, depth + 1)
        self._step(steps, units, t, hk, a + half, half, depth + 1)


def transfer(plain, scaled) -> None:
    """The connection copies into a unit's inputs: plain, then scaled (g x + o)."""
    for sv, si, dv, di in plain:
        dv[di] = sv[si]
    for sv, si, dv, di, g, o in scaled:
        dv[di] = sv[si] * g + o
