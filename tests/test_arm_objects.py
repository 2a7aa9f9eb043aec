"""The CMake builds: ARM Cortex-M3 / M4F objects and the host static, shared and double builds.

`make test` runs `make host double arm` before pytest. When a build directory is missing
these tests FAIL (never skip) and say which make target produces it.

ARM checks (arm-none-eabi-nm / -readelf on build/cortex-m{3,4f}/libgeoslew.a):
- no heap: malloc, calloc, realloc, free (and newlib's _malloc_r & co.) are never referenced;
- no double precision in the float flight build: no __aeabi_d* helper, no __aeabi_f2d /
  __aeabi_d2f conversion, no double libm call (sin, cos, sqrt, atan2, ...);
- the M4F objects use the hard-float ABI with the single-precision FPU
  (Tag_ABI_VFP_args: VFP registers, Tag_FP_arch present, Tag_ABI_HardFP_use: SP only);
  the M3 objects are soft float (no FP attributes);
- every public function declared in include/geoslew/*.h is defined in both archives, and
  the archives are newer than the sources (otherwise they are stale: run `make arm`).
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
BUILD = ROOT / "build"
CORES = ("cortex-m3", "cortex-m4f")
HEAP = {"malloc", "calloc", "realloc", "free", "_malloc_r", "_calloc_r", "_realloc_r", "_free_r",
        "aligned_alloc", "memalign", "posix_memalign", "sbrk", "_sbrk", "_sbrk_r"}
DOUBLE_LIBM = {"sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sqrt", "exp", "log", "log10",
               "pow", "fabs", "floor", "ceil", "fmod", "hypot", "sincos", "round", "trunc", "fmin", "fmax"}


def _tool(name: str) -> str:
    path = shutil.which(name)
    if path is None:
        pytest.fail(f"{name} not found: run `make arm` (it installs the ARM toolchain through apt)")
    return path


def _archive(core: str) -> Path:
    lib = BUILD / core / "libgeoslew.a"
    if not lib.exists():
        pytest.fail(f"{lib.relative_to(ROOT)} is missing: run `make arm` first (make test does)")
    return lib


def _sources() -> list[Path]:
    return sorted((ROOT / "csrc").glob("*.[ch]")) + sorted((ROOT / "include" / "geoslew").glob("*.h"))


def _nm(lib: Path) -> dict[str, list[tuple[str, str]]]:
    """object -> [(type, symbol)] from arm-none-eabi-nm."""
    txt = subprocess.run([_tool("arm-none-eabi-nm"), str(lib)], capture_output=True, text=True, check=True).stdout
    objs: dict[str, list[tuple[str, str]]] = {}
    cur = None
    for line in txt.splitlines():
        if line.endswith(":") and not line.startswith(" "):
            cur = line[:-1]
            objs[cur] = []
            continue
        parts = line.split()
        if cur is not None and len(parts) >= 2:
            objs[cur].append((parts[-2], parts[-1]))
    return objs


def header_functions() -> set[str]:
    names = set()
    for h in (ROOT / "include" / "geoslew").glob("*.h"):
        names |= set(re.findall(r"^\s*(?:gs_status_t|const char \*)\s*(gs_\w+)\s*\(", h.read_text(), re.M))
    return names


@pytest.mark.parametrize("core", CORES)
def test_arm_archive_is_fresh_and_complete(core):
    lib = _archive(core)
    newest = max(_sources(), key=lambda p: p.stat().st_mtime)
    assert lib.stat().st_mtime >= newest.stat().st_mtime, (
        f"{lib.relative_to(ROOT)} is older than {newest.relative_to(ROOT)}: run `make arm`")
    defined = {s for syms in _nm(lib).values() for t, s in syms if t == "T"}
    missing = sorted(header_functions() - defined)
    assert not missing, f"public functions not in {core} archive: {missing}"


@pytest.mark.parametrize("core", CORES)
def test_arm_no_heap_and_no_double_precision(core):
    objs = _nm(_archive(core))
    assert objs, "no objects in the archive"
    bad = []
    for obj, syms in objs.items():
        for t, s in syms:
            if t != "U":
                continue
            if s in HEAP:
                bad.append(f"{obj}: heap call {s}")
            if s.startswith("__aeabi_d") or s in ("__aeabi_f2d", "__aeabi_d2f", "__extendsfdf2", "__truncdfsf2"):
                bad.append(f"{obj}: double-precision helper {s}")
            if s in DOUBLE_LIBM:
                bad.append(f"{obj}: double libm call {s}")
    assert not bad, "\n".join(bad)


def _attributes(lib: Path) -> dict[str, str]:
    txt = subprocess.run([_tool("arm-none-eabi-readelf"), "-A", str(lib)], capture_output=True, text=True,
                         check=True).stdout
    return {m.group(1): m.group(2) for m in re.finditer(r"^File: \S+\((\S+)\)\n(.*?)(?=^File: |\Z)", txt, re.M | re.S)}


def test_m4f_objects_are_hard_float_single_precision():
    attrs = _attributes(_archive("cortex-m4f"))
    assert attrs
    for obj, a in attrs.items():
        assert "Tag_ABI_VFP_args: VFP registers" in a, f"{obj}: not hard-float ABI\n{a}"
        assert re.search(r"Tag_FP_arch: VFPv4-D16", a), f"{obj}: no FPv4 FPU attribute\n{a}"
        assert "Tag_ABI_HardFP_use: SP only" in a, f"{obj}: FPU use not single-precision only\n{a}"
        assert "Tag_CPU_arch: v7E-M" in a, obj


def test_m3_objects_are_soft_float():
    attrs = _attributes(_archive("cortex-m3"))
    assert attrs
    for obj, a in attrs.items():
        assert re.search(r"^\s*Tag_CPU_arch: v7$", a, re.M), f"{obj}: not an ARMv7-M (Cortex-M3) object\n{a}"
        assert "Tag_FP_arch" not in a and "VFP registers" not in a, f"{obj}: FP attributes in a soft-float build\n{a}"


@pytest.mark.parametrize("core", CORES)
def test_arm_object_sizes(core, capsys):
    """Prints arm-none-eabi-size per object (the figures of the closing note); no data/bss."""
    lib = _archive(core)
    txt = subprocess.run([_tool("arm-none-eabi-size"), str(lib)], capture_output=True, text=True, check=True).stdout
    rows = [line.split() for line in txt.splitlines()[1:] if line.strip()]
    assert rows
    total = 0
    for r in rows:
        text, data, bss = int(r[0]), int(r[1]), int(r[2])
        assert data == 0 and bss == 0, f"{core} {r[5]}: static data {data} B / bss {bss} B (the library keeps no state)"
        total += text
    with capsys.disabled():
        print(f"\n{core}: {total} B text in {len(rows)} objects\n{txt}")


# -- host builds -------------------------------------------------------------------------------
def _host(dirname: str) -> Path:
    d = BUILD / dirname
    target = "host" if dirname == "host" else "double"
    if not d.exists():
        pytest.fail(f"build/{dirname} is missing: run `make {target}` first (make test does)")
    return d


@pytest.mark.parametrize("dirname", ["host", "host-double"])
def test_host_static_and_shared_libraries(dirname):
    d = _host(dirname)
    static, shared = d / "libgeoslew.a", d / "libgeoslew.so"
    assert static.exists(), f"{static} missing"
    assert shared.exists(), f"{shared} missing"
    dyn = subprocess.run(["nm", "-D", "--defined-only", str(shared)], capture_output=True, text=True, check=True).stdout
    exported = set(re.findall(r"\bT (gs_\w+)", dyn))
    missing = sorted(header_functions() - exported)
    assert not missing, f"{shared.name} does not export {missing}"
    assert static.stat().st_mtime >= max(p.stat().st_mtime for p in _sources()), f"build/{dirname} is stale"


def test_host_double_build_is_double():
    """The double library's gs_quat_mul reads 8-byte reals: called through ctypes."""
    import ctypes

    lib = ctypes.CDLL(str(_host("host-double") / "libgeoslew.so"))
    D4 = ctypes.c_double * 4
    p, q, r = D4(0.0, 1.0, 0.0, 0.0), D4(0.0, 0.0, 1.0, 0.0), D4()
    assert lib.gs_quat_mul(p, q, r) == 0
    assert list(r) == [0.0, 0.0, 0.0, 1.0]  # i j = k
    F4 = ctypes.c_float * 4
    lf = ctypes.CDLL(str(_host("host") / "libgeoslew.so"))
    pf, qf, rf = F4(0.0, 1.0, 0.0, 0.0), F4(0.0, 0.0, 1.0, 0.0), F4()
    assert lf.gs_quat_mul(pf, qf, rf) == 0 and list(rf) == [0.0, 0.0, 0.0, 1.0]


def test_host_example_runs_and_matches_the_library():
    exe = _host("host") / "gs_example"
    assert exe.exists(), "build/host/gs_example missing: run `make host`"
    res = subprocess.run([str(exe)], capture_output=True, text=True, timeout=30)
    assert res.returncode == 0, res.stderr
    rows = re.findall(r"t=\s*([\d.]+) q=\[\s*(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\]", res.stdout)
    assert len(rows) == 5, res.stdout
    from pyharness.flight import FLOAT

    nm = FLOAT.natural(0.0109, 0.05, [0.01, -0.004, 0.006], [1.0, 0.0, 0.0, 0.0])
    q, _ = nm.sample_grid(0.0, 25.0, 5)
    for k, r in enumerate(rows):
        assert float(r[0]) == 25.0 * k
        np.testing.assert_allclose([float(x) for x in r[1:]], q[k], atol=1.5e-6)
