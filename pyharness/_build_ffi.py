"""cffi API-mode builders: `_geoslew_f` (float32 flight build), `_geoslew_s` (float32 with
the integer kernels a core without an FPU gets, GS_SOFT_KERNELS: what Cortex-M3 runs) and
`_geoslew_d` (double).

All compile the same csrc/ that CMake builds, against the real public headers.
"""

from __future__ import annotations

import os
from pathlib import Path

from cffi import FFI

ROOT = Path(__file__).resolve().parent.parent
# GEOSLEW_COVERAGE=1 (make coverage, tools/coverage.py): -O0 with gcov instrumentation. The
# flags below come after Python's own CFLAGS (-O3), so this -O0 is the one in effect.
COVERAGE = os.environ.get("GEOSLEW_COVERAGE") == "1"
OPT_FLAGS = ["-O0", "--coverage"] if COVERAGE else ["-O2"]
HEADERS = ["types.h", "quat.h", "coning.h", "natural.h", "spin.h", "plan.h", "track.h", "fsw.h"]


# The math layer's integer kernels exist in the float32 builds only.
FIXED_CDEF = """
typedef int32_t gs_q30_t;
gs_q30_t gs_fx_from_real(float x, int32_t e);
float gs_fx_to_real(gs_q30_t v, int32_t e);
void gs_fx_sincos(float x, float *s, float *c);
void gs_fx_qmul(const float p[4], const float q[4], float o[4]);
void gs_fx_qrotate(const float q[4], const float v[3], float o[3]);
float gs_fx_atan2_unit(float y, float x);
float gs_fx_sqrt(float x);
"""


def _builder(module: str, real: str, defines: list[tuple[str, str | None]]) -> FFI:
    ffi = FFI()
    cdef = f"typedef {real} gs_real_t;\n" + (ROOT / "pyharness" / "cdef.h").read_text()
    ffi.cdef(cdef + (FIXED_CDEF if real == "float" else ""))
    present = ["gsmath.h"] + [h for h in HEADERS if (ROOT / "include" / "geoslew" / h).exists()]
    ffi.set_source(
        f"pyharness.{module}",
        "\n".join(f'#include "geoslew/{h}"' for h in present),
        # absolute paths for the coverage builds, which compile in a directory of their own
        sources=sorted(str(p if COVERAGE else p.relative_to(ROOT)) for p in (ROOT / "csrc").glob("*.c")),
        include_dirs=[str(ROOT / "include"), str(ROOT / "csrc")],
        define_macros=defines,
        extra_compile_args=OPT_FLAGS + ["-std=c11", "-Wall"],
        extra_link_args=["--coverage"] if COVERAGE else [],
        libraries=["m"],
    )
    return ffi


ffi_float = _builder("_geoslew_f", "float", [])
ffi_soft = _builder("_geoslew_s", "float", [("GS_SOFT_KERNELS", None)])
ffi_double = _builder("_geoslew_d", "double", [("GS_REAL_DOUBLE", None)])

if __name__ == "__main__":
    for f in (ffi_float, ffi_soft, ffi_double):
        f.compile(verbose=False)
