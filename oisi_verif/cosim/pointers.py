"""Pointer intrinsics for the compiled execution's generated blocks: an address (int64)
to a typed pointer, from which ``numba.carray`` rebuilds an array inside a block
(:mod:`.compiled`; one call then costs about 0.4 us whatever the number of arrays)."""

from __future__ import annotations

import numpy as np
from numba import types
from numba.extending import intrinsic

__all__ = ["f64p", "i64p", "b1p", "PTR"]


def _ptr_intrinsic(dtype):
    @intrinsic
    def ptr(typingctx, addr):
        sig = types.CPointer(dtype)(types.int64)

        def codegen(context, builder, signature, args):
            return builder.inttoptr(args[0], context.get_value_type(types.CPointer(dtype)))

        return sig, codegen

    return ptr


#: address (int64) -> typed pointer, for numba.carray in the generated blocks
f64p = _ptr_intrinsic(types.float64)
i64p = _ptr_intrinsic(types.int64)
b1p = _ptr_intrinsic(types.boolean)
#: dtype -> (pointer intrinsic, numba type name) in the generated source
PTR = {
    np.dtype(np.float64): ("f64p", "float64"),
    np.dtype(np.int64): ("i64p", "int64"),
    np.dtype(np.bool_): ("b1p", "boolean"),
}
