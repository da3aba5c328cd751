"""Fixtures the test modules share: the default case and its prepared train (module scope:
each module builds its own, as it did when each defined them)."""

import pytest

import vtlib
from vtlib import dynamics


@pytest.fixture(scope="module")
def case():
    """The default case (``vtlib.load_case()``)."""
    return vtlib.load_case()


@pytest.fixture(scope="module")
def dyn(case):
    """The default case's train, prepared for simulation (``vtlib.dynamics.prepare``)."""
    return dynamics.prepare(case)
