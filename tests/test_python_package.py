"""The Python distribution `geoslew`: an sdist that carries what the cffi builds need, a
wheel built from that sdist, installed in a fresh virtualenv (the project not installed,
run from outside the checkout) and run.

Kept cheap: the sdist is built from a copy of the tracked sources (so nothing is written
into the checkout), without build isolation (setuptools, wheel, cffi and build are test
dependencies of the project's own venv), and the fresh venv reaches the run-time
dependencies (numpy, scipy, cffi, ...) through a path file pointing at the test venv's
site-packages instead of downloading them again; the wheel itself is installed with
--no-deps. The wheel build compiles the three C builds, so this test takes ~20-40 s.
"""

from __future__ import annotations

import json
import os
import shutil
import site
import subprocess
import sys
import tarfile
import zipfile
from pathlib import Path

import pytest

from pyharness import __version__

ROOT = Path(__file__).resolve().parent.parent
EXT_MODULES = ("_geoslew_f", "_geoslew_s", "_geoslew_d")


def _run(cmd, **kw) -> subprocess.CompletedProcess:
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, **kw)
    assert r.returncode == 0, f"{' '.join(map(str, cmd))}\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}"
    return r


def _copy_tracked_sources(dest: Path) -> None:
    files = _run(["git", "-C", ROOT, "ls-files", "-co", "--exclude-standard"]).stdout.split()
    for f in files:
        src = ROOT / f
        if src.is_file():
            (dest / f).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / f)


@pytest.fixture(scope="module")
def dist(tmp_path_factory):
    if shutil.which("git") is None or not (ROOT / ".git").exists():
        pytest.skip("needs the git checkout")
    pytest.importorskip("build")
    tmp = tmp_path_factory.mktemp("pkg")
    src = tmp / "src"
    _copy_tracked_sources(src)
    _run([sys.executable, "-m", "build", "--sdist", "--no-isolation", "--outdir", tmp / "dist", src])
    sdist = tmp / "dist" / f"geoslew-{__version__}.tar.gz"
    assert sdist.exists(), list((tmp / "dist").iterdir())
    _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "--no-index",
          "--wheel-dir", tmp / "wheels", sdist], cwd=tmp)
    wheels = list((tmp / "wheels").glob("geoslew-*.whl"))
    assert len(wheels) == 1
    return tmp, sdist, wheels[0]


def test_sdist_carries_the_c_sources_headers_and_cdef(dist):
    _, sdist, _ = dist
    with tarfile.open(sdist) as tf:
        names = {n.split("/", 1)[1] for n in tf.getnames() if "/" in n}
    for need in ("pyharness/cdef.h", "pyharness/_build_ffi.py", "cmake/geoslew_config.h.in", "CMakeLists.txt",
                 "include/geoslew/types.h", "include/geoslew/fsw.h", "csrc/plan.c", "csrc/quat_inline.h",
                 "pyharness/schemas/simulate.schema.json", "pyharness/data/thesis_cases.json"):
        assert need in names, f"sdist lacks {need}"
    headers = {p.name for p in (ROOT / "include" / "geoslew").glob("*.h")}
    assert headers <= {Path(n).name for n in names if n.startswith("include/geoslew/")}
    sources = {p.name for p in (ROOT / "csrc").glob("*.[ch]")}
    assert sources <= {Path(n).name for n in names if n.startswith("csrc/")}
    assert not [n for n in names if n.endswith((".so", ".o"))]


def test_wheel_has_one_extension_per_build_with_one_naming_scheme(dist):
    _, _, wheel = dist
    with zipfile.ZipFile(wheel) as zf:
        names = zf.namelist()
    exts = [n for n in names if n.endswith(".so")]
    assert sorted(Path(n).name.split(".")[0] for n in exts) == sorted(EXT_MODULES)
    assert not [n for n in exts if ".abi3." in n], "limited-API names beside the full-suffix ones"
    assert "pyharness/schemas/plan_spin.schema.json" in names and "pyharness/data/thesis_cases.json" in names
    assert any(n.endswith(".dist-info/entry_points.txt") for n in names)


def test_wheel_installs_in_a_fresh_venv_and_runs(dist):
    tmp, _, wheel = dist
    venv = tmp / "venv"
    _run([sys.executable, "-m", "venv", "--without-pip", venv])
    py = venv / "bin" / "python"
    purelib = Path(_run([py, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"]).stdout.strip())
    # run-time dependencies from the test venv (a plain path: its .pth files, among them the
    # editable install of this checkout, are not processed)
    (purelib / "_deps.pth").write_text("\n".join(site.getsitepackages()) + "\n")
    _run([sys.executable, "-m", "pip", "--python", py, "install", "--no-deps", "--no-index", wheel])
    work = tmp / "elsewhere"
    work.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH",)}
    where = _run([py, "-c", "import pyharness, pyharness.flight as f; print(pyharness.__file__); "
                            "print(f.FLOAT.build_info()['version'])"], cwd=work, env=env).stdout.split()
    assert Path(where[0]).is_relative_to(venv), f"pyharness imported from {where[0]}, not the wheel"
    assert where[1] == __version__
    exe = venv / "bin" / "geoslew"
    assert _run([exe, "--version"], cwd=work, env=env).stdout.strip() == f"geoslew {__version__}"
    out = _run([exe, "reference", "natural", "--J1", "0.0109", "--Js", "0.05", "--w0", "0.01", "-0.004", "0.006",
                "--t", "0", "50", "--json"], cwd=work, env=env).stdout
    doc = json.loads(out)
    assert doc["command"] == "reference natural" and doc["status"] == "ok" and len(doc["samples"]) == 2
    schema = _run([py, "-c", "from pyharness.commands.common import schema_path; "
                             "print(schema_path('plan spin').exists())"], cwd=work, env=env).stdout.strip()
    assert schema == "True"
    assert list(work.iterdir()) == []
