"""The installed CMake package and pkg-config file, used by an outside project.

For the host (float32 and double) and for both ARM cores through tools/arm-none-eabi.cmake:
configure and build geoslew in a temporary directory, `cmake --install` it to a temporary
prefix, then build tests/consumer/ (a) with find_package(geoslew 0.1) and geoslew::geoslew
and (b) with a plain compiler command from `pkg-config --cflags --libs geoslew`. The
consumer compares sizeof of every public struct, as its compiler sees the installed
headers (with their generated geoslew/config.h), against the library's own report
(gs_build_info, gs_sizeof) and exits with the number of mismatches; the host consumers are
run, the bare-metal ones have main() run under Unicorn. Also: a top-level configure
defaults to Release, the version file refuses an incompatible request (0.2), a consumer
defining GS_REAL_DOUBLE against float32 headers does not compile, and add_subdirectory from
a parent project builds the static library only (no example, no shared library) without
forcing its build type.
"""

from __future__ import annotations

import os
import shutil
import struct
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
CONSUMER = ROOT / "tests" / "consumer"
TOOLCHAIN = ROOT / "tools" / "arm-none-eabi.cmake"
ARM_FLAGS = {"cortex-m3": ["-mcpu=cortex-m3", "-mthumb", "-mfloat-abi=soft"],
             "cortex-m4f": ["-mcpu=cortex-m4", "-mthumb", "-mfpu=fpv4-sp-d16", "-mfloat-abi=hard"]}
# expected config.h per configuration: (real_double, fixed_kernels)
CONFIGS = {"host": (0, 0), "host-double": (1, 0), "cortex-m3": (0, 1), "cortex-m4f": (0, 0)}

pytestmark = pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake not installed")


def _run(cmd: list[str], **kw) -> subprocess.CompletedProcess:
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    assert r.returncode == 0, f"{' '.join(map(str, cmd))}\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}"
    return r


def _cmake_args(config: str) -> list[str]:
    if config.startswith("cortex"):
        return [f"-DCMAKE_TOOLCHAIN_FILE={TOOLCHAIN}", f"-DGS_ARM_CPU={config}"]
    # keep it cheap: no example; the shared library only where the test looks for it
    return ["-DGS_BUILD_EXAMPLE=OFF"] + (["-DGS_REAL_DOUBLE=ON", "-DGS_BUILD_SHARED=OFF"] if config == "host-double" else [])


def _install(config: str, tmp: Path) -> Path:
    prefix = tmp / "prefix"
    _run(["cmake", "-S", str(ROOT), "-B", str(tmp / "lib"), *_cmake_args(config),
          f"-DCMAKE_INSTALL_PREFIX={tmp / 'unused'}"])  # --prefix at install time must win
    _run(["cmake", "--build", str(tmp / "lib"), "-j2"])
    _run(["cmake", "--install", str(tmp / "lib"), "--prefix", str(prefix)])
    return prefix


def _run_arm_main(elf: Path, core: str) -> int:
    """Run main() of a bare-metal ELF under Unicorn and return its result (r0)."""
    unicorn = pytest.importorskip("unicorn")
    from elftools.elf.elffile import ELFFile
    from unicorn import arm_const as ac

    uc = unicorn.Uc(unicorn.UC_ARCH_ARM, unicorn.UC_MODE_THUMB)
    uc.ctl_set_cpu_model(ac.UC_CPU_ARM_CORTEX_M3 if core == "cortex-m3" else ac.UC_CPU_ARM_CORTEX_M4)
    with open(elf, "rb") as fh:
        ef = ELFFile(fh)
        main = next(s["st_value"] for s in ef.get_section_by_name(".symtab").iter_symbols() if s.name == "main")
        mapped: set[int] = set()
        for seg in ef.iter_segments():
            if seg["p_type"] != "PT_LOAD" or seg["p_memsz"] == 0:
                continue
            lo, hi = seg["p_vaddr"] & ~0xFFF, (seg["p_vaddr"] + seg["p_memsz"] + 0xFFF) & ~0xFFF
            for page in range(lo, hi, 0x1000):
                if page not in mapped:
                    uc.mem_map(page, 0x1000)
                    mapped.add(page)
            uc.mem_write(seg["p_vaddr"], seg.data())
    stack_top, done = 0x2FF0_0000, 0x2FF0_1000
    uc.mem_map(stack_top - 0x10000, 0x10000)
    uc.mem_map(done, 0x1000)
    uc.mem_write(done, b"\x00\xbf" * 8)  # nop: where main returns
    uc.reg_write(ac.UC_ARM_REG_SP, stack_top - 16)
    uc.reg_write(ac.UC_ARM_REG_LR, done | 1)
    uc.emu_start((main & ~1) | 1, done, count=1_000_000)
    assert uc.reg_read(ac.UC_ARM_REG_PC) == done, "main did not return"
    return struct.unpack("<i", struct.pack("<I", uc.reg_read(ac.UC_ARM_REG_R0)))[0]


def _check_result(config: str, code: int, stdout: str) -> None:
    assert code == 0, f"{config}: {code} sizeof/config mismatches between headers and library\n{stdout}"


@pytest.mark.parametrize("config", list(CONFIGS))
def test_installed_package_find_package_and_pkg_config(config, tmp_path):
    cross = config.startswith("cortex")
    if cross and shutil.which("arm-none-eabi-gcc") is None:
        pytest.skip("ARM toolchain not installed (tools/ensure_toolchain.sh)")
    prefix = _install(config, tmp_path)
    # configured without CMAKE_BUILD_TYPE: a top-level build defaults to Release
    assert "CMAKE_BUILD_TYPE:STRING=Release" in (tmp_path / "lib" / "CMakeCache.txt").read_text()

    inc = prefix / "include" / "geoslew"
    assert (inc / "config.h").exists() and (inc / "build_info.h").exists() and (inc / "track.h").exists()
    assert not list(inc.glob("*.in")), "a template was installed"
    config_h = (inc / "config.h").read_text()
    real_double, fixed = CONFIGS[config]
    assert f"#define GS_CONFIG_REAL_DOUBLE {real_double}" in config_h
    assert f"#define GS_CONFIG_FIXED_KERNELS {fixed}" in config_h
    # the flight-module features default to ON (the minimal flight image turns them off)
    assert "#define GS_CONFIG_FSW_ASYM 1" in config_h and "#define GS_CONFIG_FSW_EIGEN 1" in config_h
    assert "#define GS_CONFIG_FSW_OPTIMAL 1" in config_h and "#define GS_CONFIG_FSW_QF_RATE_LIMIT 1" in config_h
    # the cffi builds and the harnesses render the same header outside CMake
    from pyharness._config_h import render_config

    assert config_h == render_config(bool(real_double), bool(fixed))
    libdirs = [d for d in prefix.iterdir() if d.name.startswith("lib")]
    assert len(libdirs) == 1
    libdir = libdirs[0]
    assert (libdir / "cmake" / "geoslew" / "geoslewConfig.cmake").exists()
    assert (libdir / "cmake" / "geoslew" / "geoslewConfigVersion.cmake").exists()
    assert (libdir / "pkgconfig" / "geoslew.pc").exists()
    assert (libdir / "libgeoslew.so").exists() is (config == "host")

    # (a) find_package
    build = tmp_path / "consumer"
    args = ["cmake", "-S", str(CONSUMER), "-B", str(build), f"-DCMAKE_PREFIX_PATH={prefix}"]
    if cross:
        args += [f"-DCMAKE_TOOLCHAIN_FILE={TOOLCHAIN}", f"-DGS_ARM_CPU={config}",
                 f"-DCMAKE_FIND_ROOT_PATH={prefix}"]
    _run(args)
    found = (build / "geoslew_found.txt").read_text()
    assert found.strip() == f"version=0.1.0 real_double={real_double} fixed_kernels={fixed}"
    _run(["cmake", "--build", str(build)])
    exe = build / "consumer"
    if cross:
        _check_result(config, _run_arm_main(exe, config), "")
    else:
        r = subprocess.run([str(exe)], capture_output=True, text=True)
        _check_result(config, r.returncode, r.stdout)
        assert "gs_fsw_t" in r.stdout and "MISMATCH" not in r.stdout

    if config == "host":  # the version file: 0.1.x is what is installed, 0.2 must be refused
        want = tmp_path / "want"
        want.mkdir()
        (want / "CMakeLists.txt").write_text("cmake_minimum_required(VERSION 3.16)\nproject(w LANGUAGES C)\n"
                                             "find_package(geoslew 0.2 REQUIRED)\n")
        r = subprocess.run(["cmake", "-S", str(want), "-B", str(tmp_path / "wb"), f"-DCMAKE_PREFIX_PATH={prefix}"],
                           capture_output=True, text=True)
        assert r.returncode != 0 and "version: 0.1.0" in r.stderr

    # (b) pkg-config and a plain compiler command
    if shutil.which("pkg-config") is None:
        pytest.skip("pkg-config not installed")
    env = {**os.environ, "PKG_CONFIG_LIBDIR": str(libdir / "pkgconfig"), "PKG_CONFIG_PATH": ""}
    modver = _run(["pkg-config", "--modversion", "geoslew"], env=env).stdout.strip()
    assert modver == "0.1.0"
    flags = _run(["pkg-config", "--cflags", "--libs", "--static", "geoslew"], env=env).stdout.split()
    assert f"-I{prefix / 'include'}" in ["-I" + os.path.normpath(f[2:]) for f in flags if f.startswith("-I")]
    exe = tmp_path / "consumer_pc"
    if cross:
        cc = ["arm-none-eabi-gcc", *ARM_FLAGS[config], "-DGS_CONSUMER_BARE_METAL", "--specs=nosys.specs"]
    else:
        cc = [os.environ.get("CC", "cc")]
    _run([*cc, "-std=c11", "-O2", "-Wall", "-Werror", str(CONSUMER / "main.c"), "-o", str(exe), *flags])
    if cross:
        _check_result(config, _run_arm_main(exe, config), "")
    else:
        r = subprocess.run([str(exe)], capture_output=True, text=True,
                           env={**os.environ, "LD_LIBRARY_PATH": str(libdir)})
        _check_result(config, r.returncode, r.stdout)


def test_header_mismatch_is_refused(tmp_path):
    """A consumer that defines GS_REAL_DOUBLE against float32 headers does not compile."""
    inc = tmp_path / "include" / "geoslew"
    inc.mkdir(parents=True)
    text = (ROOT / "cmake" / "geoslew_config.h.in").read_text()
    text = text.replace("#cmakedefine01 GS_CONFIG_REAL_DOUBLE", "#define GS_CONFIG_REAL_DOUBLE 0")
    text = text.replace("#cmakedefine01 GS_CONFIG_FIXED_KERNELS", "#define GS_CONFIG_FIXED_KERNELS 0")
    text = text.replace("#cmakedefine01 GS_CONFIG_FSW_ASYM", "#define GS_CONFIG_FSW_ASYM 1")
    text = text.replace("#cmakedefine01 GS_CONFIG_FSW_EIGEN", "#define GS_CONFIG_FSW_EIGEN 1")
    text = text.replace("#cmakedefine01 GS_CONFIG_FSW_OPTIMAL", "#define GS_CONFIG_FSW_OPTIMAL 1")
    text = text.replace("#cmakedefine01 GS_CONFIG_FSW_QF_RATE_LIMIT", "#define GS_CONFIG_FSW_QF_RATE_LIMIT 1")
    for k, v in {"@PROJECT_VERSION_MAJOR@": "0", "@PROJECT_VERSION_MINOR@": "1", "@PROJECT_VERSION_PATCH@": "0",
                 "@PROJECT_VERSION@": "0.1.0"}.items():
        text = text.replace(k, v)
    (inc / "config.h").write_text(text)
    src = tmp_path / "m.c"
    src.write_text('#include "geoslew/types.h"\nint main(void) { return (int)sizeof(gs_real_t); }\n')
    cc = os.environ.get("CC", "cc")
    ok = subprocess.run([cc, f"-I{tmp_path / 'include'}", f"-I{ROOT / 'include'}", "-c", str(src), "-o",
                         str(tmp_path / "m.o")], capture_output=True, text=True)
    assert ok.returncode == 0, ok.stderr
    bad = subprocess.run([cc, "-DGS_REAL_DOUBLE", f"-I{tmp_path / 'include'}", f"-I{ROOT / 'include'}", "-c",
                          str(src), "-o", str(tmp_path / "m2.o")], capture_output=True, text=True)
    assert bad.returncode != 0 and "built with float32" in bad.stderr


def test_add_subdirectory_builds_the_static_library_only(tmp_path):
    parent = tmp_path / "parent"
    parent.mkdir()
    (parent / "CMakeLists.txt").write_text(
        "cmake_minimum_required(VERSION 3.16)\nproject(parent LANGUAGES C)\n"
        f'add_subdirectory("{ROOT}" geoslew)\n'
        'file(WRITE ${CMAKE_BINARY_DIR}/type.txt "build_type=${CMAKE_BUILD_TYPE}")\n'
        "add_executable(app app.c)\ntarget_link_libraries(app PRIVATE geoslew::geoslew)\n")
    (parent / "app.c").write_text('#include "geoslew/types.h"\nint main(void) { return gs_status_str(GS_OK) == 0; }\n')
    _run(["cmake", "-S", str(parent), "-B", str(tmp_path / "b")])
    targets = _run(["cmake", "--build", str(tmp_path / "b"), "--target", "help"]).stdout
    assert "geoslew_static" in targets and "app" in targets
    assert "gs_example" not in targets and "geoslew_shared" not in targets
    # the parent's build type is the parent's business (no Release forced on it)
    assert (tmp_path / "b" / "type.txt").read_text() == "build_type="
    _run(["cmake", "--build", str(tmp_path / "b"), "-j2"])
    assert subprocess.run([str(tmp_path / "b" / "app")]).returncode == 0
