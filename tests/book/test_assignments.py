"""The course material: every check passes on the reference solution and fails on the stub,
and the course edition of the book keeps no solution."""
import sys
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
import course  # noqa: E402

CHAPTERS = sorted(p.name for p in (ROOT / "book").glob("*.ipynb") if course.exercises(nbformat.read(p, 4)))


@pytest.fixture(scope="module")
def made(tmp_path_factory):
    out = tmp_path_factory.mktemp("assignments")
    assert course.assignments(out) == CHAPTERS
    return out


def run(path):
    nb = nbformat.read(path, as_version=4)
    NotebookClient(nb, kernel_name="python3", timeout=600, allow_errors=True,
                   resources={"metadata": {"path": str(path.parent)}}).execute()
    return nb


def errors(cell):
    return [o for o in cell.get("outputs", []) if o["output_type"] == "error"]


def test_every_chapter_with_exercises_has_at_least_three():
    assert len(CHAPTERS) >= 11
    for name in CHAPTERS:
        assert len(course.exercises(nbformat.read(ROOT / "book" / name, 4))) >= 3, name


@pytest.mark.parametrize("name", CHAPTERS)
def test_checks_pass_on_the_reference_and_fail_on_the_stub(made, name):
    reference = run(made / "solutions" / name)
    for cell in reference.cells:
        assert not errors(cell), f"{name}: {cell.source[:80]!r} fails on the reference solution"
    stub = run(made / name)
    checks = [c for c in stub.cells if "check" in c.metadata.get("tags", [])]
    assert checks and all(errors(c) for c in checks), f"{name}: a check passes on the stub"
    stubs = [c for c in stub.cells if "solution" in c.metadata.get("tags", [])]
    assert all("NotImplementedError" in c.source and "BEGIN SOLUTION" not in c.source for c in stubs)


def test_course_edition_keeps_no_solution(tmp_path):
    import yaml
    course.student(tmp_path)
    config = yaml.safe_load((tmp_path / "_config.yml").read_text())
    base = yaml.safe_load((ROOT / "_config.yml").read_text())
    assert config["sphinx"]["config"]["hide_solutions"] is True
    config["title"] = base["title"]
    del config["sphinx"]["config"]["hide_solutions"]
    assert config == base
    for path in (tmp_path / "book").glob("*.ipynb"):
        nb = nbformat.read(path, 4)
        text = "".join(c.source for c in nb.cells)
        assert "solution-start" not in text and "BEGIN SOLUTION" not in text, path.name
        assert not any("check" in c.metadata.get("tags", []) for c in nb.cells)
    assert sorted(p.name for p in (tmp_path / "book").glob("*.ipynb")) == sorted(p.name for p in (ROOT / "book").glob("*.ipynb"))
