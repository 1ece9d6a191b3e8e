"""pytest plugin: what each nbval run of a notebook established and printed, kept for the other checks.

Each notebook is executed once per configuration (plain under ``make test``, perturbed and
reduced-SIMD under ``make portable``), by nbval.  For every notebook nbval runs, this plugin keeps

* the labels the notebook's proof cells established: ``horn.statements.establish`` appends each to
  the file named by ``$HORN_PROOF_RECORD``, which is set for the notebook's kernel alone;
* every code cell's outputs as nbval received them from the kernel, figures included;

in ``_build/nbval/<run>/<stem>.json``, where ``<run>`` is ``$HORN_NBVAL_RUN`` (``plain`` unless set).

A notebook whose proof cells ran without establishing every statement they are tagged with
fails the session, naming the statements.  When a session has run every chapter with a proof cell
in full, and no code that a proof runs changed meanwhile, the labels are written to the proof
record that ``book/proofs.py`` reads (:func:`proofs.store`), so that the proof tests and the ledger
page need no execution of their own.  ``tools/portable.py`` compares the outputs of two runs
(``comparable``): that is the check that the book's outputs are the same from one execution to
the next.
"""
import hashlib
import json
import os
import sys
import uuid
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
RUNS = ROOT / "_build" / "nbval"
sys.path.insert(0, str(ROOT / "book"))
import proofs  # noqa: E402

_records = {}        # notebook path -> the record being made, in this process
_cells = {}          # notebook path -> how many cells were collected


def run_dir(run=None):
    """Where the records of the run ``run`` (default ``$HORN_NBVAL_RUN`` or ``plain``) are kept."""
    return RUNS / (run or os.environ.get("HORN_NBVAL_RUN", "plain"))


def digest(path):
    """The hash of a notebook file: a record counts only for the notebook that produced it."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def read(path, run=None):
    """The record of notebook ``path`` in run ``run``, or None if there is none for this version of it."""
    file = run_dir(run) / f"{Path(path).stem}.json"
    if not file.exists():
        return None
    record = json.loads(file.read_text(encoding="utf-8"))
    return record if record["sha"] == digest(path) and record["complete"] else None


def _is_cell(item):
    return type(item).__name__ == "IPyNbCell"


def pytest_configure(config):
    if not hasattr(config, "workerinput"):          # the controller, or a session without workers
        os.environ["HORN_NBVAL_SESSION"] = uuid.uuid4().hex   # the workers inherit it
        config._horn_proof_key = proofs.key(proofs.proof_notebooks())


@pytest.hookimpl(tryfirst=True)            # before pytest-xdist reads the groups
def pytest_collection_modifyitems(items):
    """Count each notebook's cells, and keep them together on one worker (``--dist loadgroup``)."""
    for item in items:
        if _is_cell(item):
            path = Path(str(item.fspath))
            _cells[path] = _cells.get(path, 0) + 1
            item.add_marker(pytest.mark.xdist_group(path.stem))


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_setup(item):
    """Before a notebook's kernel starts (in its first cell's set-up), name its proof record."""
    if not _is_cell(item):
        yield
        return
    path = Path(str(item.fspath))
    if path not in _records:
        folder = run_dir()
        folder.mkdir(parents=True, exist_ok=True)
        proof_file = folder / f"{path.stem}.proofs.jsonl"
        proof_file.write_text("")
        _records[path] = {"notebook": path.name, "sha": digest(path), "session": os.environ.get("HORN_NBVAL_SESSION"),
                          "cells": [], "proof_file": str(proof_file)}
        os.environ["HORN_PROOF_RECORD"] = str(proof_file)
    try:
        yield
    finally:
        os.environ.pop("HORN_PROOF_RECORD", None)   # for this notebook's kernel only


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_call(item):
    yield
    if _is_cell(item) and item.test_outputs is not None:
        _records[Path(str(item.fspath))]["cells"].append(
            {"cell": item.cell_num, "checked": bool(item.options["check"]),
             "outputs": json.loads(json.dumps(item.test_outputs))})


def pytest_runtest_teardown(item, nextitem):
    """After a notebook's last cell: its record, complete if every collected cell ran."""
    if not _is_cell(item) or (nextitem is not None and str(nextitem.fspath) == str(item.fspath)):
        return
    path = Path(str(item.fspath))
    record = _records.pop(path)
    proof_file = Path(record.pop("proof_file"))
    record["proofs"] = [json.loads(line)["label"] for line in proof_file.read_text().splitlines()]
    proof_file.unlink()
    record["complete"] = len(record["cells"]) == _cells.get(path)
    (run_dir() / f"{path.stem}.json").write_text(json.dumps(record), encoding="utf-8")


def unestablished(path, record):
    """The labels that the proof cells of notebook ``path`` are tagged with and that its run did
    not establish (a label is established when it or one of its parts, ``label/part``, is)."""
    got = record["proofs"]
    tagged = [label for *_, tags in proofs.cells("proof", [path]) for label in proofs.labels_of(tags)]
    return [label for label in dict.fromkeys(tagged)
            if not any(g == label or g.startswith(label + "/") for g in got)]


def pytest_sessionfinish(session):
    """On the controller: fail the session if a notebook it ran left a tagged statement
    unestablished, and store the proof record if it ran every proof chapter in full."""
    config = session.config
    if hasattr(config, "workerinput"):
        return
    ours = os.environ.get("HORN_NBVAL_SESSION")
    for path in sorted(proofs.BOOK.glob("*.ipynb")):
        record = read(path)
        if record is not None and record["session"] == ours:
            missing = unestablished(path, record)
            if missing:
                print(f"\n{path.name}: its proof cells did not establish {', '.join(missing)}")
                session.exitstatus = pytest.ExitCode.TESTS_FAILED
    notebooks = proofs.proof_notebooks()
    records = [read(path) for path in notebooks]
    if any(r is None or r["session"] != ours for r in records):
        return
    if proofs.key(notebooks) != config._horn_proof_key:
        return                                       # something a proof runs changed during the run
    proofs.store(config._horn_proof_key, {path.stem: r["proofs"] for path, r in zip(notebooks, records)})
