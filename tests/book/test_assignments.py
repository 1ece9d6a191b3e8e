"""The course through a whole term, on nbgrader itself, and the course edition of the book.

Each test worker makes one nbgrader course directory from the chapters.  For each chapter,
nbgrader's own API (what its command line and formgrader run) releases the assignment, and
students submit it, one notebook each with every exercise in it:

- ``reference``: the book's solutions, which must earn every autograded point;
- ``stub``: the released notebook untouched, which must earn none, each test failing with a message;
- ``wrong``: a plausible wrong answer to every exercise, which must lose each point, and whose
  feedback must say, for each lost point, what is wrong;
- ``alternative``: a correct answer written differently, which must earn each point
  (``tests/book/answers.py``);
- ``more-1``, ``more-2``: answers that instructors saw students submit (``MORE``), each graded as a
  fair check grades it.

nbgrader autogrades them (with half its default time limit for each cell), an instructor
grades a written answer by hand, nbgrader generates the feedback, and then, in the middle of the
term, ``make assignments`` runs again.  Every grade, submission and feedback file must survive it,
and the grades must export.  No feedback file may show a hidden test or a value it checks.
"""
import ast
import csv
import html
import importlib.util
import re
import shutil
import sys
from pathlib import Path
from types import SimpleNamespace

import nbformat
import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
import course  # noqa: E402

# The course's grading harness, by its file: the name "grading" is the course directory's package,
# which nbgrader's configuration imports in this process.
_spec = importlib.util.spec_from_file_location("grading_harness", ROOT / "tools" / "grading.py")
grading = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(grading)

sys.path.insert(0, str(Path(__file__).parent))
from answers import ANSWERS, MORE  # noqa: E402

CHAPTERS = sorted(p.stem for p in (ROOT / "book").glob("*.ipynb") if course.exercises(nbformat.read(p, 4)))
EXERCISES = {name: course.exercises(nbformat.read(ROOT / "book" / f"{name}.ipynb", 4)) for name in CHAPTERS}
#: The time limit of each cell when the tests grade, half nbgrader's default of 30 s.
TIMEOUT = 15
#: The entropy the tests' grading mixes into the checks' seeds, so that every run draws the same inputs, and others than the book's.
SALT = 20261225

#: One chapter's assignment at a time, each on one worker (``--dist loadgroup``), graded once.
BY_CHAPTER = [pytest.param(name, marks=pytest.mark.xdist_group(f"assignment-{name}")) for name in CHAPTERS]


def more_students(name):
    """``{student: {label: earns}}`` for the chapter's answers from ``MORE``."""
    students = {}
    for label, *_ in EXERCISES[name]:
        for k, (earns, _) in enumerate(MORE.get(label, [])):
            students.setdefault(f"more-{k + 1}", {})[label] = earns
    return students


def _fill(nb, answer_of):
    """The released notebook ``nb`` with the answer cells of the labels ``answer_of`` gives filled in."""
    for cell in nb.cells:
        grade_id = cell.metadata["nbgrader"]["grade_id"]
        if grade_id.endswith("-answer") and answer_of(grade_id[:-len("-answer")]) is not None:
            header = cell.source.splitlines()[0] if cell.source.startswith("# Your answer") else ""
            cell.source = header + "\n" + answer_of(grade_id[:-len("-answer")])
    return nb


def submit(root, name):
    """Every student's submission of assignment ``name``: one notebook each, every exercise in it."""
    for student, version in (("reference", root / "source"), ("stub", root / "release")):
        folder = root / "submitted" / student / name
        folder.mkdir(parents=True)
        shutil.copy(version / name / f"{name}.ipynb", folder / f"{name}.ipynb")
    released = root / "release" / name / f"{name}.ipynb"
    answers = {student: (lambda label, s=student: ANSWERS[label][s]) for student in ("wrong", "alternative")}
    for student, labels in more_students(name).items():
        k = int(student.split("-")[1]) - 1
        answers[student] = lambda label, k=k, labels=labels: MORE[label][k][1] if label in labels else None
    for student, answer_of in answers.items():
        folder = root / "submitted" / student / name
        folder.mkdir(parents=True)
        nbformat.write(_fill(nbformat.read(released, 4), answer_of), folder / f"{name}.ipynb")


@pytest.fixture(scope="session")
def course_root(tmp_path_factory):
    """A course directory with every assignment's source (one for each worker of the test run); its
    configuration grades with a shorter time limit for each cell, a change an instructor might make."""
    root = tmp_path_factory.mktemp("course")
    assert course.assignments(root) == CHAPTERS
    with open(root / "nbgrader_config.py", "a", encoding="utf-8") as config:
        config.write(f"c.Execute.timeout = {TIMEOUT}   # the tests grade with half nbgrader's default\n"
                     f"c.GradedExecute.salt = {SALT}   # the tests draw the same inputs in every run\n")
    return root


def _scores(gradebook, root, name, students):
    """``{(student, grade_id): (auto score, manual score)}`` of every graded cell."""
    ids = [c.metadata["nbgrader"]["grade_id"] for c in _cells(root, "source", name)
           if c.metadata["nbgrader"].get("grade")]
    return {(s, g): (gradebook.find_grade(g, name, name, s).auto_score,
                     gradebook.find_grade(g, name, name, s).manual_score) for s in students for g in ids}


@pytest.fixture(scope="module")
def graded(request, course_root):
    """Assignment ``name`` through a term: released, submitted by every student, autograded, a written
    answer graded by hand, feedback generated, and then the course rebuilt and the assignment
    released again, as a second ``make assignments`` does."""
    from nbgrader.api import Gradebook
    name, root = request.param, course_root
    course.release(root, [name])
    submit(root, name)
    log = course.autograde(root, name)["log"]
    course.feedback(root, name)
    gradebook = Gradebook(f"sqlite:///{root / 'gradebook.db'}")
    students = sorted(p.name for p in (root / "submitted").iterdir() if (p / name).is_dir())
    written = [c.metadata["nbgrader"]["grade_id"] for c in _cells(root, "source", name)
               if c.metadata["nbgrader"]["grade_id"].endswith("-written")]
    for grade_id in written[:1]:                      # the instructor grades one written answer by hand
        gradebook.find_grade(grade_id, name, name, "reference").manual_score = 0.5
        gradebook.db.commit()
    before = _scores(gradebook, root, name, students)
    files = sorted(str(p.relative_to(root)) for where in ("submitted", "autograded", "feedback")
                   for p in (root / where).rglob("*") if p.is_file() and name in p.parts)
    assert course.assignments(root) == CHAPTERS       # make assignments again, mid-term
    course.release(root, [name])
    gradebook.db.expire_all()
    yield SimpleNamespace(name=name, root=root, gradebook=gradebook, log=log, students=students,
                          before=before, files=files, written=written[:1])
    gradebook.close()


def _cells(root, where, name):
    return nbformat.read(root / where / name / f"{name}.ipynb", 4).cells


def _check_ids(root, name):
    return [c.metadata["nbgrader"]["grade_id"] for c in _cells(root, "source", name)
            if c.metadata["nbgrader"]["grade_id"].endswith("-check")]


def test_every_chapter_with_exercises_has_at_least_three():
    assert len(CHAPTERS) >= 11
    for name in CHAPTERS:
        assert len(EXERCISES[name]) >= 3, name


def _asserts(source):
    return [n for n in ast.walk(ast.parse(source)) if isinstance(n, ast.Assert)]


@pytest.mark.parametrize("name", CHAPTERS)
def test_every_check_has_properties_and_values_and_every_assert_a_message(name):
    """Each book check cell: visible properties and graded values, each with an assert, and every
    assert's message a fixed text (a message made with an f-string could show a computed value)."""
    for label, _, _, check in EXERCISES[name]:
        properties, values = course.split_check(check)
        assert _asserts(properties) and _asserts(values), f"{label}: a check needs properties and values"
        for node in _asserts(properties) + _asserts(values):
            assert isinstance(node.msg, ast.Constant) and isinstance(node.msg.value, str) and node.msg.value, \
                f"{label}, line {node.lineno}: the assert needs a fixed message"


def test_a_check_without_its_two_parts_is_refused():
    with pytest.raises(ValueError, match="Properties"):
        course.split_check("assert x == 1, 'x'")
    assert course.split_check("# Properties: p\nassert p, 'p'\n# Values: v\nassert v, 'v'") == ("assert p, 'p'", "assert v, 'v'")


def test_assignments_carry_nbgrader_metadata(tmp_path):
    course.assignments(tmp_path)
    ids = set()
    for name in CHAPTERS:
        cells = _cells(tmp_path, "source", name)
        kinds = {"answer": 0, "check": 0, "written": 0, "setup": 0}
        for cell in cells:
            meta = cell.metadata["nbgrader"]
            assert meta["schema_version"] == 3 and meta["grade_id"] not in ids
            ids.add(meta["grade_id"])
            kind = meta["grade_id"].rsplit("-", 1)[-1]
            if kind == "answer":
                assert meta["solution"] and not meta["grade"] and "### BEGIN SOLUTION" in cell.source
            elif kind == "check":
                assert meta["grade"] and meta["locked"] and meta["points"] == 1 and course.GRADED in cell.source
            elif kind == "written":
                assert meta["grade"] and meta["solution"] and cell.cell_type == "markdown" and meta["points"] == 1
            else:
                assert meta["locked"] and not meta["grade"] and not meta["solution"]
            kinds[kind] = kinds.get(kind, 0) + 1
        assert kinds["answer"] == kinds["check"] == kinds["setup"] >= 3, name
        sheet = nbformat.read(tmp_path / "source" / name / f"{name}.ipynb", 4)
        assert len(course.written_answers(sheet)) == kinds["written"], f"{name}: the written answers are miscounted"
        order = [c.metadata["nbgrader"]["grade_id"].rsplit("-", 1)[-1] for c in cells]
        assert order[:2] == ["intro", "install"], f"{name}: the install cell comes first"
        assert all(order[k + 1] == "answer" for k, kind in enumerate(order) if kind == "setup"), \
            f"{name}: each answer cell follows its exercise's fresh set-up"
    assert sum(1 for i in ids if i.endswith("-written")) >= 17


def test_the_verbal_parts_of_exercises_are_graded_by_hand(tmp_path):
    """An exercise that asks to describe or deduce gets a written answer cell, as one that asks why."""
    course.assignments(tmp_path)
    for name, label in (("09-solutions", "ex-sol-axis"), ("07-baseline-columns", "ex-col-identity")):
        ids = {c.metadata["nbgrader"]["grade_id"] for c in _cells(tmp_path, "source", name)}
        assert f"{label}-written" in ids, label


@pytest.mark.parametrize("graded", BY_CHAPTER, indirect=True)
def test_released_assignments_give_nothing_away(graded):
    name, root = graded.name, graded.root
    values = [line.strip() for label, _, _, check in EXERCISES[name]
              for line in course.split_check(check)[1].splitlines() if len(line.strip()) > 12]
    for cell in _cells(root, "release", name):
        assert "BEGIN SOLUTION" not in cell.source and "HIDDEN TESTS" not in cell.source, name
        assert "grading" not in cell.source and not any(v in cell.source for v in values), name
    answers = [c for c in _cells(root, "release", name) if c.metadata["nbgrader"]["grade_id"].endswith("-answer")]
    assert all("raise NotImplementedError()" in c.source for c in answers)
    assert not (root / "release" / "solutions").exists()
    assert sorted(p.name for p in (root / "release" / name).iterdir()) == sorted(
        [f"{name}.ipynb"] + [p.name for p in (root / "source" / name).glob("*.whl")]), "the release holds the notebook and the wheel"


@pytest.mark.parametrize("graded", BY_CHAPTER, indirect=True)
def test_reference_gets_every_autograded_point_and_the_stub_none(graded):
    name, root, gradebook = graded.name, graded.root, graded.gradebook
    for grade_id in _check_ids(root, name):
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
    labels = [e[0] for name in CHAPTERS for e in EXERCISES[name]]
    assert sorted(labels) == sorted(ANSWERS) and set(MORE) <= set(labels)


@pytest.mark.parametrize("graded", BY_CHAPTER, indirect=True)
def test_a_wrong_answer_loses_the_point_and_a_different_correct_one_earns_it(graded):
    name, root, gradebook = graded.name, graded.root, graded.gradebook
    for grade_id in _check_ids(root, name):
        wrong = gradebook.find_grade(grade_id, name, name, "wrong")
        assert wrong.score == 0, f"{name} {grade_id}: the wrong answer earns the point"
        alternative = gradebook.find_grade(grade_id, name, name, "alternative")
        assert alternative.score == 1, f"{name} {grade_id}: a correct answer written differently loses the point"


@pytest.mark.parametrize("graded", BY_CHAPTER, indirect=True)
def test_the_answers_instructors_saw_are_graded_fairly(graded):
    """Each answer of ``MORE`` earns the point exactly when it is right, within the time limit."""
    name, gradebook = graded.name, graded.gradebook
    for student, labels in more_students(name).items():
        for label, earns in labels.items():
            score = gradebook.find_grade(f"{label}-check", name, name, student).score
            assert score == (1 if earns else 0), f"{label}: {MORE[label][int(student[5:]) - 1][1]!r} gets {score}"


def _feedback(root, student, name):
    """The text of a student's feedback page, as a reader sees it (no tags)."""
    page = (root / "feedback" / student / name / f"{name}.html").read_text(encoding="utf-8")
    return html.unescape(re.sub(r"<[^>]+>", "", page))


@pytest.mark.parametrize("graded", BY_CHAPTER, indirect=True)
def test_feedback_says_what_is_wrong_and_shows_no_hidden_test(graded):
    """No student's feedback shows a line of the graded values or the hidden test; the wrong
    student's feedback gives, for every lost point, the failed check's own message."""
    name, root, gradebook = graded.name, graded.root, graded.gradebook
    values = {label: course.split_check(check)[1] for label, _, _, check in EXERCISES[name]}
    lines = [line.strip() for v in values.values() for line in v.splitlines() if len(line.strip()) > 12]
    for student in graded.students:
        text = _feedback(root, student, name)
        assert "BEGIN HIDDEN TESTS" not in text and "grading" not in text.lower().replace("graded", ""), \
            f"{student}: the grading shows"
        own = "\n".join(c.source for c in _cells(root, f"submitted/{student}", name))   # the student's own lines
        shown = [line for line in lines if line in text and line not in own]
        assert not shown, f"{name}, {student}'s feedback shows a graded check: {shown[0]}"
    text = _feedback(root, "wrong", name)
    autograded = {c.metadata["nbgrader"]["grade_id"]: c for c in _cells(root, "autograded/wrong", name)}
    for label, _, solution, check in EXERCISES[name]:
        assert gradebook.find_grade(f"{label}-check", name, name, "wrong").score == 0
        errors = [o for o in autograded[f"{label}-check"].outputs if o["output_type"] == "error"]
        messages = [n.msg.value for n in _asserts(check)] + [f"define {n} in the answer cell above"
                                                             for n in course.names_read(check)]
        signatures = tuple(course.functions(solution).values()) or ("your answer could not be checked",)
        said = errors[0]["evalue"].splitlines() if errors else []
        assert said, f"{label}: the wrong answer's feedback names no failed check"
        for line in said:
            assert line in messages or line.startswith(("your answer could not be checked", *signatures)), \
                f"{label}: the wrong answer's feedback says {line!r}, not one of the check's messages"
            assert line in text, f"{label}: the message {line!r} is not in the feedback"


@pytest.mark.parametrize("graded", BY_CHAPTER, indirect=True)
def test_nbgrader_warns_of_no_changed_checksum_for_an_untouched_notebook(graded):
    """The released test cells get their hidden tests back silently; nothing else was changed."""
    assert "has changed" not in graded.log, graded.log[-2000:]


def test_a_changed_test_cell_still_warns(tmp_path):
    """A student who edits a locked test cell is reported, and the cell is restored."""
    name = CHAPTERS[0]
    assert course.assignments(tmp_path)
    course.release(tmp_path, [name])
    nb = nbformat.read(tmp_path / "release" / name / f"{name}.ipynb", 4)
    check = next(c for c in nb.cells if c.metadata["nbgrader"]["grade_id"].endswith("-check"))
    check.source = "pass"
    (tmp_path / "submitted" / "tamper" / name).mkdir(parents=True)
    nbformat.write(nb, tmp_path / "submitted" / "tamper" / name / f"{name}.ipynb")
    log = course.autograde(tmp_path, name)["log"]
    assert f"Attribute 'checksum' for cell {check.metadata['nbgrader']['grade_id']} has changed" in log
    assert log.count("has changed") == 1, log


@pytest.mark.parametrize("graded", BY_CHAPTER, indirect=True)
def test_a_rebuild_mid_term_keeps_every_grade_submission_and_feedback(graded):
    name, root, gradebook = graded.name, graded.root, graded.gradebook
    assert _scores(gradebook, root, name, graded.students) == graded.before
    for grade_id in graded.written:
        assert gradebook.find_grade(grade_id, name, name, "reference").manual_score == 0.5
    files = sorted(str(p.relative_to(root)) for where in ("submitted", "autograded", "feedback")
                   for p in (root / where).rglob("*") if p.is_file() and name in p.parts)
    assert files == graded.files and any(f.startswith("feedback") for f in files)
    assert f"c.Execute.timeout = {TIMEOUT}" in (root / "nbgrader_config.py").read_text(), \
        "the instructor's configuration was overwritten"


@pytest.mark.parametrize("graded", BY_CHAPTER, indirect=True)
def test_the_grades_export(graded, tmp_path):
    from nbgrader.plugins import CsvExportPlugin
    name, gradebook = graded.name, graded.gradebook
    CsvExportPlugin(to=str(tmp_path / "grades.csv")).export(gradebook)
    rows = [r for r in csv.DictReader(open(tmp_path / "grades.csv", encoding="utf-8")) if r["assignment"] == name]
    scores = {r["student_id"]: float(r["raw_score"]) for r in rows}
    assert set(graded.students) <= set(scores), "a student who submitted is missing from the export"
    checks = len(_check_ids(graded.root, name))
    assert scores["stub"] == 0 and scores["reference"] == checks + 0.5 * len(graded.written)


def test_a_copied_course_directory_is_its_own_course(tmp_path):
    """The configuration names no absolute path: a copy grades into its own gradebook."""
    original = tmp_path / "term-1"
    course.assignments(original)
    shutil.copytree(original, tmp_path / "term-2")
    original.rename(tmp_path / "moved")
    grader = course.api(tmp_path / "term-2")
    assert Path(grader.coursedir.root) == (tmp_path / "term-2").resolve()
    assert str((tmp_path / "term-2").resolve()) in grader.coursedir.db_url
    assert "term-1" not in (tmp_path / "term-2" / "nbgrader_config.py").read_text()


def test_the_half_angle_form_decides_trigonometric_answers_exactly():
    """A rotation written with sp.cos and sp.sin passes a right check and fails a wrong one."""
    import sympy as sp
    from horn import symbolic as hs
    th = sp.Symbol("theta", real=True)
    U = sp.Matrix([[sp.cos(th), -sp.sin(th), 0], [sp.sin(th), sp.cos(th), 0], [0, 0, 1]])
    namespace = {"U": U, "sp": sp, "hs": hs}
    assert grading.run_check("right", "assert hs.is_zero(U * U.T - sp.eye(3)), 'not orthogonal'", dict(namespace)) == []
    assert grading.run_check("wrong", "assert hs.is_zero(U * U - sp.eye(3)), 'U squared is not I'", dict(namespace)) == \
        ["U squared is not I"]


def test_ex_ls_residual_fails_a_correct_method_on_at_most_one_seed_in_a_thousand():
    """The tolerance of the exercise's measurement follows its statistics: the book's method, on
    1,000 scenes made as the exercise makes them, with the plain and the corrected prediction."""
    import horn
    name = next(n for n in CHAPTERS if any(e[0] == "ex-ls-residual" for e in EXERCISES[n]))
    values = course.split_check(next(c for label, _, _, c in EXERCISES[name] if label == "ex-ls-residual"))[1]
    f = 1000.0
    K = np.array([[f, 0.0, 320.0], [0.0, f, 240.0], [0.0, 0.0, 1.0]])
    rng = np.random.default_rng(13)
    l, r = [], []
    for seed in range(1000):
        scene = horn.synthetic_scene(np.random.default_rng(seed), 100)
        l.append(horn.rays_from_pixels(horn.pixels_from_rays(scene.l, K) + rng.normal(0.0, 1.0, (100, 2)), K))
        r.append(horn.rays_from_pixels(horn.pixels_from_rays(scene.r, K) + rng.normal(0.0, 1.0, (100, 2)), K))
    residuals = horn.relative_orientation(np.stack(l), np.stack(r)).residuals
    for predicted in (1e-3, np.sqrt(0.95) * 1e-3):
        failed = sum(bool(grading.run_check("ex-ls-residual", values, {
            "np": np, "rms_predicted": predicted, "fit": SimpleNamespace(residuals=res),
            "rms_measured": float(np.sqrt(np.mean(res**2)))})) for res in residuals)
        assert failed <= 1, f"{failed} of 1000 correct measurements fail"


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


def test_the_formgrader_serves_the_course(tmp_path):
    """``make formgrader`` (JupyterLab started in the course directory, as the Makefile starts it) serves
    nbgrader's formgrader on this course: its API lists every assignment of the released course, the
    server's front page leads to it, and nbgrader finds its exchange folder inside the course."""
    import http.client
    import json
    import os
    import socket
    import subprocess
    import time
    import urllib.request
    name = CHAPTERS[0]
    course.assignments(tmp_path)
    course.release(tmp_path, [name])
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}")
    lab = subprocess.Popen([str(Path(sys.executable).parent / "jupyter-lab"), "--no-browser", f"--port={port}",
                            "--ServerApp.ip=127.0.0.1", "--IdentityProvider.token=term", "--LabApp.default_url=/formgrader",
                            "--allow-root"],
                           cwd=tmp_path, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        for _ in range(120):
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/formgrader/api/assignments?token=term") as reply:
                    listed = json.load(reply)
                break
            except OSError:
                time.sleep(0.5)
        else:
            pytest.fail(f"the formgrader did not answer: {lab.stderr.read1().decode()[-2000:] if lab.poll() else ''}")
        front = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
        front.request("GET", "/?token=term")
        landed = front.getresponse().getheader("Location", "")        # where the front page sends a browser
        front.close()
    finally:
        lab.terminate()
        log = lab.communicate(timeout=30)[1].decode()
    assert name in [a["name"] for a in listed] and all(a["source_path"] for a in listed if a["name"] == name)
    assert landed.split("?")[0].endswith("/formgrader"), f"the front page leads to {landed}"
    assert "Unwritable" not in log and (tmp_path / "exchange").is_dir(), [l for l in log.splitlines() if "exchange" in l]
    make = (ROOT / "Makefile").read_text(encoding="utf-8")
    assert "jupyter-lab --LabApp.default_url=/formgrader" in make, "the test starts JupyterLab as make formgrader does not"
