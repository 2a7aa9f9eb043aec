"""cffi API-mode builders: `_geoslew_f` (float32 flight build), `_geoslew_s` (float32 with
the integer kernels a core without an FPU gets, GS_SOFT_KERNELS: what Cortex-M3 runs) and
`_geoslew_d` (double).

All compile the same csrc/ that CMake builds, against the real public headers, each with
its own generated `geoslew/config.h` (rendered from cmake/geoslew_config.h.in as CMake's
configure_file does, by pyharness/_config_h.py) under build/ffi/<module>/include. Extensions are named with the full
CPython suffix (`_geoslew_f.cpython-311-...so`, py_limited_api off) whether built by
`pip install` / `pip install -e` (setuptools) or by `make setup` (`python
pyharness/_build_ffi.py`, objects under build/ffi, never in csrc/); the latter also removes
any `*.abi3.so` of an older scheme, which could otherwise be loaded instead.

    python pyharness/_build_ffi.py                 # build the three extensions into pyharness/
    python3 pyharness/_config_h.py DIR [--double|--soft]   # only write DIR/geoslew/config.h
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

from cffi import FFI

ROOT = Path(__file__).resolve().parent.parent
# GEOSLEW_COVERAGE=1 (make coverage, tools/coverage.py): -O0 with gcov instrumentation. The
# flags below come after Python's own CFLAGS (-O3), so this -O0 is the one in effect.
COVERAGE = os.environ.get("GEOSLEW_COVERAGE") == "1"
OPT_FLAGS = ["-O0", "--coverage"] if COVERAGE else ["-O2"]
HEADERS = ["build_info.h", "types.h", "quat.h", "coning.h", "natural.h", "spin.h", "plan.h", "track.h", "fsw.h",
           "elliptic.h", "asym.h", "plan_asym.h", "se2.h",
           "eigen.h", "burn.h"]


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


def _load_config_renderer():
    """pyharness/_config_h.py by path: setuptools runs this file outside the package."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("_geoslew_config_h", ROOT / "pyharness" / "_config_h.py")
    mod = importlib.util.module_from_spec(spec)
    assert spec.loader is not None
    spec.loader.exec_module(mod)
    return mod


_config_h = _load_config_renderer()
write_config = _config_h.write_config
render_config = _config_h.render_config
project_version = _config_h.project_version


def _builder(module: str, real: str, defines: list[tuple[str, str | None]]) -> FFI:
    ffi = FFI()
    config_dir = ROOT / "build" / "ffi" / module / "include"
    write_config(config_dir, real_double=(real == "double"), fixed_kernels=("GS_SOFT_KERNELS", None) in defines)
    cdef = f"typedef {real} gs_real_t;\n" + (ROOT / "pyharness" / "cdef.h").read_text()
    ffi.cdef(cdef + (FIXED_CDEF if real == "float" else ""))
    present = ["gsmath.h"] + [h for h in HEADERS if (ROOT / "include" / "geoslew" / h).exists()]
    ffi.set_source(
        f"pyharness.{module}",
        "\n".join(f'#include "geoslew/{h}"' for h in present),
        # absolute paths for the coverage builds, which compile in a directory of their own
        sources=sorted(str(p if COVERAGE else p.relative_to(ROOT)) for p in (ROOT / "csrc").glob("*.c")),
        include_dirs=[str(config_dir), str(ROOT / "include"), str(ROOT / "csrc")],
        define_macros=[],  # the configuration is in config.h
        py_limited_api=False,
        extra_compile_args=OPT_FLAGS + ["-std=c11", "-Wall"],
        extra_link_args=["--coverage"] if COVERAGE else [],
        libraries=["m"],
    )
    return ffi


ffi_float = _builder("_geoslew_f", "float", [])
ffi_soft = _builder("_geoslew_s", "float", [("GS_SOFT_KERNELS", None)])
ffi_double = _builder("_geoslew_d", "double", [("GS_REAL_DOUBLE", None)])

BUILDERS = {"_geoslew_f": ffi_float, "_geoslew_s": ffi_soft, "_geoslew_d": ffi_double}


def build_inplace() -> list[Path]:
    """Compile the three extensions under build/ffi and copy them into pyharness/."""
    import os

    out = []
    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        for module, ffi in BUILDERS.items():
            tmp = ROOT / "build" / "ffi" / module
            # setuptools wants sources relative to the project root; ffi.compile works in
            # tmpdir, so give it absolute paths (objects land under tmpdir, not in csrc/)
            kwds = ffi._assigned_source[3]
            kwds["sources"] = [str(ROOT / src) for src in kwds["sources"]]  # (already absolute under COVERAGE)
            built = Path(ffi.compile(tmpdir=str(tmp), verbose=False))
            for stale in (ROOT / "pyharness").glob(f"{module}.*.so"):
                stale.unlink()
            dest = ROOT / "pyharness" / built.name
            shutil.copy2(built, dest)
            out.append(dest)
    finally:
        os.chdir(cwd)
    return out


if __name__ == "__main__":
    for path in build_inplace():
        print(path.relative_to(ROOT))
