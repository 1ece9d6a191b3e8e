#!/usr/bin/env python3
"""The course edition of the book and the assignment notebooks, both made from the chapters.

Usage:
  python tools/course.py student OUT        the book with every solution removed, ready to build
  python tools/course.py assignments OUT    an nbgrader course directory: source/ with the solutions,
                                            and release/ made from it by nbgrader generate_assignment

Each exercise of a chapter is followed by a gated solution::

    ```{solution-start} LABEL         (markdown: the worked solution in words)
    code cell tagged "solution"       ### BEGIN SOLUTION ... ### END SOLUTION
    code cell tagged "check"          asserts on what the solution computed
    ```{solution-end}

Each assignment is an nbgrader source notebook.  Its first code cell installs horn from the wheel
beside it where horn is missing or another version.  Each exercise starts afresh (a locked cell forgets the earlier
exercises' names and runs the chapter's set-up again); its answer cell is an nbgrader solution cell;
its check is an autograded test cell worth a point.  The book's check cell has two parts, each
opened by a comment line:

    # Properties ...    asserts that any right answer passes (a shape, a symmetry, a unit norm, the
                        condition it must satisfy): the assignment's visible tests
    # Values ...        asserts that only the right answer passes: graded, never released

Every assert carries a message that says what is wrong without giving the answer away.  The whole
check goes to ``grading/checks/<chapter>.json`` in the course directory; nbgrader's autograde runs it
outside the student's kernel, on the answers read from it as data (``tools/grading.py``), and the
feedback gives each failed assert's message.  A line ``# Graded without: horn.f`` in a check's values
names a library function that a function answer must not call.  An exercise that asks for an
explanation or a derivation gets a manually graded answer cell too.

``make assignments`` may run again in the middle of a term: it rewrites ``source/``, the grader and
checks in ``grading/``, and ``release/``, and leaves ``submitted/``, ``autograded/``, ``feedback/``, the gradebook and the
instructor's ``nbgrader_config.py`` as they are.  ``tests/book/test_assignments.py`` runs a whole
term on nbgrader itself.
"""
import ast
import builtins
import importlib.util
import json
import os
import re
import shutil
import sys
import tempfile
from pathlib import Path

import nbformat
import yaml

import distribution

ROOT = Path(__file__).resolve().parent.parent
BOOK = ROOT / "book"
SOLUTION = re.compile(r"### BEGIN SOLUTION\n.*?### END SOLUTION", re.S)
STUB = "# YOUR CODE HERE\nraise NotImplementedError()"
SETUP = "import numpy as np\nimport sympy as sp\nimport horn\nfrom horn import symbolic as hs"


def student_config(config):
    """_config.yml for the course edition: the title says so, solutions are hidden, and no button
    leads to the full notebooks (launch, download, repository)."""
    config = dict(config)
    config["title"] = f"{config['title']} (course edition)"
    sphinx = dict(config.get("sphinx", {}))
    # Jupyter Book 1.x does not pass html.use_download_button to the theme, so the theme's options
    # are given whole: no launch, download, repository or issues button.
    theme = {"search_bar_text": "Search this book...", "path_to_docs": ".", "home_page_in_toc": True,
             "use_download_button": False, "use_repository_button": False, "use_edit_page_button": False,
             "use_issues_button": False, "launch_buttons": {}}
    sphinx["config"] = dict(sphinx.get("config", {}), hide_solutions=True, html_theme_options=theme)
    config["sphinx"] = sphinx
    config.pop("launch_buttons", None)
    config["html"] = dict(config.get("html", {}), use_repository_button=False, use_download_button=False)
    return config


#: What the introduction says of the solutions, and what the course edition says instead.
#: The introduction's sentence about the solutions, as words (line breaks may fall anywhere), and the
#: course edition's instead.
FOLDED = "with the solutions folded away until you open them."
LEFT_OUT = "whose solutions this course edition leaves out (the full book has them, folded away)."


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
        nb = without_solutions(nbformat.read(path, as_version=4))
        if path.stem == "00-intro":
            folded = re.compile(r"\s+".join(map(re.escape, FOLDED.split())))
            cell = next(c for c in nb.cells if folded.search(c.source))
            cell.source = folded.sub(LEFT_OUT, cell.source)
        nbformat.write(nb, out / "book" / path.name)


def _plain(text):
    """MyST roles to plain text: {doc}`x` -> x."""
    return re.sub(r"\{[\w:-]+\}`([^`]*)`", r"\1", text)


def exercises(nb, with_prose=False):
    """``(label, statement, solution source, check source)`` for each exercise, in order.

    ``with_prose``: also the worked solution in words, as a fifth item.
    """
    found, statements = [], {}
    pending = None
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            for label, body in re.findall(r"```\{exercise\}\n:label: (\S+)\n(.*?)\n```", cell.source, re.S):
                statements[label] = body.strip()
            m = re.match(r"\s*```\{solution-start\} (\S+)", cell.source)
            if m:
                prose = re.sub(r"\A\s*```\{solution-start\}[^\n]*\n(:[^\n]*\n)*```\n", "", cell.source)
                pending = [m.group(1), statements[m.group(1)], None, None, prose]
        elif pending is not None:
            tags = cell.metadata.get("tags", [])
            if "solution" in tags:
                pending[2] = cell.source
            elif "check" in tags:
                pending[3] = cell.source
                found.append(tuple(pending) if with_prose else tuple(pending[:4]))
                pending = None
    return found


#: The names every assignment's set-up cell defines, which a check may read without an answer defining them.
PROVIDED = {"np", "sp", "horn", "hs", "plt", "cv2", "math"}
#: Statements that ask for words or a derivation by hand get a manually graded answer cell too.
WRITTEN = re.compile(r"\b(explain|why|show that|by hand|derive|deduce|describe|in words|name the|say why)\b|\?",
                     re.I)


def written_answers(nb):
    """The manually graded written-answer cells of an assignment notebook (one that
    :func:`assignment` made): markdown cells that nbgrader grades and in which the student writes."""
    return [cell for cell in nb.cells if cell.cell_type == "markdown"
            and cell.metadata.get("nbgrader", {}).get("solution") and cell.metadata["nbgrader"].get("grade")]


def _nbgrader(grade_id, grade=False, solution=False, locked=True, points=None):
    meta = {"grade": grade, "grade_id": grade_id, "locked": locked, "schema_version": 3, "solution": solution}
    if points is not None:
        meta["points"] = points
    return {"nbgrader": meta}


def names_read(check, provided=()):
    """The names a check cell reads that it does not define itself: what the answer must define."""
    tree = ast.parse(check)
    assigned = {n.id for n in ast.walk(tree) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Store)}
    assigned |= {a.arg for n in ast.walk(tree) if isinstance(n, (ast.Lambda, ast.FunctionDef)) for a in n.args.args}
    assigned |= {n.name for n in ast.walk(tree) if isinstance(n, ast.FunctionDef)}        # a helper the check defines
    assigned |= {alias.asname or alias.name for n in ast.walk(tree) if isinstance(n, (ast.Import, ast.ImportFrom))
                 for alias in n.names}
    loaded = [n.id for n in ast.walk(tree) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Load)]
    builtin = set(dir(builtins))
    return list(dict.fromkeys(n for n in loaded if n not in assigned and n not in PROVIDED
                              and n not in provided and n not in builtin))


def _defined(source):
    """Names a cell assigns at its top level."""
    tree = ast.parse(source.replace("%config", "# %config"))
    return {t.id for n in tree.body if isinstance(n, (ast.Assign, ast.AnnAssign)) for t in
            (n.targets if isinstance(n, ast.Assign) else [n.target]) for t in ast.walk(t) if isinstance(t, ast.Name)} | \
           {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}


def exercise_numbers():
    """``{label: n}``: the number the book shows for each exercise (sphinx-exercise counts them
    through the whole book, in the order of the table of contents)."""
    numbers = {}
    for path in sorted(BOOK.glob("*.ipynb")):
        for cell in nbformat.read(path, as_version=4).cells:
            if cell.cell_type == "markdown":
                for label in re.findall(r"```\{exercise\}\n:label: (\S+)", cell.source):
                    numbers[label] = len(numbers) + 1
    return numbers


#: The comment lines that split a book check cell into its visible and its graded part.
PROPERTIES, VALUES = "# Properties", "# Values"


def split_check(check):
    """``(properties, values)`` of a book check cell: the asserts any right answer passes (the
    assignment's visible tests) and those only the right answer passes (graded, never released)."""
    lines = check.rstrip().splitlines()
    starts = [k for k, line in enumerate(lines) if line.startswith(VALUES)]
    if len(starts) != 1 or not lines[0].startswith(PROPERTIES):
        raise ValueError(f"a check cell must open with a {PROPERTIES!r} line and have one {VALUES!r} line:\n{check}")
    return "\n".join(lines[1:starts[0]]).strip(), "\n".join(lines[starts[0] + 1:]).strip()


#: The end of every test cell: what happens when the assignment is graded.
GRADED = ("# When the assignment is graded, these checks and the exercise's graded values run outside this\n"
          "# notebook, on what your answer cell defines (functions on inputs drawn then).")
#: A line of a check's values that names library functions a function answer must do without.
WITHOUT = "# Graded without:"

#: The locked cell before each answer: the exercise starts from the chapter's set-up alone.
FRESH = ("%reset -f\n# A fresh start: the names of earlier exercises are forgotten, and the chapter's set-up "
         "runs again.\n")


def chapter_setup(nb):
    """The chapter's set-up cell (its first code cell after the install cell), without IPython magics."""
    context = next((c.source for c in nb.cells if c.cell_type == "code"
                    and "install" not in c.metadata.get("tags", [])), "")
    context = "\n".join(line for line in context.splitlines() if not line.lstrip().startswith("%"))
    return context if "import horn" in context else f"{SETUP}\n{context}".rstrip()


def functions(solution):
    """``{name: signature}`` of the functions a solution defines at its top level (``def`` or a
    lambda assigned to a name): ``{"swapped": "swapped(b, R)"}``."""
    found = {}
    for node in ast.parse(solution).body:
        if isinstance(node, ast.FunctionDef):
            found[node.name] = f"{node.name}({', '.join(a.arg for a in node.args.args)})"
        elif isinstance(node, ast.Assign) and isinstance(node.value, ast.Lambda):
            for target in node.targets:
                if isinstance(target, ast.Name):
                    found[target.id] = f"{target.id}({', '.join(a.arg for a in node.value.args.args)})"
    return found


def answer_names(check, solution, provided):
    """The names the exercise grades, in the order the check reads them: those no set-up defines
    (``provided``: what the chapter's set-up defines), and the set-up's that the solution redefines."""
    return names_read(check, provided - _defined(solution))


def graded_names(check, solution, provided):
    """:func:`answer_names` as the answer cell's first line lists them: a function by its signature
    (``swapped(b, R)``)."""
    signatures = functions(solution)
    return [signatures.get(name, name) for name in answer_names(check, solution, provided)]


def without(check):
    """The library functions that a check's ``# Graded without:`` line names."""
    return [name.strip() for line in split_check(check)[1].splitlines() if line.startswith(WITHOUT)
            for name in line[len(WITHOUT):].split(",") if name.strip()]


def checks(nb):
    """What the grader needs of a chapter (``grading/checks/<chapter>.json``): the chapter's set-up, and
    for each exercise its whole check cell, the names it reads from the answer, the functions among
    them, and the library functions those must do without."""
    setup = chapter_setup(nb)
    provided = _defined(setup)
    exercises_ = {}
    for label, _, solution, check in exercises(nb):
        answers = answer_names(check, solution, provided)
        exercises_[label] = {"check": check, "answers": answers,
                             "functions": {n: s for n, s in functions(solution).items() if n in answers},
                             "without": without(check)}
    return {"setup": setup, "exercises": exercises_}


def assignment(nb, stem, title, numbers=None, wheel=None):
    """The chapter's exercises as one nbgrader source notebook: an install cell (for ``wheel``, the
    file name of horn's wheel beside the notebook), and for each exercise a fresh set-up, the
    answer cell, a written answer where one is asked for, and the test cell."""
    setup = chapter_setup(nb)
    provided = _defined(setup)
    cells = [nbformat.v4.new_markdown_cell(
        f"# Assignment {stem[:2]}: {title}\n\n"
        "The exercises of the chapter of the same name, numbered as in the book. For each one:\n\n"
        "* run the locked cell above the answer cell: each exercise starts afresh from the chapter's "
        "set-up, so nothing from an earlier exercise carries over;\n"
        "* write your code in the answer cell, which names the variables the tests read, replacing "
        "`raise NotImplementedError()`;\n"
        "* run the test cell below it: it checks what any right answer has (a shape, a symmetry, a "
        "unit length, the condition it must satisfy) and says what is missing or wrong; the values "
        "themselves are checked when the assignment is graded, and the feedback says what was wrong, "
        "not what the answer is;\n"
        "* where the exercise asks you to explain or derive, write your answer in the text cell "
        "marked `YOUR ANSWER HERE`; it is graded by hand.\n\n"
        "Symbolic answers must be exact: write $\\tfrac12$ as `sp.Rational(1, 2)`, not `0.5`.\n\n"
        "On a machine without horn, the first code cell installs it, and what the assignment needs, "
        "from the wheel that comes with the assignment.",
        metadata=_nbgrader(f"{stem}-intro"))]
    if wheel:
        cells.append(nbformat.v4.new_code_cell(distribution.install_source(wheel),
                                               metadata=_nbgrader(f"{stem}-install")))
    for label, statement, solution, check, prose in exercises(nb, with_prose=True):
        properties, _ = split_check(check)
        needed = names_read(check, provided)                              # no set-up defines them
        listed = graded_names(check, solution, provided)                 # the set-up's too, if redefined
        number = f" {numbers[label]}" if numbers else ""
        graded = f"\n\nGraded: {', '.join(f'`{n}`' for n in listed)}." if listed else ""
        cells.append(nbformat.v4.new_markdown_cell(f"## Exercise{number} (`{label}`)\n\n{_plain(statement)}{graded}",
                                                   metadata=_nbgrader(f"{label}-statement")))
        cells.append(nbformat.v4.new_code_cell(FRESH + setup, metadata=_nbgrader(f"{label}-setup")))
        header = f"# Your answer defines: {', '.join(listed)}\n" if listed else ""
        cells.append(nbformat.v4.new_code_cell(header + solution,
                                               metadata=_nbgrader(f"{label}-answer", solution=True, locked=False)))
        if WRITTEN.search(statement):
            cells.append(nbformat.v4.new_markdown_cell(
                "### BEGIN SOLUTION\n" + _plain(prose).strip() + "\n### END SOLUTION",
                metadata=_nbgrader(f"{label}-written", grade=True, solution=True, locked=False, points=1)))
        visible = "".join(f"assert {name!r} in globals(), \"define {name} in the answer cell above\"\n"
                          for name in needed)
        cells.append(nbformat.v4.new_code_cell(f"{visible}{properties}\n{GRADED}",
                                               metadata=_nbgrader(f"{label}-check", grade=True, points=1)))
    out = nbformat.v4.new_notebook(cells=cells)
    out.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    return out


#: The course's grading, from ``tools/``: each file's name in ``grading/``.
GRADING = {"grading.py": "__init__.py", "grading_wire.py": "wire.py", "grading_kernel.py": "kernel.py",
           "grading_cells.py": "cells.py"}


def assignments(out):
    """An nbgrader course directory, made or brought up to date: ``nbgrader_config.py`` (only if
    missing), ``grading/`` (the grader, and ``checks/<chapter>.json`` for each assignment) and
    ``source/<chapter>/`` with the notebook and horn's wheel.  Nothing that students or graders made
    (``submitted/``, ``autograded/``, ``feedback/``, the gradebook, ``grading/*.json``) is touched.
    The course directory, ``grading/`` and the checks are made readable by their owner alone."""
    out = Path(out).resolve()
    (out / "source").mkdir(parents=True, exist_ok=True)
    os.chmod(out, 0o700)
    if not (out / "nbgrader_config.py").exists():
        shutil.copy(ROOT / "tools" / "nbgrader_config.py", out / "nbgrader_config.py")
    (out / "exchange").mkdir(exist_ok=True)                   # nbgrader's exchange (nbgrader_config.py)
    grading = out / "grading"
    (grading / "checks").mkdir(parents=True, exist_ok=True)
    os.chmod(grading, 0o700)
    os.chmod(grading / "checks", 0o700)
    for tool, name in GRADING.items():
        shutil.copy(ROOT / "tools" / tool, grading / name)
    (grading / "checks.py").unlink(missing_ok=True)          # an earlier layout: every assignment's values in one file
    written, numbers = [], exercise_numbers()
    with tempfile.TemporaryDirectory() as tmp:
        wheel = distribution.build_wheel(tmp)
        for path in sorted(BOOK.glob("*.ipynb")):
            nb = nbformat.read(path, as_version=4)
            if not exercises(nb):
                continue
            title = next(c.source.splitlines()[0].lstrip("# ") for c in nb.cells if c.cell_type == "markdown")
            folder = out / "source" / path.stem
            shutil.rmtree(folder, ignore_errors=True)      # made from the book: edit the chapter, not this
            folder.mkdir()
            nbformat.write(assignment(nb, path.stem, title, numbers, wheel.name), folder / path.name)
            shutil.copy(wheel, folder / wheel.name)
            target = grading / "checks" / f"{path.stem}.json"
            target.write_text(json.dumps(checks(nb), indent=1), encoding="utf-8")
            os.chmod(target, 0o600)
            written.append(path.stem)
    return written


def api(course):
    """nbgrader's own Python API (what its command line and formgrader run) on a course directory,
    in this process, with the course's own ``nbgrader_config.py``."""
    from nbgrader.apps import NbGraderAPI
    from nbgrader.coursedir import CourseDirectory
    from traitlets.config.loader import PyFileConfigLoader
    config = PyFileConfigLoader("nbgrader_config.py", path=str(Path(course).resolve())).load_config()
    tools = str(Path(sys.executable).parent)         # nbgrader runs alembic, from the venv, on its gradebook
    if tools not in os.environ.get("PATH", "").split(os.pathsep):
        os.environ["PATH"] = tools + os.pathsep + os.environ.get("PATH", "")
    return NbGraderAPI(coursedir=CourseDirectory(config=config), config=config)


def _done(call, what):
    """Run an nbgrader API call; raise with its log if it failed."""
    result = call()
    if not result.get("success"):
        raise RuntimeError(f"nbgrader {what} failed:\n{result.get('error', '')}\n{result.get('log', '')[-3000:]}")
    return result


def release(course, names=None):
    """``nbgrader generate_assignment`` for every assignment (or those named): the student versions in ``release/``."""
    grader = api(course)
    spec = importlib.util.spec_from_file_location("course_grading_cells", ROOT / "tools" / "grading_cells.py")
    cells = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(cells)
    for name in names or sorted(p.name for p in (Path(course) / "source").iterdir()):
        _done(lambda: grader.generate_assignment(name, force=True, create=True), f"generate_assignment {name}")
        for notebook in sorted((Path(course) / "release" / name).glob("*.ipynb")):
            cells.record_release(nbformat.read(notebook, as_version=4), Path(course) / "grading")


def autograde(course, name, student="*"):
    """``nbgrader autograde`` of one assignment for every submitted student (or one), students created
    as needed; nbgrader's result, with its log."""
    grader = api(course)
    return _done(lambda: grader.autograde(name, student, force=True, create=True), f"autograde {name}")


def feedback(course, name, student=None):
    """``nbgrader generate_feedback`` of one assignment for every autograded student (or one)."""
    grader = api(course)
    return _done(lambda: grader.generate_feedback(name, student, force=True), f"generate_feedback {name}")


if __name__ == "__main__":
    what, where = sys.argv[1], sys.argv[2]
    if what == "student":
        student(where)
    elif what == "assignments":
        print("\n".join(assignments(where)))
        release(where)
    else:
        sys.exit(f"unknown target {what!r}: use student or assignments")
