from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))

from dpra_pin.model.robot import load
from dpra_pin.params import load_params


@pytest.fixture(scope="session")
def params():
    return load_params()


@pytest.fixture(scope="session")
def dm():
    return load()


@pytest.fixture
def rng():
    return np.random.default_rng(20261214)
