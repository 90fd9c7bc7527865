"""Fixtures the learning tests share."""

from __future__ import annotations

import pytest

from dsl import observation_model as om
from tests.learn.synthetic_peg import fitted_model


@pytest.fixture(scope="session")
def fitted(tmp_path_factory: pytest.TempPathFactory) -> om.ObservationModel:
    """The observation model learned from the synthetic peg dataset (fitted once)."""
    return fitted_model(tmp_path_factory.mktemp("syn"))
