"""Bad-input cases for include/geoslew/build_info.h (merged by tests/test_c_bad_inputs.py)."""

from __future__ import annotations

from test_c_bad_inputs import SENTINEL_BYTE, Spec, set_arg, struct


def _u32(b):
    p = b.ffi.new("uint32_t *")
    b.ffi.buffer(p)[:] = SENTINEL_BYTE * 4
    return p


def _zeroed(i: int):
    def m(b, a):
        b.ffi.buffer(a[i])[:] = b"\0" * b.ffi.sizeof(a[i][0])
    return m


SPECS: dict[str, Spec] = {
    # no input to get wrong but the pointer (test_null_pointers); an output already holding
    # zeros must still be filled in
    "gs_build_info": Spec(lambda b: [struct(b, "gs_build_info_t *")], (0,),
                          [("info pre-zeroed", _zeroed(0), "GS_OK")]),
    "gs_sizeof": Spec(lambda b: [1, _u32(b)], (1,),
                      [(f"type_id={v}", set_arg(0, v), "GS_ERR_RANGE")
                       for v in (0, -1, -2**31, 2**31 - 1, lambda b: int(b.lib.GS_SIZEOF_COUNT) + 1)]),
}
