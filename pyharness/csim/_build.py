"""cffi builder of the harness-side compiled plant (pyharness/csim/plant_rhs.c), module
`pyharness.csim._plant_c`. Not flight code: the flight library is csrc/."""

from __future__ import annotations

from pathlib import Path

from cffi import FFI

ROOT = Path(__file__).resolve().parent.parent.parent

ffi_plant = FFI()
CDEF = """
void gsh_plant_rk4(const double *c, const double *h, double *y, double step, int n);
void gsh_plant_disturbances(const double *c, const double *h, const double *y, double *out);
"""
ffi_plant.cdef(CDEF)
ffi_plant.set_source("pyharness.csim._plant_c", CDEF, sources=["pyharness/csim/plant_rhs.c"],
                     extra_compile_args=["-O2", "-std=c11"], libraries=["m"])

if __name__ == "__main__":
    ffi_plant.compile(tmpdir=str(ROOT), verbose=False)
