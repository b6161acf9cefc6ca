"""One native call per FMU step: SetReal + DoStep + GetReal from a block of addresses.

A ctypes call costs about 0.3-0.7 us; a co-simulation step of an FMU takes three FMI
calls (set the inputs, step, get the outputs). This module compiles, with numba, two
functions (``step(p, t, h)`` and ``refresh(p)``) that make those calls from a parameter
block of addresses, so that ``FmuUnit.do_step`` crosses from Python to native code once,
through numba's dispatcher with three scalar arguments (cheaper than one ctypes call).
They are compiled on first import and cached on disk by numba (a few seconds once per
machine, then well under a second per process). Importing this module needs numba and a 64-bit host
(it raises ``ImportError`` otherwise); ``FmuUnit`` imports it only for FMUs whose
variables are all 64-bit reals, and keeps its plain ctypes path when it cannot: both
paths give bit-identical results.

Parameter block (int64 array whose address is ``p``), one per FMU instance::

    P_VERSION  2 or 3 (FMI major version)
    P_SET, P_STEP, P_GET   addresses of fmi2SetReal/fmi3SetFloat64, DoStep, Get...
    P_INSTANCE             the fmi2Component / fmi3Instance
    P_IN_VR, P_IN_N, P_IN_VALUES, P_IN_NVALUES     inputs (value references, counts, values)
    P_OUT_VR, P_OUT_N, P_OUT_VALUES, P_OUT_NVALUES outputs and locals
    P_NO_PRIOR             noSetFMUStatePriorToCurrentPoint (0/1)
    P_FLAGS, P_LAST        FMI 3.0 only: address of 3 bytes (eventHandlingNeeded,
                           terminateSimulation, earlyReturn) and of lastSuccessfulTime

Return value: 0 accepted, ``DISCARDED``
(fmi2Discard, fmi3Discard or an early return), ``TERMINATE`` (the FMU asked to stop),
``NO_INSTANCE`` (no instance: before setup or after terminate), otherwise
``100 * phase + status`` with phase 1 set, 2 step, 3 get.

Pointers travel as 64-bit integers: on the 64-bit ABIs (System V, Windows x64, AAPCS64)
an integer and a pointer argument are passed the same way; fmi3Boolean goes as a 32-bit
0/1, which satisfies every convention for a C ``bool`` argument.
"""

from __future__ import annotations

import ctypes

from llvmlite import ir
from numba import njit, types
from numba.extending import intrinsic

if ctypes.sizeof(ctypes.c_void_p) != 8:  # pragma: no cover - 32-bit host
    raise ImportError("native FMU stepping needs a 64-bit host")

(
    P_VERSION,
    P_SET,
    P_STEP,
    P_GET,
    P_INSTANCE,
    P_IN_VR,
    P_IN_N,
    P_IN_VALUES,
    P_IN_NVALUES,
    P_OUT_VR,
    P_OUT_N,
    P_OUT_VALUES,
    P_OUT_NVALUES,
    P_NO_PRIOR,
    P_FLAGS,
    P_LAST,
) = range(16)
P_SIZE = 16
DISCARDED = 2
TERMINATE = 299
NO_INSTANCE = 399


_i64, _i32, _dbl = ir.IntType(64), ir.IntType(32), ir.DoubleType()
_t64 = types.int64


@intrinsic
def _call4(typingctx, fn, a, b, c, d):
    """status = fn(a, b, c, d): fmi2SetReal/fmi2GetReal(instance, vr, nvr, values)."""

    def codegen(context, builder, sig, args):
        f = builder.inttoptr(args[0], ir.FunctionType(_i32, [_i64] * 4).as_pointer())
        return builder.call(f, args[1:])

    return types.int32(_t64, _t64, _t64, _t64, _t64), codegen


@intrinsic
def _call5(typingctx, fn, a, b, c, d, e):
    """status = fn(a, b, c, d, e): fmi3SetFloat64/fmi3GetFloat64(..., values, nValues)."""

    def codegen(context, builder, sig, args):
        f = builder.inttoptr(args[0], ir.FunctionType(_i32, [_i64] * 5).as_pointer())
        return builder.call(f, args[1:])

    return types.int32(_t64, _t64, _t64, _t64, _t64, _t64), codegen


@intrinsic
def _step2(typingctx, fn, inst, t, h, no_prior):
    """status = fmi2DoStep(instance, t, h, noSetFMUStatePriorToCurrentPoint)."""

    def codegen(context, builder, sig, args):
        fnty = ir.FunctionType(_i32, [_i64, _dbl, _dbl, _i32])
        f = builder.inttoptr(args[0], fnty.as_pointer())
        return builder.call(f, [args[1], args[2], args[3], builder.trunc(args[4], _i32)])

    return types.int32(_t64, _t64, types.float64, types.float64, _t64), codegen


@intrinsic
def _step3(typingctx, fn, inst, t, h, no_prior, p_event, p_term, p_early, p_last):
    """status = fmi3DoStep(instance, t, h, noSetPrior, &event, &terminate, &early, &last)."""

    def codegen(context, builder, sig, args):
        fnty = ir.FunctionType(_i32, [_i64, _dbl, _dbl, _i32, _i64, _i64, _i64, _i64])
        f = builder.inttoptr(args[0], fnty.as_pointer())
        return builder.call(
            f, [args[1], args[2], args[3], builder.trunc(args[4], _i32)] + list(args[5:])
        )

    return types.int32(
        _t64, _t64, types.float64, types.float64, _t64, _t64, _t64, _t64, _t64
    ), codegen


@intrinsic
def _load_u8(typingctx, addr):
    """The byte at ``addr`` (an fmi3Boolean flag), as 0/1."""

    def codegen(context, builder, sig, args):
        ptr = builder.inttoptr(args[0], ir.IntType(8).as_pointer())
        return builder.zext(builder.load(ptr), _i32)

    return types.int32(_t64), codegen


@intrinsic
def _load(typingctx, addr, k):
    """The int64 at ``addr + 8 k`` (a field of the parameter block)."""

    def codegen(context, builder, sig, args):
        ptr = builder.inttoptr(args[0], _i64.as_pointer())
        return builder.load(builder.gep(ptr, [args[1]]))

    return types.int64(_t64, _t64), codegen


@njit(cache=True)
def _exchange(p, inst, fmi3, f_fn, f_n, f_vr, f_values, f_nvalues, fail):
    """One Set (inputs) or Get (outputs) call for all the variables of a block, given
    the block's fields in the parameter block; 0, or ``fail`` + the FMI status of a
    failure."""
    n = _load(p, f_n)
    if n > 0:
        if fmi3:
            st = _call5(
                _load(p, f_fn), inst, _load(p, f_vr), n, _load(p, f_values), _load(p, f_nvalues)
            )
        else:
            st = _call4(_load(p, f_fn), inst, _load(p, f_vr), n, _load(p, f_values))
        if st > 1:
            return fail + st
    return 0


@njit(types.int32(types.int64, types.int64, types.boolean), cache=True)
def _set_inputs(p, inst, fmi3):
    """One Set call for all inputs; 0, or 100 + the FMI status of a failure."""
    return _exchange(p, inst, fmi3, P_SET, P_IN_N, P_IN_VR, P_IN_VALUES, P_IN_NVALUES, 100)


@njit(types.int32(types.int64, types.int64, types.boolean), cache=True)
def _get_outputs(p, inst, fmi3):
    """One Get call for all outputs; 0, or 300 + the FMI status of a failure."""
    return _exchange(p, inst, fmi3, P_GET, P_OUT_N, P_OUT_VR, P_OUT_VALUES, P_OUT_NVALUES, 300)


# Called from Python through numba's dispatcher (three scalars: cheaper than a ctypes
# call), holding the GIL like any C extension (pythonfmu FMUs re-enter it safely).
@njit(types.int32(types.int64, types.float64, types.float64), cache=True)
def step(p, t, h):
    """Set the inputs, doStep from ``t`` [s] over ``h`` [s], get the outputs; see the codes."""
    inst = _load(p, P_INSTANCE)
    if inst == 0:
        return NO_INSTANCE
    fmi3 = _load(p, P_VERSION) == 3
    code = _set_inputs(p, inst, fmi3)
    if code:
        return code
    if fmi3:
        flags = _load(p, P_FLAGS)
        st = _step3(
            _load(p, P_STEP),
            inst,
            t,
            h,
            _load(p, P_NO_PRIOR),
            flags,
            flags + 1,
            flags + 2,
            _load(p, P_LAST),
        )
        if st == 2 or (st < 2 and _load_u8(flags + 2) != 0):
            return DISCARDED
        if st > 1:
            return 200 + st
        if _load_u8(flags + 1) != 0:
            return TERMINATE
    else:
        st = _step2(_load(p, P_STEP), inst, t, h, _load(p, P_NO_PRIOR))
        if st == 2:
            return DISCARDED
        if st > 1:
            return 200 + st
    return _get_outputs(p, inst, fmi3)


@njit(types.int32(types.int64), cache=True)
def refresh(p):
    """Set the inputs and get the outputs again (direct feed-through); see the codes."""
    inst = _load(p, P_INSTANCE)
    if inst == 0:
        return NO_INSTANCE
    fmi3 = _load(p, P_VERSION) == 3
    code = _set_inputs(p, inst, fmi3)
    if code:
        return code
    return _get_outputs(p, inst, fmi3)
