"""cffi API-mode builders: `_geoslew_f` (float32 flight build) and `_geoslew_d` (double).

Both compile the same csrc/ that CMake builds, against the real public headers.
"""

from __future__ import annotations

from pathlib import Path

from cffi import FFI

ROOT = Path(__file__).resolve().parent.parent
HEADERS = ["types.h", "quat.h", "coning.h", "natural.h", "spin.h", "plan.h", "track.h", "fsw.h"]


def _builder(module: str, real: str, defines: list[tuple[str, str | None]]) -> FFI:
    ffi = FFI()
    ffi.cdef(f"typedef {real} gs_real_t;\n" + (ROOT / "pyharness" / "cdef.h").read_text())
    present = [h for h in HEADERS if (ROOT / "include" / "geoslew" / h).exists()]
    ffi.set_source(
        f"pyharness.{module}",
        "\n".join(f'#include "geoslew/{h}"' for h in present),
        sources=sorted(str(p.relative_to(ROOT)) for p in (ROOT / "csrc").glob("*.c")),
        include_dirs=[str(ROOT / "include"), str(ROOT / "csrc")],
        define_macros=defines,
        extra_compile_args=["-O2", "-std=c11", "-Wall"],
        libraries=["m"],
    )
    return ffi


ffi_float = _builder("_geoslew_f", "float", [])
ffi_double = _builder("_geoslew_d", "double", [("GS_REAL_DOUBLE", None)])

if __name__ == "__main__":
    ffi_float.compile(verbose=False)
    ffi_double.compile(verbose=False)
