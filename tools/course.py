#!/usr/bin/env python3
"""The course edition of the book and the assignment notebooks, both made from the chapters.

Usage:
  python tools/course.py student OUT        the book with every solution removed, ready to build
  python tools/course.py assignments OUT    one assignment notebook per chapter (and a reference copy)

Each exercise of a chapter is followed by a gated solution::

    ```{solution-start} LABEL         (markdown: the worked solution in words)
    code cell tagged "solution"       ### BEGIN SOLUTION ... ### END SOLUTION
    code cell tagged "check"          asserts on what the solution computed
    ```{solution-end}

The markers are nbgrader's, so the assignments can also be released with nbgrader; this script
does the two things the course needs without nbgrader's server, database and exchange set-up.
"""
import re
import shutil
import sys
from pathlib import Path

import nbformat
import yaml

ROOT = Path(__file__).resolve().parent.parent
BOOK = ROOT / "book"
SOLUTION = re.compile(r"### BEGIN SOLUTION\n.*?### END SOLUTION", re.S)
STUB = "# YOUR CODE HERE\nraise NotImplementedError()"
SETUP = "import numpy as np\nimport sympy as sp\nimport horn\nfrom horn import symbolic as hs"


def student_config(config):
    """_config.yml for the course edition: the title says so, and solutions are hidden."""
    config = dict(config)
    config["title"] = f"{config['title']} (course edition)"
    sphinx = dict(config.get("sphinx", {}))
    sphinx["config"] = dict(sphinx.get("config", {}), hide_solutions=True)
    config["sphinx"] = sphinx
    return config


def without_solutions(nb):
    """The notebook with every gated solution (prose, solution and check cells) removed."""
    cells, inside = [], False
    for cell in nb.cells:
        if cell.cell_type == "markdown" and cell.source.lstrip().startswith("```{solution-start}"):
            inside = True
        if not inside:
            cells.append(cell)
        if cell.cell_type == "markdown" and cell.source.lstrip().startswith("```{solution-end}"):
            inside = False
    nb = nbformat.from_dict(nb)
    nb.cells = cells
    return nb


def student(out):
    out = Path(out)
    shutil.rmtree(out, ignore_errors=True)
    (out / "book").mkdir(parents=True)
    config = yaml.safe_load((ROOT / "_config.yml").read_text(encoding="utf-8"))
    (out / "_config.yml").write_text(yaml.safe_dump(student_config(config), sort_keys=False), encoding="utf-8")
    for name in ("_toc.yml", "references.bib"):
        shutil.copy(ROOT / name, out / name)
    for name in ("_static", "_ext"):
        shutil.copytree(ROOT / name, out / name, ignore=shutil.ignore_patterns("__pycache__"))
    for path in sorted(BOOK.glob("*.ipynb")):
        nbformat.write(without_solutions(nbformat.read(path, as_version=4)), out / "book" / path.name)


def _plain(text):
    """MyST roles to plain text: {doc}`x` -> x."""
    return re.sub(r"\{[\w:-]+\}`([^`]*)`", r"\1", text)


def exercises(nb):
    """``(label, statement, solution source, check source)`` for each exercise, in order."""
    found, statements = [], {}
    pending = None
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            for label, body in re.findall(r"```\{exercise\}\n:label: (\S+)\n(.*?)\n```", cell.source, re.S):
                statements[label] = body.strip()
            m = re.match(r"\s*```\{solution-start\} (\S+)", cell.source)
            if m:
                pending = [m.group(1), statements[m.group(1)], None, None]
        elif pending is not None:
            tags = cell.metadata.get("tags", [])
            if "solution" in tags:
                pending[2] = cell.source
            elif "check" in tags:
                pending[3] = cell.source
                found.append(tuple(pending))
                pending = None
    return found


def assignment(nb, title, reference=False):
    cells = [nbformat.v4.new_markdown_cell(
        f"# Assignment: {title}\n\nWork in the cells marked `YOUR CODE HERE`, replacing "
        "`raise NotImplementedError()` with your answer, then run the check cell below it: it passes "
        "silently when the answer is right and raises an error when it is not."),
             nbformat.v4.new_code_cell(SETUP)]
    for k, (label, statement, solution, check) in enumerate(exercises(nb), start=1):
        cells.append(nbformat.v4.new_markdown_cell(f"## Exercise {k}\n\n{_plain(statement)}"))
        answer = solution if reference else SOLUTION.sub(STUB, solution)
        cells.append(nbformat.v4.new_code_cell(answer, metadata={"tags": ["solution"]}))
        cells.append(nbformat.v4.new_code_cell(check, metadata={"tags": ["check"], "editable": False}))
    out = nbformat.v4.new_notebook(cells=cells)
    out.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    return out


def assignments(out):
    out = Path(out)
    shutil.rmtree(out, ignore_errors=True)
    (out / "solutions").mkdir(parents=True)
    written = []
    for path in sorted(BOOK.glob("*.ipynb")):
        nb = nbformat.read(path, as_version=4)
        if not exercises(nb):
            continue
        title = next(c.source.splitlines()[0].lstrip("# ") for c in nb.cells if c.cell_type == "markdown")
        nbformat.write(assignment(nb, title), out / path.name)
        nbformat.write(assignment(nb, title, reference=True), out / "solutions" / path.name)
        written.append(path.name)
    return written


if __name__ == "__main__":
    what, where = sys.argv[1], sys.argv[2]
    if what == "student":
        student(where)
    elif what == "assignments":
        print("\n".join(assignments(where)))
    else:
        sys.exit(f"unknown target {what!r}: use student or assignments")
