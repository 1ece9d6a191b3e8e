"""Doctest namespace: docstring examples may use ``np`` and the public ``horn`` names.

The examples of ``horn.symbolic`` see only that module's own names, such as its symbolic ``skew``.
Every nbval run of a notebook is recorded by ``tools/nbrecord.py`` (what its proofs established,
what its cells printed), for the proof tests and the portability passes.
"""
import sys
from pathlib import Path

import numpy as np
import pytest

import horn

sys.path.insert(0, str(Path(__file__).resolve().parent / "tools"))
pytest_plugins = ["nbrecord"]


@pytest.fixture(autouse=True)
def _doctest_names(request, doctest_namespace):
    numeric = not request.node.name.startswith("horn.symbolic")
    doctest_namespace["np"] = np
    for name in horn.__all__:
        if numeric:
            doctest_namespace[name] = getattr(horn, name)
        else:
            doctest_namespace.pop(name, None)
