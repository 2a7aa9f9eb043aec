"""Render geoslew/config.h from cmake/geoslew_config.h.in as CMake's configure_file(@ONLY)
does, for builds that do not go through CMake: the cffi extensions (pyharness/_build_ffi.py),
fuzzing and coverage harnesses, a hand-written Makefile. Standard library only, so the
system python3 can run it:

    python3 pyharness/_config_h.py DIR [--double | --soft] [--no-fsw-asym] [--no-fsw-eigen] [--no-fsw-optimal]
                                       [--no-fsw-qf-rate-limit]   # writes DIR/geoslew/config.h

--double: gs_real_t is double (GS_CONFIG_REAL_DOUBLE 1); --soft: float32 with the integer
kernels (GS_CONFIG_FIXED_KERNELS 1, what GS_SOFT_KERNELS selects and what Cortex-M3 runs).
--no-fsw-asym / --no-fsw-eigen / --no-fsw-optimal / --no-fsw-qf-rate-limit: the flight module
without the asymmetric natural-motion family / the eigen-axis controller / the optimal execution
of natural motion / the saturation-aware quaternion feedback to a spin state (w_lim_qf)
(GS_CONFIG_FSW_ASYM / _EIGEN / _OPTIMAL / _QF_RATE_LIMIT 0; CMake's GS_FSW_ASYM=OFF /
GS_FSW_EIGEN=OFF / GS_FSW_OPTIMAL=OFF / GS_FSW_QF_RATE_LIMIT=OFF); all are on by default.
Compile with -I DIR before -I include; do not also pass -DGS_REAL_DOUBLE/-DGS_SOFT_KERNELS
(harmless when they agree, a #error when they contradict the header).
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TEMPLATE = ROOT / "cmake" / "geoslew_config.h.in"


def project_version() -> str:
    """The version in CMakeLists.txt's project() (the one source of the C version)."""
    m = re.search(r"project\(geoslew VERSION (\d+\.\d+\.\d+)", (ROOT / "CMakeLists.txt").read_text())
    if m is None:
        raise RuntimeError("CMakeLists.txt: no project(geoslew VERSION x.y.z)")
    return m.group(1)


def render_config(real_double: bool, fixed_kernels: bool, fsw_asym: bool = True, fsw_eigen: bool = True,
                  fsw_optimal: bool = True, fsw_qf_rate_limit: bool = True) -> str:
    """The template with its #cmakedefine01 flags and @VARIABLES@ substituted."""
    if real_double and fixed_kernels:
        raise ValueError("the integer kernels exist in the float32 builds only")
    version = project_version()
    major, minor, patch = version.split(".")
    values = {"PROJECT_VERSION": version, "PROJECT_VERSION_MAJOR": major, "PROJECT_VERSION_MINOR": minor,
              "PROJECT_VERSION_PATCH": patch}
    flags = {"GS_CONFIG_REAL_DOUBLE": real_double, "GS_CONFIG_FIXED_KERNELS": fixed_kernels,
             "GS_CONFIG_FSW_ASYM": fsw_asym, "GS_CONFIG_FSW_EIGEN": fsw_eigen,
             "GS_CONFIG_FSW_OPTIMAL": fsw_optimal, "GS_CONFIG_FSW_QF_RATE_LIMIT": fsw_qf_rate_limit}
    text = TEMPLATE.read_text()
    text = re.sub(r"^#cmakedefine01 (\w+)$", lambda m: f"#define {m.group(1)} {int(flags[m.group(1)])}", text,
                  flags=re.M)
    text = re.sub(r"@(\w+)@", lambda m: values[m.group(1)], text)
    if "#cmakedefine" in text or "@" in re.sub(r"@(file|brief|param|return)", "", text):
        raise RuntimeError(f"{TEMPLATE}: a template variable this renderer does not know")
    return text


def write_config(include_dir: Path, real_double: bool, fixed_kernels: bool, fsw_asym: bool = True,
                 fsw_eigen: bool = True, fsw_optimal: bool = True, fsw_qf_rate_limit: bool = True) -> Path:
    """Write include_dir/geoslew/config.h (only when its content changes)."""
    path = Path(include_dir) / "geoslew" / "config.h"
    text = render_config(real_double, fixed_kernels, fsw_asym, fsw_eigen, fsw_optimal, fsw_qf_rate_limit)
    if not path.exists() or path.read_text() != text:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return path


if __name__ == "__main__":
    args = sys.argv[1:]
    dirs = [a for a in args if not a.startswith("--")]
    flags = {"--double", "--soft", "--no-fsw-asym", "--no-fsw-eigen", "--no-fsw-optimal", "--no-fsw-qf-rate-limit"}
    if len(dirs) != 1 or not set(args) - set(dirs) <= flags or {"--double", "--soft"} <= set(args):
        raise SystemExit("usage: python3 pyharness/_config_h.py DIR [--double | --soft] [--no-fsw-asym] [--no-fsw-eigen] "
                         "[--no-fsw-optimal] [--no-fsw-qf-rate-limit]")
    print(write_config(Path(dirs[0]), "--double" in args, "--soft" in args, "--no-fsw-asym" not in args,
                       "--no-fsw-eigen" not in args, "--no-fsw-optimal" not in args,
                       "--no-fsw-qf-rate-limit" not in args))
