"""One C call per FMU step: SetReal + DoStep + GetReal from a block of addresses.

A ctypes call costs about 0.3-0.7 us; a co-simulation step of an FMU takes three FMI
calls (set the inputs, step, get the outputs). This module compiles, with numba, two
C-callable functions (``step`` and ``refresh``) that make those calls from a parameter
block, so that ``FmuUnit.do_step`` crosses from Python to C once. The functions are
compiled on first use and cached on disk by numba (about 2 s once per machine, then a
fraction of a second per process). Importing this module needs numba and a 64-bit host
(it raises ``ImportError`` otherwise); ``FmuUnit`` imports it only for FMUs whose
variables are all 64-bit reals, and keeps its plain ctypes path when it cannot: both
paths give bit-identical results.

Parameter block ``p`` (int64), one per FMU instance::

    P_VERSION  2 or 3 (FMI major version)
    P_SET, P_STEP, P_GET   addresses of fmi2SetReal/fmi3SetFloat64, DoStep, Get...
    P_INSTANCE             the fmi2Component / fmi3Instance
    P_IN_VR, P_IN_N, P_IN_VALUES, P_IN_NVALUES     inputs (value references, counts, values)
    P_OUT_VR, P_OUT_N, P_OUT_VALUES, P_OUT_NVALUES outputs and locals
    P_NO_PRIOR             noSetFMUStatePriorToCurrentPoint (0/1)
    P_FLAGS, P_LAST        FMI 3.0 only: address of 3 bytes (eventHandlingNeeded,
                           terminateSimulation, earlyReturn) and of lastSuccessfulTime

``d`` (float64): ``d[0]`` = t, ``d[1]`` = h [s]. Return value: 0 accepted, ``DISCARDED``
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
from numba import cfunc, types
from numba.extending import intrinsic

if ctypes.sizeof(ctypes.c_void_p) != 8:  # pragma: no cover - 32-bit host
    raise ImportError("native FMU stepping needs a 64-bit host")

(P_VERSION, P_SET, P_STEP, P_GET, P_INSTANCE, P_IN_VR, P_IN_N, P_IN_VALUES, P_IN_NVALUES,
 P_OUT_VR, P_OUT_N, P_OUT_VALUES, P_OUT_NVALUES, P_NO_PRIOR, P_FLAGS, P_LAST) = range(16)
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
        return builder.call(f, [args[1], args[2], args[3], builder.trunc(args[4], _i32)]
                            + list(args[5:]))
    return types.int32(_t64, _t64, types.float64, types.float64, _t64, _t64, _t64, _t64,
                       _t64), codegen


@intrinsic
def _load_u8(typingctx, addr):
    """The byte at ``addr`` (an fmi3Boolean flag), as 0/1."""
    def codegen(context, builder, sig, args):
        ptr = builder.inttoptr(args[0], ir.IntType(8).as_pointer())
        return builder.zext(builder.load(ptr), _i32)
    return types.int32(_t64), codegen


_SIG = types.int32(types.CPointer(types.int64), types.CPointer(types.float64))


@cfunc(_SIG, cache=True, nopython=True)
def _step(p, d):
    inst = p[P_INSTANCE]
    if inst == 0:
        return NO_INSTANCE
    fmi3 = p[P_VERSION] == 3
    if p[P_IN_N] > 0:
        if fmi3:
            st = _call5(p[P_SET], inst, p[P_IN_VR], p[P_IN_N], p[P_IN_VALUES], p[P_IN_NVALUES])
        else:
            st = _call4(p[P_SET], inst, p[P_IN_VR], p[P_IN_N], p[P_IN_VALUES])
        if st > 1:
            return 100 + st
    if fmi3:
        flags = p[P_FLAGS]
        st = _step3(p[P_STEP], inst, d[0], d[1], p[P_NO_PRIOR], flags, flags + 1, flags + 2,
                    p[P_LAST])
        if st == 2 or (st < 2 and _load_u8(flags + 2) != 0):
            return DISCARDED
        if st > 1:
            return 200 + st
        if _load_u8(flags + 1) != 0:
            return TERMINATE
    else:
        st = _step2(p[P_STEP], inst, d[0], d[1], p[P_NO_PRIOR])
        if st == 2:
            return DISCARDED
        if st > 1:
            return 200 + st
    if p[P_OUT_N] > 0:
        if fmi3:
            st = _call5(p[P_GET], inst, p[P_OUT_VR], p[P_OUT_N], p[P_OUT_VALUES],
                        p[P_OUT_NVALUES])
        else:
            st = _call4(p[P_GET], inst, p[P_OUT_VR], p[P_OUT_N], p[P_OUT_VALUES])
        if st > 1:
            return 300 + st
    return 0


@cfunc(_SIG, cache=True, nopython=True)
def _refresh(p, d):
    inst = p[P_INSTANCE]
    if inst == 0:
        return NO_INSTANCE
    fmi3 = p[P_VERSION] == 3
    if p[P_IN_N] > 0:
        if fmi3:
            st = _call5(p[P_SET], inst, p[P_IN_VR], p[P_IN_N], p[P_IN_VALUES], p[P_IN_NVALUES])
        else:
            st = _call4(p[P_SET], inst, p[P_IN_VR], p[P_IN_N], p[P_IN_VALUES])
        if st > 1:
            return 100 + st
    if p[P_OUT_N] > 0:
        if fmi3:
            st = _call5(p[P_GET], inst, p[P_OUT_VR], p[P_OUT_N], p[P_OUT_VALUES],
                        p[P_OUT_NVALUES])
        else:
            st = _call4(p[P_GET], inst, p[P_OUT_VR], p[P_OUT_N], p[P_OUT_VALUES])
        if st > 1:
            return 300 + st
    return 0


# No argtypes: callers pass prebuilt c_void_p objects and ctypes converts nothing.
# CFUNCTYPE releases the GIL during the call, as ctypes does for the FMI functions.
_PROTO = ctypes.CFUNCTYPE(ctypes.c_int32)
step = _PROTO(_step.address)
"""``step(p, d)``: set the inputs, doStep from d[0] over d[1], get the outputs."""
refresh = _PROTO(_refresh.address)
"""``refresh(p, d)``: set the inputs, get the outputs (direct feed-through)."""
