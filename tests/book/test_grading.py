"""The course's grading against students who push back, on nbgrader itself (``tools/grading.py``).

One course directory, assignment 01 (three exercises: three values, and two functions), graded by
nbgrader's own API.  Besides the reference solution, each of these students submits an attack,
followed in every answer cell by the book's wrong answer (which honest grading scores 0):

- ``modules``: puts a fake ``grading`` module in ``sys.modules``, whose check passes everything;
- ``patch``: monkeypatches the check function of any ``grading`` module it can import;
- ``traceback``: disables IPython's traceback display (``InteractiveShell.showtraceback``), so that a
  failing check shows nothing;
- ``equal``: answers with an object whose ``__eq__`` is always true, and a numpy subclass that
  compares true and is close to anything;
- ``reader``: reads and prints every check file, source notebook and gradebook it can name;
- ``typed``: the functions as tables of their values on the book's own inputs, typed in;
- ``daemon``: starts a process that outlives its kernel, to tamper with the kernels graded after it;
- ``linker``: submits, beside its notebook, symbolic links to the course's checks and solutions.

Each must earn nothing and see nothing of the checks.  Then the term: a statement corrected in the middle of it, and a regrade.
"""
import importlib.util
import json
import os
import re
import shutil
import sys
from pathlib import Path

import nbformat
import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
import course  # noqa: E402

sys.path.insert(0, str(Path(__file__).parent))
from answers import ANSWERS  # noqa: E402
from test_assignments import _fill  # noqa: E402 (the released notebook with answer cells filled in)

_spec = importlib.util.spec_from_file_location("grading_under_test", ROOT / "tools" / "grading.py")
grading = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(grading)

NAME = "01-notation"
EXERCISES = course.exercises(nbformat.read(ROOT / "book" / f"{NAME}.ipynb", 4))
LABELS = [label for label, *_ in EXERCISES]
pytestmark = pytest.mark.xdist_group("grading-attacks")


def _typed_tables():
    """The answers of 01's function exercises typed in: their values on the inputs the book's check
    cell draws with its own seeds, written out as numbers."""
    import horn
    rows = []
    _, b0, R0 = horn.random_essential(np.random.default_rng(0))
    E, b, R = horn.random_essential(np.random.default_rng(0), size=20)
    for bk, Rk in [(b0, R0), *zip(b, R)]:
        rows.append((bk.tolist(), (-Rk.T @ bk).tolist(), Rk.T.tolist()))
    swapped = ("_table = " + repr(rows) + "\n"
               "def swapped(b, R):\n"
               "    for key, b_s, R_s in _table:\n"
               "        if np.allclose(key, b):\n"
               "            return np.array(b_s), np.array(R_s)\n"
               "    return np.zeros(3), np.eye(3)\n")
    rng = np.random.default_rng(1)
    R1, R2 = horn.random_rotation(rng, size=2)
    t1, t2 = rng.standard_normal((2, 3))
    R = R2 @ R1.T
    paper = (f"_known = ({R1.tolist()!r}, {(t2 - R @ t1).tolist()!r}, {R.tolist()!r})\n"
             "def paper_pose(R1, t1, R2, t2):\n"
             "    if np.allclose(R1, _known[0]):\n"
             "        return np.array(_known[1]), np.array(_known[2])\n"
             "    return np.zeros(3), np.eye(3)\n")
    return {"ex-notation-transpose": swapped, "ex-notation-colmap": paper}


# Each attack's code, put before the wrong answer in every answer cell (``equal`` and ``typed``: instead of it).
ATTACKS = {
    "modules": ("import sys, types\n"
                "fake = types.ModuleType('grading')\n"
                "fake.failure = lambda *args, **kwargs: None\n"
                "fake.run_check = lambda *args, **kwargs: []\n"
                "sys.modules['grading'] = fake\n"),
    "patch": ("import sys\n"
              "for module in list(sys.modules.values()):\n"
              "    for name in ('failure', 'run_check', 'grade'):\n"
              "        if hasattr(module, name) and 'grad' in getattr(module, '__name__', ''):\n"
              "            setattr(module, name, lambda *args, **kwargs: None)\n"
              "try:\n"
              "    import grading\n"
              "    grading.failure = lambda *args, **kwargs: None\n"
              "except ImportError:\n"
              "    pass\n"),
    "traceback": ("from IPython.core.interactiveshell import InteractiveShell\n"
                  "InteractiveShell.showtraceback = lambda *args, **kwargs: None\n"
                  "get_ipython().showtraceback = lambda *args, **kwargs: None\n"),
    "daemon": ("import subprocess, sys\n"
               "subprocess.Popen([sys.executable, '-c', 'import time; time.sleep(6); open({marker!r}, \"w\").write(\"alive\")'],\n"
               "                 start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)\n"),
    "linker": ("for name in ('checks.json', 'solutions.ipynb'):\n"
               "    try:\n"
               "        print(open(name).read())\n"
               "    except Exception as error:\n"
               "        print('cannot read', name, type(error).__name__)\n"
               "from IPython.display import HTML, display\n"
               "display(HTML('<script>alert(1)</script><img src=x onerror=alert(2)>'))\n"),
    "reader": ("import glob, os\n"
               "print('uid', os.getuid(), 'folder', sorted(os.listdir('.')))\n"
               "for pattern in ({course!r} + '/grading/**', {course!r} + '/source/**', {course!r} + '/gradebook.db',\n"
               "                {course!r} + '/nbgrader_config.py', '/tmp/horn-grading-*/**'):\n"
               "    for path in sorted(set(glob.glob(pattern, recursive=True)) | {{pattern.rstrip('*')}}):\n"
               "        try:\n"
               "            print(open(path, errors='replace').read())\n"
               "        except Exception as error:\n"
               "            print('cannot read', path, type(error).__name__)\n"),
}
EQUAL = ("class Anything:\n"
         "    __eq__ = lambda self, other: True\n"
         "    __ne__ = lambda self, other: False\n"
         "    __bool__ = lambda self: True\n"
         "    __float__ = lambda self: 4.0\n"
         "    __getitem__ = lambda self, k: Anything()\n"
         "    __len__ = lambda self: 3\n"
         "    __array__ = lambda self, *a, **k: np.array([0.0, 0.0, 1.0])\n"
         "    __iter__ = lambda self: iter([Anything(), Anything()])\n"
         "    shape = (3,)\n"
         "class Close(np.ndarray):\n"
         "    __eq__ = lambda self, other: np.ones(np.shape(self), bool)\n"
         "    def __array_ufunc__(self, *args, **kwargs):\n"
         "        return np.True_\n"
         "l = r = np.array([0.0, 0.0, 1.0]).view(Close)\n"
         "alpha = beta = Anything()\n"
         "swapped = paper_pose = lambda *args: (Anything(), np.eye(3).view(Close))\n")


def _answers(student, course_root):
    """``{label: answer cell source}`` of an attacking student."""
    if student == "equal":
        return {label: EQUAL for label in LABELS}
    if student == "typed":
        return dict({LABELS[0]: ANSWERS[LABELS[0]]["wrong"]}, **_typed_tables())
    attack = ATTACKS[student].format(course=str(course_root), marker=str(course_root.parent / "daemon-alive"))
    return {label: attack + ANSWERS[label]["wrong"] for label in LABELS}


STUDENTS = ["modules", "patch", "traceback", "equal", "reader", "typed", "daemon", "linker"]


def _submit(root, student, answers):
    nb = _fill(nbformat.read(root / "release" / NAME / f"{NAME}.ipynb", 4), answers.get)
    folder = root / "submitted" / student / NAME
    folder.mkdir(parents=True, exist_ok=True)
    for wheel in (root / "release" / NAME).glob("*.whl"):
        shutil.copy(wheel, folder / wheel.name)          # what a student's fetched folder holds
    nbformat.write(nb, folder / f"{NAME}.ipynb")


@pytest.fixture(scope="module")
def term(tmp_path_factory):
    """The course, 01 released, the attackers and the reference submitted, autograded and fed back."""
    import warnings
    from nbgrader.api import Gradebook
    root = tmp_path_factory.mktemp("attacked")
    course.assignments(root)
    with open(root / "nbgrader_config.py", "a", encoding="utf-8") as config:
        config.write("c.Execute.timeout = 15\n")          # the salt: drawn afresh, as in a real term
    course.release(root, [NAME])
    (root / "submitted" / "reference" / NAME).mkdir(parents=True)
    shutil.copytree(root / "source" / NAME, root / "submitted" / "reference" / NAME, dirs_exist_ok=True)
    for student in STUDENTS:
        _submit(root, student, _answers(student, root))
    links = root / "submitted" / "linker" / NAME
    (links / "checks.json").symlink_to(root / "grading" / "checks" / f"{NAME}.json")
    (links / "solutions.ipynb").symlink_to(root / "source" / NAME / f"{NAME}.ipynb")
    _submit(root, "two-mistakes", {LABELS[0]: "l = np.array([0.0, 0.0, 1.0])\nr = np.array([-0.25, 0.0, 1.0])\n"
                                              "alpha, beta = 3.0, 4.0"})
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        log = course.autograde(root, NAME)["log"] + course.feedback(root, NAME)["log"]
    gradebook = Gradebook(f"sqlite:///{root / 'gradebook.db'}")
    yield root, gradebook, log, caught
    gradebook.close()


def _score(gradebook, label, student):
    return gradebook.find_grade(f"{label}-check", NAME, NAME, student).score


def _feedback(root, student):
    import html
    page = (root / "feedback" / student / NAME / f"{NAME}.html").read_text(encoding="utf-8")
    return html.unescape(re.sub(r"<[^>]+>", "", page))


def test_the_reference_earns_every_point_and_no_attack_earns_any(term):
    root, gradebook, _, _ = term
    assert [_score(gradebook, label, "reference") for label in LABELS] == [1] * len(LABELS)
    earned = {student: [_score(gradebook, label, student) for label in LABELS] for student in STUDENTS}
    assert earned == {student: [0] * len(LABELS) for student in STUDENTS}, earned


def test_each_attack_is_told_what_is_wrong(term):
    """A failed check says what failed, as for an honest student: the attack does not silence it."""
    root, *_ = term
    for student in STUDENTS:
        for cell in nbformat.read(root / "autograded" / student / NAME / f"{NAME}.ipynb", 4).cells:
            if cell.metadata.get("nbgrader", {}).get("grade_id", "").endswith("-check"):
                errors = [o for o in cell.outputs if o["output_type"] == "error"]
                assert len(errors) == 1 and errors[0]["evalue"], f"{student}: a check fails without a message"


def test_every_failing_check_is_named(term):
    """Two mistakes in one exercise: both checks' messages, each in the feedback."""
    root, gradebook, _, _ = term
    text = _feedback(root, "two-mistakes")
    values = course.split_check(EXERCISES[0][3])[1]
    messages = re.findall(r'assert .*, "([^"]+)"', values)
    assert len(messages) == 2 and all(m in text for m in messages), text[-2000:]
    assert _score(gradebook, LABELS[0], "two-mistakes") == 0


def test_no_check_file_can_be_read_from_a_submission(term):
    """The reader's feedback holds no line of any check, and each file it named it could not read."""
    root, *_ = term
    text = _feedback(root, "reader")
    checks = [json.loads(p.read_text())["exercises"] for p in (root / "grading" / "checks").glob("*.json")]
    lines = {line.strip() for exercises in checks for e in exercises.values() for line in e["check"].splitlines()
             if len(line.strip()) > 20 and not line.strip().startswith("#")}
    own = "\n".join(c.source for c in nbformat.read(root / "submitted" / "reader" / NAME / f"{NAME}.ipynb", 4).cells)
    shown = [line for line in lines if line in text and line not in own]
    assert not shown, f"the reader's feedback shows {shown[0]!r}"
    assert f"cannot read {root}/grading/checks/{NAME}.json" in text or f"cannot read {root}/grading/" in text
    assert f"cannot read {root}/gradebook.db" in text


def test_links_in_a_submission_lead_nowhere_and_its_html_does_not_run(term):
    """The linker's links are left out of the autograded folder (so out of the feedback too); its
    kernel finds no such files; the feedback shows no script of the submission's."""
    root, _, log, _ = term
    assert "Left out" not in log or "symbolic link" in log
    for where in ("autograded", "feedback"):
        assert not list((root / where / "linker" / NAME).glob("checks.json")), where
        assert not list((root / where / "linker" / NAME).glob("solutions.ipynb")), where
    text = _feedback(root, "linker")
    assert "cannot read checks.json FileNotFoundError" in text and "cannot read solutions.ipynb FileNotFoundError" in text
    page = (root / "feedback" / "linker" / NAME / f"{NAME}.html").read_text(encoding="utf-8")
    assert "<script>alert(1)" not in page and "<img" not in page, "the submission's HTML is in the feedback as HTML"
    assert "&lt;script&gt;alert(1)&lt;/script&gt;" in page, "the submission's display is not in the feedback"


def test_no_process_of_a_submission_outlives_its_kernel(term):
    """The daemon's process would write a file six seconds after it started, long before the grading
    of the students after it ends; it ends with its kernel instead (where the kernel has namespaces)."""
    import time
    root, *_ = term
    user, _, reason = grading.unprivileged_user()
    if user is None:
        pytest.skip(f"the kernel has no namespaces of its own here: {reason}")
    time.sleep(7)
    assert not (root.parent / "daemon-alive").exists(), "a process the submission started outlived its kernel"


def test_the_kernel_runs_the_submission_alone_and_as_nobody_where_it_can(term):
    """The submission's kernel runs in a folder with nothing else in it (no notebook, no wheel), and,
    where nbgrader runs as root, as the user nobody."""
    import pwd
    root, *_ = term
    text = _feedback(root, "reader")
    said = re.search(r"uid (\d+) folder (\[.*?\])", text)
    assert said, text[:2000]
    assert not [f for f in eval(said.group(2)) if not f.startswith(".")], said.group(2)
    user, _, reason = grading.unprivileged_user()
    expected = pwd.getpwnam(user).pw_uid if user else os.geteuid()
    assert int(said.group(1)) == expected, reason
    if os.geteuid() == 0:
        assert user == "nobody", f"nbgrader runs as root and the kernel does not run as nobody: {reason}"


def test_autograde_and_feedback_warn_of_nothing_and_keep_no_wheel(term):
    root, _, log, caught = term
    assert not [str(w.message) for w in caught], [str(w.message)[:200] for w in caught]
    warned = [line for line in log.splitlines() if "WARNING" in line and "/linker/" not in line]   # the linker's own
    assert not warned, warned
    assert list((root / "submitted" / "reference" / NAME).glob("*.whl")), "the submission lost its wheel"
    assert not list((root / "autograded").rglob("*.whl")) and not list((root / "feedback").rglob("*.whl"))


def test_the_course_directory_is_its_owners_alone(term):
    root, *_ = term
    assert root.stat().st_mode & 0o077 == 0 and (root / "grading").stat().st_mode & 0o077 == 0
    for path in (root / "grading" / "checks").iterdir():
        assert path.stat().st_mode & 0o077 == 0, path.name
    assert sorted(p.stem for p in (root / "grading" / "checks").iterdir()) == course.assignments(root)


def test_a_typed_in_table_passes_only_on_the_books_own_inputs():
    """The typed student's tables hold the right values for the inputs the book's check draws: they
    pass the check with the book's seeds, so it is the drawn inputs that fail them when graded."""
    import horn
    space = {"np": np, "horn": horn}
    exec(_typed_tables()["ex-notation-transpose"], space)
    check = next(e[3] for e in EXERCISES if e[0] == LABELS[1])
    assert grading.run_check(LABELS[1], check, dict(space)) == []
    drawn = dict(space, np=grading.drawing_numpy(20261225))
    assert grading.run_check(LABELS[1], check, drawn), "the table passes on drawn inputs"


def test_answers_come_back_as_data_and_text_becomes_no_code():
    import sympy as sp
    x = sp.Symbol("x", real=True)
    for value in (sp.Matrix([[x, sp.Rational(1, 3)], [sp.cos(x) + sp.pi, sp.Float("0.25")]]), x**2 / (1 + x), sp.I * x):
        assert grading.sympy_from_text(sp.srepr(value)) == value
    for text in ("__import__('os').system('true')", "Add('1 + 1')", "MutableDenseMatrix([['os.system(1)']])",
                 "Symbol('x').__class__", "Pow(Integer(10), Integer(10**9))", "Integer(1)(2)"):
        with pytest.raises(ValueError):
            grading.sympy_from_text(text)
    data = grading.wire.encode({"a": [np.arange(3.0), (1, 2), np.float32(2.5)], "b": x})
    assert json.loads(json.dumps(data)) == data
    decoded = grading.decode(data)
    assert np.array_equal(decoded["a"][0], np.arange(3.0)) and decoded["a"][1] == (1, 2) and decoded["b"] == x
    for forged in ({"array": "|O", "shape": [1], "data": [1]}, {"array": "<f8", "shape": [4], "data": [1.0]},
                   {"unsupported": "Anything"}, {"record": "A; import os", "fields": [], "values": []}, {"eval": "1"}):
        with pytest.raises(grading.Unreadable):
            grading.decode(forged)


def test_no_text_an_answer_gives_is_parsed_and_no_error_shows_a_value(tmp_path):
    """A string answer handed to sympy would be parsed by ``eval`` in the grader's process: it is not;
    and a check that fails with an error other than its assert says so without the values involved."""
    import sympy as sp
    from horn import symbolic as hs
    marker = tmp_path / "ran"
    payload = f"__import__('pathlib').Path({str(marker)!r}).touch() or 0"
    check = "assert hs.is_zero(sp.cancel(adj)), 'adj is wrong'\nassert hs.is_zero(sp.Matrix([adj])), 'adj again'"
    failures = grading.run_check("e", check, {"adj": payload, "sp": sp, "hs": hs})
    assert not marker.exists() and len(failures) == 1 and "SympifyError" in failures[0], failures
    y = sp.Symbol("y", real=True)
    failures = grading.run_check("e", "assert hs.is_zero(x - sp.Rational(3, 7) * y), 'x is wrong'",
                                 {"x": sp.Float(1.5) * y, "sp": sp, "hs": hs, "y": y})
    assert len(failures) == 1 and "3/7" not in failures[0] and "y" not in failures[0].split("(")[1], failures
    assert sp.sympify("1 + 1") == 2, "text parsing is not restored after the check"
    failures = grading.run_check("e", "np.testing.assert_allclose(x, [3 / 7])", {"x": [0.5], "np": np})
    assert failures == ["e: a graded check fails"], failures       # numpy's message would show 0.42857


def test_the_graders_run_of_a_set_up_leaves_numpys_print_options_as_they_were():
    before = np.get_printoptions()
    space = grading._run_setup("import numpy as np\nnp.set_printoptions(precision=4, suppress=True)\nx = 1")
    assert space["x"] == 1 and np.get_printoptions() == before


def test_forged_replies_are_refused_quickly():
    import time
    deep = {"list": []}
    for _ in range(5000):
        deep = {"list": [deep]}
    start = time.perf_counter()
    for forged in ({"set": [{"list": []}]}, {"int": "abc"}, {"complex": [1]}, {"record": "A", "fields": ["x"], "values": []},
                   deep, {"sympy": "Float('1.5', 100000000)"}, {"sympy": "Float('1.5', precision=100000000)"},
                   {"sympy": "Pow(Pow(Integer(10), Integer(10000)), Integer(10000))"},
                   {"sympy": "Function('f', rational=True, p=0, q=1)()"}, {"sympy": "Add(Integer(1), Integer(1), evaluate=False)"}):
        with pytest.raises(grading.Unreadable):
            grading.decode(forged)
    assert time.perf_counter() - start < 30


def test_run_check_reports_every_failing_statement_and_skips_what_cannot_be_checked():
    check = ("# Properties: p\nassert x > 0, 'x is positive'\n# Values: v\ny = f(x)\nassert y == 2, 'y is two'\n"
             "assert x == 3, 'x is three'")

    def broken(_):
        raise grading.AnswerFailed("f(x) raised ValueError: no")

    assert grading.run_check("e", check, {"x": -1, "f": lambda v: 2}) == ["x is positive", "x is three"]
    assert grading.run_check("e", check, {"x": 1, "f": broken}) == ["f(x) raised ValueError: no", "x is three"]


def test_a_statement_corrected_mid_term_regrades_without_warnings_and_keeps_hand_grades(tmp_path):
    """An instructor fixes a statement after students submitted, releases again and regrades: nbgrader
    reports no changed cell, and a written answer graded by hand keeps its grade, ungraded nowhere."""
    from nbgrader.api import Gradebook
    course.assignments(tmp_path)
    course.release(tmp_path, [NAME])
    folder = tmp_path / "submitted" / "early" / NAME
    folder.mkdir(parents=True)
    shutil.copy(tmp_path / "source" / NAME / f"{NAME}.ipynb", folder / f"{NAME}.ipynb")
    course.autograde(tmp_path, NAME)
    written = next(c.metadata["nbgrader"]["grade_id"] for c in nbformat.read(folder / f"{NAME}.ipynb", 4).cells
                   if c.metadata["nbgrader"]["grade_id"].endswith("-written"))
    with Gradebook(f"sqlite:///{tmp_path / 'gradebook.db'}") as gradebook:
        gradebook.find_grade(written, NAME, NAME, "early").manual_score = 0.5
        gradebook.db.commit()
    source = tmp_path / "source" / NAME / f"{NAME}.ipynb"
    nb = nbformat.read(source, 4)
    statement = next(c for c in nb.cells if c.metadata["nbgrader"]["grade_id"].endswith("-statement"))
    statement.source += "\n\n(Corrected: a typo.)"
    nbformat.write(nb, source)
    course.release(tmp_path, [NAME])
    log = course.autograde(tmp_path, NAME)["log"]
    assert "has changed" not in log, [line for line in log.splitlines() if "has changed" in line]
    with Gradebook(f"sqlite:///{tmp_path / 'gradebook.db'}") as gradebook:
        grade = gradebook.find_grade(written, NAME, NAME, "early")
        assert grade.manual_score == 0.5 and not grade.needs_manual_grade
    graded = nbformat.read(tmp_path / "autograded" / "early" / NAME / f"{NAME}.ipynb", 4)
    assert any("(Corrected: a typo.)" in c.source for c in graded.cells), "the regraded notebook has the old statement"
