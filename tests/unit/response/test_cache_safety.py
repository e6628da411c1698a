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


def _private_cache(fresh, path) -> None:
    path.mkdir(mode=0o700)
    fresh.setenv(cc.CACHE_ENV, str(path))
    cc._CHOSEN.clear()
    cc._LOADED.clear()


def test_checksum_is_written_beside_each_library(tmp_path, fresh) -> None:
    import hashlib

    if cc.find_compiler() is None:
        pytest.skip("no C compiler")
    _private_cache(fresh, tmp_path / "cache")
    _check(cc.compiled(_tiny()))
    (lib,) = (tmp_path / "cache").glob("qc_cache_test-*.so")
    recorded = (tmp_path / "cache" / (lib.name + ".sha256")).read_text().split()[0]
    assert recorded == hashlib.sha256(lib.read_bytes()).hexdigest()


def test_truncated_library_is_rebuilt_not_loaded(tmp_path, fresh) -> None:
    """The reproduction of the SIGBUS: a library cut to 1000 bytes."""
    if cc.find_compiler() is None:
        pytest.skip("no C compiler")
    _private_cache(fresh, tmp_path / "first")
    cc.compiled(_tiny())
    (built,) = (tmp_path / "first").glob("qc_cache_test-*.so")
    # a second cache holding a truncated copy (a path never loaded in this process)
    _private_cache(fresh, tmp_path / "second")
    cut = tmp_path / "second" / built.name
    cut.write_bytes(built.read_bytes()[:1000])
    sha = built.name + ".sha256"
    (tmp_path / "second" / sha).write_text((tmp_path / "first" / sha).read_text())
    with pytest.warns(QuartercarWarning, match="does not match its sha256"):
        fn = cc.compiled(_tiny())
    assert cut.stat().st_size > 1000 and cc._verified(cut)
    _check(fn)


@pytest.mark.parametrize("mode", [0o770, 0o707, 0o777], ids=["g+w", "o+w", "a+w"])
def test_cache_writable_by_others_is_refused(tmp_path, fresh, mode: int) -> None:
    if cc.find_compiler() is None:
        pytest.skip("no C compiler")
    shared = tmp_path / "shared"
    shared.mkdir()
    shared.chmod(mode)
    fresh.setenv(cc.CACHE_ENV, str(shared))
    with pytest.warns(QuartercarWarning, match="can be written by other users"):
        fn = cc.compiled(_tiny())
    assert cc.cache_dir() != shared and not any(shared.iterdir())
    _check(fn)
