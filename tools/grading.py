"""The course's grader, which runs in nbgrader's own process: copied into the course directory as
``grading/__init__.py``, beside ``wire.py`` (``tools/grading_wire.py``), ``kernel.py``
(``tools/grading_kernel.py``), ``cells.py`` (``tools/grading_cells.py``) and ``checks/``, one file
for each assignment.

A student's code runs in the kernel that executes the submission; the checks never do.

- **Where the checks are.**  ``checks/<assignment>.json`` holds, for each exercise, the whole of the
  book's check cell (the properties the released test cell shows, and the values it does not), the
  names the answer must define and the chapter's set-up.  The course directory, ``grading/`` and
  the check files are readable by the instructor's account alone.
- **Where the submission runs.**  :class:`GradedExecute`, nbgrader's ``Execute`` with one change,
  starts the kernel through ``grading/kernel.py``: in a fresh directory that holds only the
  submission's own files, and, when nbgrader runs as root, as the unprivileged user ``nobody``,
  who cannot read the course directory at all.
- **What crosses.**  At each test cell the grader does not run the cell in the kernel.  It asks the
  kernel for the names the exercise grades, which come back as data (``wire.py``): numbers, arrays,
  sympy's ``srepr`` text, read by :func:`sympy_from_text`, which builds only sympy's own classes.
  An answer that is a function comes back as its name; the grader calls it through the kernel on
  inputs it draws itself, and reads its result as data again.  No object of the student's ever
  reaches this process, so nothing the student wrote runs here.
- **The verdict.**  The check runs here, statement by statement, on the grader's own run of the
  chapter's set-up and the student's answers.  Every failing assert is reported, with its message
  and nothing else; the test cell's outputs are replaced by the grader's verdict, from which
  nbgrader takes the grade (an error output: no point).
- **Drawn inputs.**  In a check, ``np.random.default_rng(seed)`` gives a generator seeded with the
  seed *and* with this grading run's own entropy (:attr:`GradedExecute.salt`): a function answer
  is called on inputs that nobody saw before grading, so a typed-in table of values cannot pass.

Symbolic answers are accepted in any exact form.  ``hs.is_zero`` decides rational functions only; an
answer that writes a rotation with ``sp.cos`` and ``sp.sin`` is first made rational by the half-angle
substitution cos a = (1 - t^2)/(1 + t^2), sin a = 2t/(1 + t^2), t = tan(a/2), after ``expand_trig``.
That is exact: an expression that vanishes for every real t vanishes for every angle (the one angle
t misses, a = pi, follows by continuity), so no wrong answer can pass by it.
"""
import ast
import contextlib
import functools
import io
import json
import os
import secrets
import shutil
import stat
import sys
import tempfile
import types
from pathlib import Path

from jupyter_client.kernelspec import KernelSpec, KernelSpecManager
import nbformat
from jupyter_core.utils import run_sync
from nbgrader.preprocessors import Execute
from traitlets import Integer



def _beside(name, *files):
    """The module in the first of ``files`` beside this file (in the course: ``grading/wire.py``; in
    the repository: ``tools/grading_wire.py``)."""
    import importlib.util
    here = Path(__file__).resolve().parent
    path = next(here / f for f in files if (here / f).exists())
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


wire = _beside("grading_wire", "wire.py", "grading_wire.py")

#: The most characters one reply from the kernel may have.
LARGEST_REPLY = 50_000_000
#: The reading of answers, one implementation for both sides (``grading/wire.py``).
Unreadable, sympy_from_text = wire.Unreadable, wire.sympy_from_text


def decode(data, call=None):
    """The value that the kernel's reply ``data`` describes, built here from data alone (``wire.decode``);
    a function answer becomes an :class:`Answer`, which ``call(name, args)`` calls through the kernel."""
    return wire.decode(data, None if call is None else lambda name: Answer(name, call))


class Answer:
    """A function answer, called through the kernel that runs the submission: the arguments go in as
    data, and what it returns comes back as data (:func:`decode`)."""

    def __init__(self, name, call):
        self.name, self._call = name, call

    def __call__(self, *args):
        return self._call(self.name, args)

    def __repr__(self):
        return f"<your function {self.name}>"


class AnswerFailed(Exception):
    """A function answer raised, timed out, or returned what the grader cannot read."""


# ----------------------------------------------------------------------------- running a check
def _half_angle(value, symbols):
    """``value`` with every sine and cosine replaced by its rational half-angle form (exact)."""
    import sympy as sp
    if not isinstance(value, (sp.Basic, sp.MatrixBase)) or not value.has(sp.sin, sp.cos):
        return value
    value = sp.expand_trig(value)
    subs = {}
    for f in value.atoms(sp.sin, sp.cos):
        t = symbols.setdefault(f.args[0], sp.Symbol(f"t_{len(symbols)}", real=True))
        subs[f] = 2 * t / (1 + t**2) if f.func is sp.sin else (1 - t**2) / (1 + t**2)
    return value.subs(subs)


def drawing_numpy(salt):
    """numpy, but ``numpy.random.default_rng(seed)`` seeded with the seed and ``salt`` together: what a
    check sees as ``np`` when it grades, so that the inputs it draws are new to every grading run."""
    import numpy as np

    def default_rng(seed=None):
        if seed is None or salt is None:
            return np.random.default_rng(seed)
        return np.random.default_rng(np.random.SeedSequence([*np.atleast_1d(seed).astype(np.int64).tolist(), salt]))

    module = types.ModuleType("numpy")
    module.__dict__.update(vars(np))
    module.random = types.ModuleType("numpy.random")
    module.random.__dict__.update(vars(np.random))
    module.random.default_rng = default_rng
    return module


def _assigned(node):
    return {n.id for n in ast.walk(node) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Store)} | \
           {n.name for n in ast.walk(node) if isinstance(n, (ast.FunctionDef, ast.ClassDef))}


def _read(node):
    return {n.id for n in ast.walk(node) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Load)}


def run_check(label, check, scope):
    """Every message of ``check`` (a book check cell's source) that fails on ``scope``, in order.

    Each top-level statement runs on its own.  A failed assert gives its message and the check goes on;
    a statement that raises anything else gives a message that says so, and the statements that read
    what it would have defined are skipped (they cannot be checked)."""
    tree = ast.parse(check)
    own = {n.msg.value for n in ast.walk(tree) if isinstance(n, ast.Assert) and isinstance(n.msg, ast.Constant)}
    failures, broken = [], set()
    with _no_text_parsing(), _time_limit(CHECK_SECONDS):
        symbols = {}
        for name, value in list(scope.items()):
            scope[name] = _half_angle(value, symbols)
        for node in tree.body:
            stop = False
            if _read(node) & broken:
                broken |= _assigned(node)
                continue
            try:
                exec(compile(ast.Module([node], []), f"<check of {label}>", "exec"), scope)
            except AssertionError as error:  # the check's own message, or a fixed one: never a computed value
                message = str(error) if str(error) in own else f"{label}: a graded check fails"
            except (Unreadable, AnswerFailed, CheckTimedOut) as error:
                message = str(error)
                broken |= _assigned(node)
                stop = isinstance(error, CheckTimedOut)
            except Exception as error:       # the answer broke the check: say how, not where, and no value
                message = (f"your answer could not be checked ({type(error).__name__}); define each name listed at "
                           "the top of the answer cell, in the form the exercise asks for")
                broken |= _assigned(node)
            else:
                continue
            if message not in failures:
                failures.append(message)
            if stop:
                break
    return failures


#: The longest a check may run in the grader, in seconds, answers' calls through the kernel included.
CHECK_SECONDS = 300


class CheckTimedOut(Exception):
    """The check ran past :data:`CHECK_SECONDS`."""


@contextlib.contextmanager
def _time_limit(seconds):
    """Raise :class:`CheckTimedOut` in the block after ``seconds`` (where signals reach it: the main thread)."""
    import signal
    import threading
    if threading.current_thread() is not threading.main_thread() or not hasattr(signal, "setitimer"):
        yield
        return

    def expired(*_):
        raise CheckTimedOut(f"the check ran past its time limit of {seconds} s: is an answer very large or very slow?")

    previous = signal.signal(signal.SIGALRM, expired)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


@contextlib.contextmanager
def _no_text_parsing():
    """sympy parses no text while a check runs: ``sympify`` on a string calls ``parse_expr``, which
    calls ``eval``, and a string is an answer the student chose."""
    import sympy.parsing.sympy_parser as parser
    from sympy.core.sympify import SympifyError

    def refused(*args, **kwargs):
        raise SympifyError("text is not parsed while grading: give sympy objects, not strings")

    parse_expr, parser.parse_expr = parser.parse_expr, refused
    try:
        yield
    finally:
        parser.parse_expr = parse_expr


def _run_setup(source):
    """The chapter's set-up run here, in the grader's own namespace: its prints go nowhere, and numpy's
    print options, which a set-up may set, are as they were afterwards."""
    import matplotlib
    import numpy as np
    matplotlib.use("Agg")
    namespace = {"__name__": "__grading_setup__"}
    with contextlib.redirect_stdout(io.StringIO()), np.printoptions(**np.get_printoptions()):
        exec(compile(source, "<the chapter's set-up>", "exec"), namespace)
    return namespace


# ----------------------------------------------------------------------------- the kernel
def _searchable(folder):
    return bool(Path(folder).stat().st_mode & stat.S_IXOTH)


def _needed():
    """What the kernel's Python reads: the interpreter, its standard library, the environment's
    packages, and the folders its ``.pth`` files add (an editable install's)."""
    import site
    import sysconfig
    paths = {os.path.realpath(sys.executable)}
    paths |= {os.path.realpath(p) for k, p in sysconfig.get_paths().items() if k in ("stdlib", "platstdlib", "purelib", "platlib")}
    for packages in site.getsitepackages():
        for pth in Path(packages).glob("*.pth"):
            for line in pth.read_text(encoding="utf-8", errors="replace").splitlines():
                if line.strip() and not line.startswith(("#", "import")) and os.path.isdir(line.strip()):
                    paths.add(os.path.realpath(line.strip()))
    return sorted(p for p in paths if os.path.exists(p))


@functools.cache
def unprivileged_user():
    """``(user, expose, reason)``: the user the submission's kernel runs as (``None``: this process's
    own), the folders it must be let through, and why.

    A kernel runs as ``nobody`` when this process is root, in namespaces of its own (``unshare``):
    its processes end with it, and where a folder above Python or its packages is closed to other
    users (Python installed in root's home, say), that folder is an empty one open to all in the
    kernel's mounts, holding only the way to Python: ``expose`` lists each such folder with the names
    to carry through it."""
    import pwd
    import subprocess
    if not hasattr(os, "geteuid") or os.geteuid() != 0:
        return None, [], "nbgrader does not run as root, so the kernel runs as the same user"
    try:
        pwd.getpwnam("nobody")
    except KeyError:
        return None, [], "this machine has no user nobody"
    expose = {}
    for path in _needed():
        closed = [p for p in reversed(Path(path).parents) if not _searchable(p)]
        if not closed:
            continue
        top = closed[0]
        child = Path(path).relative_to(top).parts[0]
        below = [p for p in Path(path).parents if top / child in (p, *p.parents)]
        if any(not _searchable(p) for p in below):
            return None, [], f"the user nobody cannot reach {path}"
        expose.setdefault(str(top), set()).add(child)
    if not shutil.which("unshare") or subprocess.run([*NAMESPACES, "true"], capture_output=True).returncode:
        return None, [], "no namespaces can be made here (unshare), to hold the kernel's processes"
    return "nobody", sorted((top, sorted(children)) for top, children in expose.items()), "nbgrader runs as root"


#: The kernel's own namespaces: mounts (the folders opened on the way to Python), and processes, so that
#: every process the submission starts ends with its kernel, and none sees another submission's.
NAMESPACES = ["unshare", "--mount", "--propagation", "private", "--pid", "--fork", "--mount-proc", "--kill-child"]


class _GradingKernels(KernelSpecManager):
    """Every kernel name gives the grading kernel: ipykernel started by the course's ``grading/kernel.py``."""

    def __init__(self, grading, namespace, **kwargs):
        super().__init__(**kwargs)
        self.grading, self.namespace = grading, namespace

    def get_kernel_spec(self, kernel_name):
        start = NAMESPACES if self.namespace else []
        return KernelSpec(argv=[*start, sys.executable, str(self.grading / "kernel.py"), "{connection_file}"],
                          display_name="Python 3 (grading)", language="python", resource_dir=str(self.grading))


def grading_folder(config):
    """The course's ``grading/`` folder, from nbgrader's configuration (``CourseDirectory.root``)."""
    return Path(config.CourseDirectory.root).resolve() / "grading"


class GradedExecute(Execute):
    """nbgrader's ``Execute``, with the course's grading: the kernel starts in a directory of its own
    (as ``nobody`` where this process is root), and each autograded test cell's outputs are the
    grader's verdict on the answers, checked in this process (see the module's docstring)."""

    salt = Integer(None, allow_none=True, help=(
        "Entropy mixed into every seed a check draws inputs with; None draws new entropy for every "
        "notebook graded.")).tag(config=True)

    def preprocess(self, nb, resources=None, km=None):
        self._grading = grading_folder(self.config)
        self._wire = (self._grading / "wire.py").read_text(encoding="utf-8")      # sent with every question
        path = self._grading / "checks" / f"{resources['nbgrader']['assignment']}.json"
        self._checks = json.loads(path.read_text(encoding="utf-8"))
        self._setup = _run_setup(self._checks["setup"])
        self._draw = self.salt if self.salt is not None else secrets.randbits(63)
        self._user, self._expose, reason = unprivileged_user()
        if self._user is None and hasattr(os, "geteuid") and os.geteuid() == 0:
            self.log.warning("The submissions' kernels run as root: %s", reason)
        self._leave_out_links(resources)
        self._work = Path(tempfile.mkdtemp(prefix="horn-grading-"))
        os.chmod(self._work, 0o711)          # nobody may enter its own folder inside, and list nothing
        try:
            return super().preprocess(nb, resources, km)
        finally:
            shutil.rmtree(self._work, ignore_errors=True)

    def _leave_out_links(self, resources):
        """Remove from the autograded folder what nbgrader copied there through a symbolic link of the
        submission: a link could lead to any file this process can read (the checks, the solutions)."""
        course = self.config.CourseDirectory
        submitted = course.submitted_directory if "submitted_directory" in course else "submitted"
        nbgrader = resources["nbgrader"]
        folder = Path(course.root).resolve() / submitted / nbgrader["student"] / nbgrader["assignment"]
        autograded = Path(resources.get("metadata", {}).get("path") or ".")
        for path in sorted(folder.rglob("*")) if folder.is_dir() else []:
            if path.is_symlink():
                copy = autograded / path.relative_to(folder)
                self.log.warning("Left out %s: the submission's %s is a symbolic link", copy, path.name)
                if copy.is_dir() and not copy.is_symlink():
                    shutil.rmtree(copy, ignore_errors=True)
                elif copy.exists() or copy.is_symlink():
                    copy.unlink()

    def create_kernel_manager(self):
        km = super().create_kernel_manager()
        km.kernel_spec_manager = _GradingKernels(self._grading, self._user is not None)
        sockets = Path(tempfile.mkdtemp(prefix="sockets-", dir=self._work))
        if self._user:
            import pwd
            os.chown(sockets, pwd.getpwnam(self._user).pw_uid, -1)
        km.transport, km.ip = "ipc", str(sockets / "kernel")   # sockets in a folder of the kernel's, no TCP port
        return km

    async def async_start_new_kernel(self, **kwargs):
        env = dict(kwargs.pop("env", None) or os.environ)
        env.update(HORN_GRADING_WORK=str(self._work), HORN_GRADING_USER=self._user or "",
                   HORN_GRADING_EXPOSE=json.dumps(self._expose))
        return await super().async_start_new_kernel(env=env, **kwargs)

    start_new_kernel = run_sync(async_start_new_kernel)     # nbclient binds the synchronous one to its own

    def preprocess_cell(self, cell, resources, index):
        meta = cell.metadata.get("nbgrader", {})
        label = meta.get("grade_id", "")[:-len("-check")] if meta.get("grade_id", "").endswith("-check") else None
        if cell.cell_type != "code" or not meta.get("grade") or meta.get("solution") or label not in self._checks["exercises"]:
            return super().preprocess_cell(cell, resources, index)
        try:
            failures = self.grade(label, index)
        except Exception as error:           # never lose the notebook: this exercise gets no point, and says why
            self.log.error("Grading %s failed: %s", label, error)
            failures = [f"the grader could not check this answer ({type(error).__name__})"]
        if failures:
            lines = [f"- {m}" for m in failures]
            cell.outputs = [nbformat.v4.new_output("error", ename="AssertionError", evalue="\n".join(failures),
                                                   traceback=[f"{len(failures)} of this exercise's checks fail:", *lines])]
        else:
            cell.outputs = [nbformat.v4.new_output("stream", name="stdout", text="Every check of this exercise passes.\n")]
        cell.execution_count = None
        return cell, self.resources

    def _ask(self, request, index):
        """The kernel's reply to ``request`` (``wire.answer``), as JSON data, or ``None``."""
        code = f"{self._wire}\nimport json\nanswer(json.loads({json.dumps(request)!r}))\n"
        cell = nbformat.v4.new_code_cell(f"exec({code!r}, {{}})")    # defines no name in the student's namespace
        original = self.nb.cells[index]
        try:
            self.execute_cell(cell, index, store_history=False)
        finally:
            self.nb.cells[index] = original          # nbclient puts the cell it ran in the notebook
        texts = [o["data"][wire.MIME] for o in cell.outputs
                 if o.get("output_type") == "display_data" and wire.MIME in o.get("data", {})]
        if not texts or not isinstance(texts[-1], str) or len(texts[-1]) > LARGEST_REPLY:
            return None
        try:
            reply = json.loads(texts[-1])
        except (ValueError, RecursionError):
            return None
        return reply if isinstance(reply, dict) else None

    def grade(self, label, index):
        """The failing checks' messages of exercise ``label``, the answers read from the kernel."""
        exercise = self._checks["exercises"][label]

        def call(name, args):
            reply = self._ask({"call": name, "args": [wire.encode(a) for a in args],
                               "without": exercise["without"]}, index)
            signature = exercise["functions"].get(name, name)
            if reply is None:
                raise AnswerFailed(f"{signature} gave no answer (did it run past the time limit?)")
            if "raised" in reply:
                raise AnswerFailed(f"{signature} raised {str(reply['raised'])[:40]}: {str(reply.get('message', ''))[:200]}")
            try:
                return decode(reply.get("value"), call)
            except Unreadable as error:
                raise AnswerFailed(f"{signature} returned {error}: return numbers, arrays or sympy objects") from None

        reply = self._ask({"get": exercise["answers"]}, index) or {}
        scope = dict(self._setup, np=drawing_numpy(self._draw))
        failures = []
        for name in exercise["answers"]:
            data = reply.get(name, {"missing": True})
            if isinstance(data, dict) and data.get("missing"):
                failures.append(f"define {name} in the answer cell above")
                continue
            try:
                scope[name] = decode(data, call)
            except Unreadable as error:
                failures.append(f"{name} is {error}, which the grader does not read: give numbers, numpy arrays, "
                                "sympy objects, tuples or lists of them, or a function")
                continue
            if name in exercise["functions"] and not isinstance(scope[name], Answer):
                failures.append(f"{name} is to be a function, {exercise['functions'][name]}, not a value")
        if failures:
            return failures
        return run_check(label, exercise["check"], scope)
