from __future__ import annotations

import re
import subprocess
import sys
from collections import Counter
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


@pytest.fixture(scope="module")
def cluster_starting():
    """``(address, [Popen], wait)`` of a Dask scheduler with two workers on 127.0.0.1
    (the sweep's cluster tests), their processes started, not waited for: ``wait()``
    returns once both workers are in (a test may compute meanwhile). Stopped afterwards,
    the workers first."""
    distributed = pytest.importorskip("distributed")
    from helpers import start_scheduler, start_worker

    address, _, scheduler = start_scheduler()
    procs = [scheduler]

    def wait() -> None:
        with distributed.Client(address, timeout=60, set_as_default=False) as c:
            c.wait_for_workers(2, timeout=60)

    try:
        procs += [start_worker(address, f"w{i}") for i in (1, 2)]
        yield address, procs, wait
    finally:  # the workers first, then the scheduler; each by its own process handle
        for p in [*procs[1:], procs[0]]:
            if p.poll() is None:
                p.terminate()
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()


@pytest.fixture(scope="module")
def cluster(cluster_starting):
    """``(address, [Popen])`` of :func:`cluster_starting`'s cluster, both workers in."""
    address, procs, wait = cluster_starting
    wait()
    return address, procs


def _module_marks(text: str) -> set[str]:
    """The marks a module's ``pytestmark = ...`` statement (one mark or a list, on one line
    or several) gives every test in it: ``{"slow", "browser", ...}``."""
    found = re.search(r"^pytestmark = (\[.*?^\]|.*?$)", text, re.MULTILINE | re.DOTALL)
    if not found:
        return set()
    return set(re.findall(r"pytest\.mark\.(\w+)\b(?!\()", found.group(1)))


def pytest_ignore_collect(collection_path, config):
    """A module marked slow (or browser) as a whole (``pytestmark = pytest.mark.slow``) is
    not even imported by a run that deselects those tests (``make quick``): importing the
    fuzz suites builds their strategies and input pools, about 1.5 s of CPU, the browser
    suite imports playwright. Likewise a module marked serial as a whole in make test's
    first run (``-m "not serial"``, on every worker: the Dask suites import distributed).
    ``-m serial`` (make test's second run) imports only the modules that hold serial tests."""
    markexpr = config.getoption("markexpr") or ""
    skipped = {mark for mark in ("slow", "browser", "serial") if f"not {mark}" in markexpr}
    if not skipped and markexpr != "serial":
        return None
    path = Path(collection_path)
    if path.suffix != ".py" or not path.name.startswith("test_"):
        return None
    text = path.read_text(encoding="utf-8")
    if markexpr == "serial":  # make test's second run: only the modules with serial tests
        return "pytest.mark.serial" not in text or None
    if skipped & _module_marks(text):
        return True
    return None


def pytest_collection_modifyitems(config, items):
    """On a pytest-xdist worker (``make test``: ``--dist loadfile --no-loadscope-reorder``,
    modules handed out in this order), the modules with the most slow or browser tests
    first: the long ones start early and the short ones fill in at the end, so that the two
    workers finish together. The order within a module is kept (a stable sort on the
    module); every worker sorts the same collection the same way."""
    if not hasattr(config, "workerinput"):
        return
    heavy = Counter(
        item.path
        for item in items
        if item.get_closest_marker("slow") or item.get_closest_marker("browser")
    )
    items.sort(key=lambda item: -heavy[item.path])
