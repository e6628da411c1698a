"""The compile cache: unusable directories fall back with a warning (issue 11, bugs 6, 9)."""

from __future__ import annotations

import os

import casadi as ca
import numpy as np
import pytest

from quartercar.errors import QuartercarWarning
from quartercar.response.timedomain import compile as cc


@pytest.fixture
def fresh(monkeypatch):
    """No cache directory chosen or library loaded yet in this process."""
    monkeypatch.setattr(cc, "_CHOSEN", {})
    monkeypatch.setattr(cc, "_LOADED", {})
    return monkeypatch


def _tiny() -> ca.Function:
    x = ca.SX.sym("x", 2)
    return ca.Function("qc_cache_test", [x], [ca.sin(x) * x[0]])


def _check(fn: ca.Function) -> None:
    x = np.array([0.3, -1.2])
    assert np.allclose(np.asarray(fn(x)).ravel(), np.sin(x) * x[0], rtol=1e-14)


@pytest.mark.parametrize("kind", ["a_file", "under_a_file"])
def test_unusable_cache_dir_warns_and_falls_back(tmp_path, fresh, kind: str) -> None:
    if cc.find_compiler() is None:
        pytest.skip("no C compiler")
    a_file = tmp_path / "a_file"
    a_file.write_text("x")
    configured = a_file if kind == "a_file" else a_file / "cache"
    fresh.setenv(cc.CACHE_ENV, str(configured))
    with pytest.warns(QuartercarWarning, match="compile cache .* using the private directory"):
        fn = cc.compiled(_tiny())
    chosen = cc.cache_dir()
    assert chosen != configured and chosen.is_dir() and os.access(chosen, os.W_OK)
    assert any(chosen.glob("qc_cache_test-*.so"))
    _check(fn)
