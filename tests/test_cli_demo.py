"""`geoslew demo` (references section set): runs, shows each section, bad options exit 2."""

from __future__ import annotations

import re

import pytest

from pyharness import cli


def test_demo_runs_and_reports_differences_inside_the_bound(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # the demo writes no file unless asked (--plot DIR)
    assert cli.main(["demo"]) == 0
    assert list(tmp_path.iterdir()) == []
    out = capsys.readouterr().out
    for title in ("NM-A: manoeuvre and vehicle", "NM-A: onboard natural-motion plan", "NM-A: natural-motion reference",
                  "SR-A: onboard spin-repointing plan"):
        assert title in out
    diffs = [float(x) for x in re.findall(r"max \|C - reference\| = (\S+);", out)]
    assert len(diffs) == 2 and all(0.0 <= d <= 1e-5 for d in diffs)
    # the planned natural motion reaches q_f at T - tau
    err = float(re.search(r"at 100 s the reference is (\S+) rad from q_f", out).group(1))
    assert err <= 1e-5


@pytest.mark.parametrize("case", ["NM-B", "NM-E"])
def test_demo_other_cases(capsys, case):
    assert cli.main(["demo", "--case", case, "--samples", "3", "--spin-case", "SR-C"]) == 0
    assert f"{case}: natural-motion reference" in capsys.readouterr().out


@pytest.mark.parametrize("argv,arg", [(["--case", "NM-Z"], "--case"), (["--case", "NM-F"], "--case"),
                                      (["--samples", "1"], "--samples"), (["--w-max", "nan"], "--w-max"),
                                      (["--spin-case", "SR-Q"], "--spin-case")])
def test_demo_bad_options(capsys, argv, arg):
    assert cli.main(["demo", *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and arg in err[0]
