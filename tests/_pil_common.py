"""Shared fixtures for the processor-in-the-loop tests: the images must have been built
(`make arm image`); a missing image is a failure, not a skip."""

from __future__ import annotations

import pytest

from pyharness import pil


def require(core: str):
    try:
        return pil.require_image(core)
    except pil.PilError as exc:
        pytest.fail(str(exc))


@pytest.fixture(scope="module", params=pil.CORES)
def target(request) -> pil.Target:
    require(request.param)
    return pil.Target(request.param, measure_stack=True)
