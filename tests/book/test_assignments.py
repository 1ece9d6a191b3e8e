"""The course: nbgrader itself releases and autogrades every assignment, and the course edition of
the book keeps no solution.

Each test worker makes one nbgrader course directory from the chapters.  For each chapter,
nbgrader's own API (what its command line runs) generates the student version and autogrades four
submissions, one notebook a student with every exercise in it, into nbgrader's own sqlite gradebook:
the reference solutions, which must get every autograded point; the untouched stubs, which must get none, each test failing with a message; a plausible wrong
answer to every exercise, which must lose that exercise's point; and a correct answer written
differently from the reference, which must earn it (``tests/book/answers.py``).
"""
import shutil
import sys
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
import course  # noqa: E402

sys.path.insert(0, str(Path(__file__).parent))
from answers import ANSWERS  # noqa: E402

CHAPTERS = sorted(p.stem for p in (ROOT / "book").glob("*.ipynb") if course.exercises(nbformat.read(p, 4)))


#: One chapter's assignment at a time, each on one worker (``--dist loadgroup``), graded once.
BY_CHAPTER = [pytest.param(name, marks=pytest.mark.xdist_group(f"assignment-{name}")) for name in CHAPTERS]


def submit(root, name):
    """The four students' submissions of assignment ``name``: one notebook each, every exercise in it."""
    for student, version in (("reference", root / "source"), ("stub", root / "release")):
        folder = root / "submitted" / student / name
        folder.mkdir(parents=True)
        shutil.copy(version / name / f"{name}.ipynb", folder / f"{name}.ipynb")
    for student in ("wrong", "alternative"):
        nb = nbformat.read(root / "release" / name / f"{name}.ipynb", 4)
        for cell in nb.cells:
            grade_id = cell.metadata["nbgrader"]["grade_id"]
            if grade_id.endswith("-answer"):
                header = cell.source.splitlines()[0] if cell.source.startswith("# Your answer") else ""
                cell.source = header + "\n" + ANSWERS[grade_id[:-len("-answer")]][student]
        folder = root / "submitted" / student / name
        folder.mkdir(parents=True)
        nbformat.write(nb, folder / f"{name}.ipynb")


@pytest.fixture(scope="session")
def course_root(tmp_path_factory):
    """A course directory with every assignment's source (one for each worker of the test run)."""
    root = tmp_path_factory.mktemp("course")
    assert course.assignments(root) == CHAPTERS
    return root


@pytest.fixture(scope="module")
def graded(request, course_root):
    """The course directory with assignment ``name`` released, submitted by the four students and
    autograded by nbgrader, and its gradebook."""
    from nbgrader.api import Gradebook
    name, root = request.param, course_root
    course.release(root, [name])
    submit(root, name)
    course.autograde(root, name)
    gradebook = Gradebook(f"sqlite:///{root / 'gradebook.db'}")
    yield name, root, gradebook
    gradebook.close()


def _cells(root, where, name):
    return nbformat.read(root / where / name / f"{name}.ipynb", 4).cells


def test_every_chapter_with_exercises_has_at_least_three():
    assert len(CHAPTERS) >= 11
    for name in CHAPTERS:
        assert len(course.exercises(nbformat.read(ROOT / "book" / f"{name}.ipynb", 4))) >= 3, name


def test_assignments_carry_nbgrader_metadata(tmp_path):
    course.assignments(tmp_path)
    ids = set()
    for name in CHAPTERS:
        cells = _cells(tmp_path, "source", name)
        kinds = {"answer": 0, "check": 0, "written": 0}
        for cell in cells:
            meta = cell.metadata["nbgrader"]
            assert meta["schema_version"] == 3 and meta["grade_id"] not in ids
            ids.add(meta["grade_id"])
            kind = meta["grade_id"].rsplit("-", 1)[-1]
            if kind == "answer":
                assert meta["solution"] and not meta["grade"] and "### BEGIN SOLUTION" in cell.source
            elif kind == "check":
                assert meta["grade"] and meta["locked"] and meta["points"] == 1 and "### BEGIN HIDDEN TESTS" in cell.source
            elif kind == "written":
                assert meta["grade"] and meta["solution"] and cell.cell_type == "markdown" and meta["points"] == 1
            else:
                assert meta["locked"] and not meta["grade"] and not meta["solution"]
            kinds[kind] = kinds.get(kind, 0) + 1
        assert kinds["answer"] == kinds["check"] >= 3, name
        sheet = nbformat.read(tmp_path / "source" / name / f"{name}.ipynb", 4)
        assert len(course.written_answers(sheet)) == kinds["written"], f"{name}: the written answers are miscounted"
    assert sum(1 for i in ids if i.endswith("-written")) >= 15


@pytest.mark.parametrize("graded", BY_CHAPTER, indirect=True)
def test_released_assignments_give_nothing_away(graded):
    name, root, _ = graded
    for cell in _cells(root, "release", name):
        assert "BEGIN SOLUTION" not in cell.source and "HIDDEN TESTS" not in cell.source, name
    answers = [c for c in _cells(root, "release", name) if c.metadata["nbgrader"]["grade_id"].endswith("-answer")]
    assert all("raise NotImplementedError()" in c.source for c in answers)
    assert not (root / "release" / "solutions").exists()


@pytest.mark.parametrize("graded", BY_CHAPTER, indirect=True)
def test_reference_gets_every_autograded_point_and_the_stub_none(graded):
    name, root, gradebook = graded
    checks = [c.metadata["nbgrader"]["grade_id"] for c in _cells(root, "source", name)
              if c.metadata["nbgrader"]["grade_id"].endswith("-check")]
    for grade_id in checks:
        ref = gradebook.find_grade(grade_id, name, name, "reference")
        assert ref.score == ref.max_score == 1, f"{name} {grade_id}: the reference solution loses points"
        stub = gradebook.find_grade(grade_id, name, name, "stub")
        assert stub.score == 0, f"{name} {grade_id}: the stub gets points"
    for cell in _cells(root, "autograded/stub", name):
        if cell.metadata["nbgrader"]["grade_id"].endswith("-check"):
            errors = [o for o in cell.outputs if o["output_type"] == "error"]
            assert errors, f"{name}: {cell.metadata['nbgrader']['grade_id']} passes on the stub"
            assert errors[0]["ename"] != "NameError" and errors[0]["evalue"], \
                f"{name}: {cell.metadata['nbgrader']['grade_id']} fails without a message: {errors[0]['ename']}"


def test_every_exercise_has_a_wrong_and_an_alternative_answer():
    labels = [e[0] for name in CHAPTERS for e in course.exercises(nbformat.read(ROOT / "book" / f"{name}.ipynb", 4))]
    assert sorted(labels) == sorted(ANSWERS)


@pytest.mark.parametrize("graded", BY_CHAPTER, indirect=True)
def test_a_wrong_answer_loses_the_point_and_a_different_correct_one_earns_it(graded):
    name, root, gradebook = graded
    for cell in _cells(root, "source", name):
        grade_id = cell.metadata["nbgrader"]["grade_id"]
        if grade_id.endswith("-check"):
            wrong = gradebook.find_grade(grade_id, name, name, "wrong")
            assert wrong.score == 0, f"{name} {grade_id}: the wrong answer earns the point"
            alternative = gradebook.find_grade(grade_id, name, name, "alternative")
            assert alternative.score == 1, f"{name} {grade_id}: a correct answer written differently loses the point"


def test_course_edition_keeps_no_solution(tmp_path):
    import yaml
    course.student(tmp_path)
    config = yaml.safe_load((tmp_path / "_config.yml").read_text())
    base = yaml.safe_load((ROOT / "_config.yml").read_text())
    assert config["sphinx"]["config"]["hide_solutions"] is True
    assert "launch_buttons" not in config
    assert not config["html"]["use_download_button"] and not config["html"]["use_repository_button"]
    config["title"] = base["title"]
    assert config["sphinx"]["config"]["html_theme_options"]["use_download_button"] is False
    del config["sphinx"]["config"]["hide_solutions"]
    del config["sphinx"]["config"]["html_theme_options"]
    config["html"] = base["html"]
    config["launch_buttons"] = base["launch_buttons"]
    assert config == base
    intro = "".join(c.source for c in nbformat.read(tmp_path / "book" / "00-intro.ipynb", 4).cells)
    words = " ".join(intro.split())
    assert course.LEFT_OUT in words and course.FOLDED not in words
    for path in (tmp_path / "book").glob("*.ipynb"):
        nb = nbformat.read(path, 4)
        text = "".join(c.source for c in nb.cells)
        assert "solution-start" not in text and "BEGIN SOLUTION" not in text, path.name
        assert not any("check" in c.metadata.get("tags", []) for c in nb.cells)
    assert sorted(p.name for p in (tmp_path / "book").glob("*.ipynb")) == sorted(p.name for p in (ROOT / "book").glob("*.ipynb"))
