#!/usr/bin/env python3
"""Re-execute the book's notebooks in place, top to bottom, in a fresh ``python3`` kernel each.

Usage: python tools/execute_notebooks.py [NOTEBOOK ...]     (default: every book/*.ipynb)

Run from the top of the repository (``make notebooks`` does).  Each notebook runs with
its own folder as the working directory, no timing metadata is recorded, and a
notebook whose cell raises stops the run, so what is committed is what nbval checks.
"""
import os
import subprocess
import sys
from pathlib import Path

import nbformat
from nbclient import NotebookClient


def executed(nb, path, quiet=False, allow_errors=False):
    """``nb`` (read from ``path``) executed top to bottom, in place, without timing metadata.

    ``quiet``: the kernel's own stderr (its start-up warnings) goes nowhere, so that a notebook
    that executes others, as the proof ledger does, shows nothing of it in its outputs.
    ``allow_errors``: a cell that raises does not stop the run (the proofs' record then simply
    lacks what that cell would have established).
    """
    os.environ.setdefault("PYTHONHASHSEED", "0")
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    client = NotebookClient(nb, kernel_name="python3", timeout=900, record_timing=False, allow_errors=allow_errors,
                            resources={"metadata": {"path": str(Path(path).parent)}})
    client.execute(**({"stderr": subprocess.DEVNULL} if quiet else {}))
    for cell in nb.cells:
        cell.metadata.pop("execution", None)
    return nb


def main(argv):
    paths = [Path(p) for p in argv] or sorted(Path("book").glob("*.ipynb"))
    for path in paths:
        print(f"executing {path}", flush=True)
        nbformat.write(executed(nbformat.read(path, as_version=4), path), path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
