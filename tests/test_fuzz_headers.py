"""Every public header has a libFuzzer harness (issue 10, build 4; fuzz/README.md).

Static checks on the checkout (no build, milliseconds):
- every function a public header include/geoslew/*.h declares or defines (prototypes and
  static inline helpers) is called by a harness (fuzz/fuzz_*.c, or the shared fuzz/*.h);
- every public header is included by a harness (directly or through fuzz/*.h);
- the headers without functions of their own are named here with the reason they need no
  harness of their own, and the test fails when one gains a function or a new one appears;
- every harness fuzz/fuzz_<h>.c is registered: FUZZ_HARNESSES of fuzz/fuzz.mk, HARNESSES of
  tests/test_fuzz.py (the corpus replay of `make test`), a row of the table in
  fuzz/README.md, and a non-empty seed corpus fuzz/corpus/<h>/.

config.h is not in include/geoslew/ of the checkout: it is rendered per configuration from
cmake/geoslew_config.h.in (macros only; the harnesses are built once per rendering: float,
soft, double); the test checks that the template declares no function.
"""

from __future__ import annotations

import re
from pathlib import Path

from test_fuzz import HARNESSES

ROOT = Path(__file__).resolve().parents[1]
FUZZ = ROOT / "fuzz"

# headers whose functions are all called, but which deserve a word: none is exempt from the
# function rule; this names what covers the ones without a harness named after them
COVERED_BY = {
    "types.h": "status",          # gs_status_str; the types themselves are every harness's
    "gsmath.h": "gsmath",
    "elliptic.h": "elliptic",     # and ell_rj (the resumable Carlson RJ)
}


def _strip_comments(text: str) -> str:
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def declared_functions(header: Path) -> set[str]:
    """Names of the functions a header declares or defines at file scope: a line starting
    (column 0, not a preprocessor line) with a return type and gs_<name>(."""
    names = set()
    for line in _strip_comments(header.read_text()).splitlines():
        if not line or line[0].isspace() or line.startswith("#"):
            continue
        m = re.match(r"[A-Za-z_][\w\s\*]*?\b(gs_[a-z0-9_]+)\s*\(", line)
        if m and not line.startswith(("typedef", "return")):
            names.add(m.group(1))
    return names


def harness_sources() -> dict[str, str]:
    return {p.name: _strip_comments(p.read_text()) for p in sorted(FUZZ.glob("*.[ch]"))}


def test_declared_functions_are_found() -> None:
    """The parser sees the prototypes it must (a regression guard of the regex itself)."""
    inc = ROOT / "include" / "geoslew"
    assert {"gs_eigen_design", "gs_eigen_profile", "gs_eigen_eval", "gs_eigen_track_ref"} == declared_functions(inc / "eigen.h")
    assert {"gs_burn_design", "gs_burn_eval", "gs_burn_warp", "gs_burn_plan"} == declared_functions(inc / "burn.h")
    assert {"gs_ell_rj_start", "gs_ell_rj_next", "gs_ell_rj_end"} <= declared_functions(inc / "elliptic.h")
    assert {"gs_sqrt", "gs_lt", "gs_all_finite", "gs_reduce_2pi", "gs_fx_sqrt"} <= declared_functions(inc / "gsmath.h")
    assert declared_functions(inc / "types.h") == {"gs_status_str"}


def test_every_public_function_is_called_by_a_harness() -> None:
    src = harness_sources()
    body = "\n".join(src.values())
    missing = {}
    for h in sorted((ROOT / "include" / "geoslew").glob("*.h")):
        fns = declared_functions(h)
        assert fns, f"{h.name} declares no function: give the reason it needs no harness here"
        left = sorted(n for n in fns if not re.search(rf"\b{n}\s*\(", body))
        if left:
            missing[h.name] = left
    assert not missing, f"public functions no harness calls: {missing}"


def test_every_public_header_is_included_by_a_harness() -> None:
    src = harness_sources()
    for h in sorted((ROOT / "include" / "geoslew").glob("*.h")):
        users = [n for n, s in src.items() if f'#include "geoslew/{h.name}"' in s]
        assert users, f"no harness includes geoslew/{h.name}"
        if h.name in COVERED_BY:
            assert f"fuzz_{COVERED_BY[h.name]}.c" in src


def test_config_template_declares_no_function() -> None:
    template = _strip_comments((ROOT / "cmake" / "geoslew_config.h.in").read_text())
    assert not re.search(r"^\s*[A-Za-z_][\w\s\*]*\bgs_\w+\s*\(", template, flags=re.M)
    assert not (ROOT / "include" / "geoslew" / "config.h").exists()   # rendered per build, never committed


def test_every_harness_is_registered() -> None:
    names = sorted(p.stem.removeprefix("fuzz_") for p in FUZZ.glob("fuzz_*.c"))
    mk = (FUZZ / "fuzz.mk").read_text()
    listed = re.search(r"^FUZZ_HARNESSES := (.*)$", mk, flags=re.M).group(1).replace("$(FUZZ_EXTRA)", "").split()
    readme = (FUZZ / "README.md").read_text()
    assert sorted(listed) == names, "FUZZ_HARNESSES of fuzz/fuzz.mk"
    assert sorted(HARNESSES) == names, "HARNESSES of tests/test_fuzz.py"
    for n in names:
        assert re.search(rf"^\| `{n}` \|", readme, flags=re.M), f"fuzz/README.md has no row for {n}"
        corpus = FUZZ / "corpus" / n
        assert corpus.is_dir() and any(corpus.iterdir()), f"no seed corpus fuzz/corpus/{n}/"
