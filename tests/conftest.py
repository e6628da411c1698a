"""Shared fixtures."""

from __future__ import annotations

import os

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")

from quartercar.parameters import Params, paper_case


@pytest.fixture(scope="session")
def paper() -> Params:
    """The paper case."""
    return paper_case()
