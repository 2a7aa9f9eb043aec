"""Documentation and header hygiene: the derivations document and its citations, the
README layout table, config.h in every public header, int32_t (not enum types) for
enum-valued struct fields, and Doxygen @param/@return on every public function."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DERIV = ROOT / "docs" / "derivations.md"
SHARED_FORMULAS = ROOT.parents[1] / "shared" / "spec" / "FORMULAS.md"
HEADERS = sorted((ROOT / "include" / "geoslew").glob("*.h"))
# Headers exempt from the Doxygen and enum-field checks while being rewritten on another
# branch (none: plan.h and fsw.h are documented in full, issue 16 item 7).
PENDING: set[str] = set()


def _sources() -> list[Path]:
    out = []
    for pattern in ("include/geoslew/*.h", "csrc/*.[ch]", "pyharness/**/*.py", "tests/*.py", "tools/**/*.py",
                    "tools/**/*.c", "tools/**/*.h", "README.md", "Makefile", "CMakeLists.txt"):
        out += [p for p in ROOT.glob(pattern) if p.is_file()]
    return out


def _sections(text: str) -> dict[int, str]:
    return {int(n): t.strip() for n, t in re.findall(r"^## (\d+)\. (.+)$", text, re.M)}


def test_derivations_has_the_formula_sections():
    secs = _sections(DERIV.read_text())
    # sections 1-11 are the shared spec's; the project's own derivations follow them, numbered
    # on (12: the optimal execution of natural motion, issue 12)
    assert sorted(secs) == list(range(1, len(secs) + 1)) and len(secs) >= 11
    if SHARED_FORMULAS.exists():  # the same numbers and topics, so citations map one to one
        ours = {n: t.split(" (")[0] for n, t in secs.items()}
        shared = {n: t.split(" (")[0] for n, t in _sections(SHARED_FORMULAS.read_text()).items()}
        assert {n: ours[n] for n in shared if n in ours} == shared


def test_citations_point_at_docs_derivations():
    me = Path(__file__).resolve()
    stale, bad = [], []
    valid = set(_sections(DERIV.read_text()))
    for p in _sources():
        if p.resolve() == me:
            continue
        text = p.read_text(errors="replace")
        if re.search(r"FORMULAS(\.md)?\s*(§|section)", text):
            stale.append(str(p.relative_to(ROOT)))
        for m in re.finditer(r"derivations\.md §(\d+)", text):
            if int(m.group(1)) not in valid:
                bad.append(f"{p.relative_to(ROOT)}: §{m.group(1)}")
    assert not stale, f"cite docs/derivations.md §N instead of FORMULAS: {stale}"
    assert not bad, f"citations of sections that do not exist: {bad}"


def test_readme_layout_table_lists_every_module():
    readme = (ROOT / "README.md").read_text()
    table = readme[readme.index("## Layout"):readme.index("## Command line")]
    missing = []
    for p in sorted((ROOT / "pyharness").iterdir()):
        if p.name.startswith(("__", ".")) or p.suffix in (".so", ".c", ".o") or p.name == "__pycache__":
            continue
        if p.is_dir():
            if not any(p.glob("*.py")) and not any(p.glob("*.json")):
                continue
            if f"pyharness/{p.name}/" not in table and f"`{p.name}/`" not in table:
                missing.append(f"pyharness/{p.name}/")
        elif p.suffix in (".py", ".h") and f"{p.name}" not in table:
            missing.append(f"pyharness/{p.name}")
    for d in ("csrc/", "tools/target/", "tests/", "docs/derivations.md", "cmake/"):
        if d not in table:
            missing.append(d)
    assert not missing, f"README layout table lacks {missing}"


def test_every_public_header_includes_config_h():
    for h in HEADERS:
        assert '#include "geoslew/config.h"' in h.read_text(), h.name


def test_no_enum_typed_fields_in_public_structs():
    """ARM objects use small enums (Tag_ABI_enum_size: small): enum-valued fields are int32_t."""
    enums = set()
    for h in HEADERS:
        enums |= set(re.findall(r"typedef enum\s*\{[^}]*\}\s*(\w+)\s*;", h.read_text(), re.S))
    offenders = []
    for h in HEADERS:
        if h.name in PENDING:
            continue
        for body in re.findall(r"typedef struct\s*\{(.*?)\}\s*\w+\s*;", h.read_text(), re.S):
            for line in body.splitlines():
                m = re.match(r"\s*(\w+)\s+\w+", re.sub(r"/\*.*?\*/", "", line))
                if m and m.group(1) in enums:
                    offenders.append(f"{h.name}: {line.strip()}")
    assert not offenders, offenders


def test_every_public_struct_has_a_sizeof_id():
    """The consumer test (tests/test_cmake_package.py, tests/consumer/main.c) compares sizeof of
    every public struct with the library's gs_sizeof: each needs its GS_SIZEOF_* id."""
    ids = set(re.findall(r"#define GS_SIZEOF_\w+ \d+\s+/\*\*< (gs_\w+_t) \*/",
                         (ROOT / "include" / "geoslew" / "build_info.h").read_text()))
    consumer = (ROOT / "tests" / "consumer" / "main.c").read_text()
    structs = {n for h in HEADERS for n in re.findall(r"typedef struct\s*\{.*?\}\s*(gs_\w+_t)\s*;", h.read_text(), re.S)}
    assert structs - ids == set(), f"public structs without a GS_SIZEOF_* id: {sorted(structs - ids)}"
    assert not [n for n in ids if f", {n})" not in consumer], "tests/consumer/main.c lacks some GS_SIZEOF_* entries"


@pytest.mark.skipif(shutil.which("doxygen") is None, reason="doxygen not installed (make docs installs it)")
def test_doxygen_documents_every_public_function(tmp_path):
    conf = (ROOT / "docs" / "Doxyfile").read_text()
    inputs = " ".join(str(h) for h in HEADERS if h.name not in PENDING)
    conf += (f"\nINPUT = {inputs}\nOUTPUT_DIRECTORY = {tmp_path}\nWARN_LOGFILE = {tmp_path / 'warn.log'}\n"
             "GENERATE_HTML = YES\nUSE_MDFILE_AS_MAINPAGE =\n")
    (tmp_path / "Doxyfile").write_text(conf)
    r = subprocess.run(["doxygen", str(tmp_path / "Doxyfile")], cwd=ROOT, capture_output=True, text=True)
    log = (tmp_path / "warn.log").read_text() if (tmp_path / "warn.log").exists() else ""
    assert r.returncode == 0 and log.strip() == "", log[-3000:] or r.stderr[-3000:]


def test_one_version_everywhere():
    """pyproject.toml, pyharness.__version__, CMakeLists.txt project() and the C library's
    own report agree."""
    import tomllib

    from pyharness import __version__
    from pyharness.flight import DOUBLE, FLOAT, SOFT

    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert meta["name"] == "geoslew"
    cmake = re.search(r"project\(geoslew VERSION (\S+)", (ROOT / "CMakeLists.txt").read_text()).group(1)
    assert meta["version"] == __version__ == cmake
    for b, double, fixed in ((FLOAT, False, False), (SOFT, False, True), (DOUBLE, True, False)):
        info = b.build_info()
        assert info["version"] == __version__
        assert (info["real_double"], info["fixed_kernels"]) == (double, fixed)
        assert info["sizeof_real"] == (8 if double else 4)
        # the cffi view of the structs (compiled against the build's config.h) agrees with
        # the library's report, id by id (build_info.h)
        names = re.findall(r"#define GS_SIZEOF_\w+ (\d+)\s+/\*\*< (gs_\w+_t) \*/",
                           (ROOT / "include" / "geoslew" / "build_info.h").read_text())
        assert len(names) == int(b.lib.GS_SIZEOF_COUNT) == len(info["sizeof"])
        for type_id, name in names:
            assert info["sizeof"][int(type_id) - 1] == b.ffi.sizeof(name), (b.ctype, name)
