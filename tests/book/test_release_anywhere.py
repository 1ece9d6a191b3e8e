"""The released assignments run anywhere: in a fresh virtual environment that has only Python and
ipykernel (the kernel itself, which any Jupyter has) and nothing of the project, each notebook's own
install cell installs horn and what the notebook imports from the wheel that lies beside it.

The wheel itself (``distribution.build_wheel``) holds the ``horn`` package and none of the tests, and
its metadata names the distribution and its ``book`` extra.

A course directory is made from the chapters and every assignment released by nbgrader.  One fresh
venv is made for the whole session (``python -m venv``, then ``pip install ipykernel``, pinned as in
requirements.txt); before any notebook runs, neither horn nor numpy, sympy, matplotlib, OpenCV or PoseLib
imports in it.  Each released notebook, its answer cells filled with the reference solution (what a
student who answers correctly writes), is executed by nbclient from this process in a kernel of that
venv, registered nowhere but in a temporary kernel folder, in a copy of the notebook's release
folder away from the course directory (what a student downloads).  The
first notebook's install cell installs the wheel with its extras; the later ones find it installed.
Afterwards the venv has the distribution ``horn-essential-matrix`` and not the unrelated ``horn``.

All of it runs on one test worker (``--dist loadgroup``): the venv is made once.
"""
import json
import os
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
import course  # noqa: E402
import distribution  # noqa: E402

CHAPTERS = sorted(p.stem for p in (ROOT / "book").glob("*.ipynb") if course.exercises(nbformat.read(p, 4)))
#: What the assignments import besides horn, by import name, which the ``book`` extra must bring.
IMPORTS = ("numpy", "sympy", "matplotlib", "cv2", "poselib", "skimage")

pytestmark = pytest.mark.xdist_group("release-anywhere")

#: nbgrader's stub for a solution region, at the region's indentation, and the region in the source.
_STUB = re.compile(r"^([ \t]*)# YOUR CODE HERE\n\1raise NotImplementedError\(\)[ \t]*$", re.M)
_REGION = re.compile(r"^[ \t]*### BEGIN SOLUTION[ \t]*\n(.*?)^[ \t]*### END SOLUTION[ \t]*$", re.M | re.S)


def pinned(name):
    """The version requirements.txt pins ``name`` to."""
    for line in (ROOT / "requirements.txt").read_text(encoding="utf-8").splitlines():
        if line.split("==")[0].strip().lower() == name:
            return line.split("==")[1].strip()
    raise LookupError(f"requirements.txt pins no {name}")


def clean_env(venv):
    """This process's environment as a shell in which ``venv`` is activated: nothing that would let
    the project's own venv or its sources in (PYTHONPATH, PYTHONHOME, another VIRTUAL_ENV)."""
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV", "PYTHONSTARTUP")}
    scripts = venv / ("Scripts" if os.name == "nt" else "bin")
    env["PATH"] = os.pathsep.join([str(scripts)] + [p for p in env.get("PATH", "").split(os.pathsep)
                                                   if Path(p).resolve() != Path(sys.executable).parent.resolve()])
    env["VIRTUAL_ENV"] = str(venv)
    return env


class Fresh:
    """A fresh venv and a kernel spec, in a folder of its own, that runs its python."""

    def __init__(self, where):
        self.venv = where / "venv"
        self.python = self.venv / ("Scripts/python.exe" if os.name == "nt" else "bin/python")
        self.kernels = where / "kernels"
        self.env = clean_env(self.venv)
        self.where = where

    def run(self, *args, cwd=None):
        """Run the venv's python with ``args`` (not from the checkout, where ``horn/`` would import)."""
        return subprocess.run([str(self.python), *args], capture_output=True, text=True, env=self.env,
                              cwd=cwd or self.where)

    def missing(self, modules, cwd=None):
        """Those of ``modules`` that do not import in the venv (one process for them all)."""
        probe = ("import importlib, json\n"
                 "missing = []\n"
                 f"for name in {list(modules)!r}:\n"
                 "    try:\n"
                 "        importlib.import_module(name)\n"
                 "    except ImportError:\n"
                 "        missing.append(name)\n"
                 "print(json.dumps(missing))")
        done = self.run("-c", probe, cwd=cwd)
        assert done.returncode == 0, done.stderr
        return json.loads(done.stdout)

    def installed(self, dist, cwd=None):
        return self.run("-c", f"import importlib.metadata as m; m.distribution({dist!r})", cwd=cwd).returncode == 0


@pytest.fixture(scope="session")
def fresh(tmp_path_factory):
    """A venv with Python, pip and ipykernel only, and its kernel spec; nothing of the project in it."""
    where = tmp_path_factory.mktemp("fresh")
    env = Fresh(where)
    subprocess.run([sys.executable, "-m", "venv", str(env.venv)], check=True, capture_output=True,
                   env=env.env, cwd=where)
    done = env.run("-m", "pip", "install", "--quiet", f"ipykernel=={pinned('ipykernel')}")
    assert done.returncode == 0, f"pip install ipykernel in the fresh venv failed:\n{done.stderr[-3000:]}"
    spec = env.kernels / "fresh-venv"
    spec.mkdir(parents=True)
    (spec / "kernel.json").write_text(json.dumps({
        "argv": [str(env.python), "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": "Python 3 (fresh venv)", "language": "python"}), encoding="utf-8")
    assert env.missing(["ipykernel"]) == []
    modules = ("horn",) + IMPORTS
    present = sorted(set(modules) - set(env.missing(modules)))
    assert not present, f"the fresh venv has {present} before any notebook ran"
    assert not env.installed(distribution.DIST)
    return env


@pytest.fixture(scope="session")
def released(tmp_path_factory):
    """A course directory with every assignment's source and release."""
    root = tmp_path_factory.mktemp("course")
    assert course.assignments(root) == CHAPTERS
    course.release(root, CHAPTERS)
    return root


def answered(release, source):
    """The released notebook with each solution region of its answer cells (nbgrader's stub there)
    filled in with the source notebook's reference solution."""
    solutions = {c.metadata["nbgrader"]["grade_id"]: _REGION.findall(c.source) for c in source.cells
                 if c.cell_type == "code" and c.metadata.get("nbgrader", {}).get("grade_id", "").endswith("-answer")}
    nb = nbformat.from_dict(release)
    for cell in nb.cells:
        grade_id = cell.metadata.get("nbgrader", {}).get("grade_id", "")
        if cell.cell_type != "code" or not grade_id.endswith("-answer"):
            continue
        regions = solutions[grade_id]
        assert len(_STUB.findall(cell.source)) == len(regions) >= 1, f"{grade_id}: stubs and solutions do not pair"
        parts = iter(regions)
        cell.source = _STUB.sub(lambda m: next(parts).rstrip("\n"), cell.source)
        assert "NotImplementedError" not in cell.source, grade_id
    return nb


def execute(nb, folder, env):
    """Run ``nb`` top to bottom in the fresh venv's kernel, in ``folder``."""
    from jupyter_client.kernelspec import KernelSpecManager
    from jupyter_client.manager import KernelManager
    from nbclient import NotebookClient
    from nbclient.exceptions import CellExecutionError
    km = KernelManager(kernel_name="fresh-venv", kernel_spec_manager=KernelSpecManager(kernel_dirs=[str(env.kernels)]))
    client = NotebookClient(nb, km=km, timeout=900, resources={"metadata": {"path": str(folder)}})
    failure = None
    try:
        client.execute(env=env.env)
    except CellExecutionError as error:
        failure = re.sub(r"\x1b\[[0-9;]*m", "", str(error))      # the traceback without its colours
    if failure:
        pytest.fail(f"{folder.name}.ipynb, released and answered, failed in the fresh venv:\n{failure}", pytrace=False)


def test_wheel_holds_the_package_its_name_and_the_book_extra(tmp_path):
    wheel = distribution.build_wheel(tmp_path)
    assert wheel.parent == tmp_path.resolve() and wheel.suffix == ".whl"
    with zipfile.ZipFile(wheel) as z:
        names = z.namelist()
        metadata = z.read(next(n for n in names if n.endswith(".dist-info/METADATA"))).decode()
    assert "horn/__init__.py" in names and "horn/symbolic.py" in names
    assert not [n for n in names if n.startswith(("tests/", "book/", "tools/")) or "/tests/" in n], names
    headers = [tuple(line.split(": ", 1)) for line in metadata.split("\n\n")[0].splitlines() if ": " in line]
    assert ("Name", distribution.DIST) in headers
    assert ("Provides-Extra", distribution.EXTRAS) in headers
    book = [v for k, v in headers if k == "Requires-Dist" and f'extra == "{distribution.EXTRAS}"' in v]
    assert {re.match(r"[\w-]+", v).group(0) for v in book} == {"sympy", "matplotlib", "opencv-python-headless", "poselib", "scikit-image"}


@pytest.mark.parametrize("name", CHAPTERS)
def test_released_assignment_runs_in_a_fresh_venv(name, released, fresh, tmp_path):
    # What a student downloads: the release folder alone, away from the course directory.
    folder = tmp_path / name
    shutil.copytree(released / "release" / name, folder)
    wheels = sorted(p.name for p in folder.glob("*.whl"))
    assert len(wheels) == 1, f"release/{name} holds the wheels {wheels}: its install cell needs the one wheel beside it"
    nb = nbformat.read(folder / f"{name}.ipynb", 4)
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert code[0].source == distribution.install_source(wheels[0]), f"{name}: the first code cell is not the install cell"
    assert not [c for c in nb.cells if "HIDDEN TESTS" in c.source], f"{name}: the release shows hidden tests"
    source = nbformat.read(released / "source" / name / f"{name}.ipynb", 4)
    execute(answered(nb, source), folder, fresh)
    assert fresh.installed(distribution.DIST, cwd=folder), f"after {name}, {distribution.DIST} is not installed"
    assert fresh.missing(("horn",) + IMPORTS, cwd=folder) == [], f"after {name}, these do not import in the fresh venv"
    shown = fresh.run("-m", "pip", "show", "horn", cwd=folder)
    assert shown.returncode != 0 and "not found" in shown.stderr.lower(), \
        f"pip show horn finds a package: the unrelated horn was installed\n{shown.stdout}"


def test_the_install_cell_replaces_another_version_of_horn(released, fresh, tmp_path):
    """A student who installed an earlier release's horn gets the wheel's: the install cell installs it
    wherever the installed version is not the wheel's (whose version carries a hash of horn's sources)."""
    old = tmp_path / "old"
    (old / "horn").mkdir(parents=True)
    (old / "horn" / "__init__.py").write_text("EARLIER = True\n", encoding="utf-8")
    (old / "pyproject.toml").write_text(f'[project]\nname = "{distribution.DIST}"\nversion = "0.0.1"\n'
                                        '[tool.setuptools]\npackages = ["horn"]\n', encoding="utf-8")
    done = fresh.run("-m", "pip", "install", "--quiet", "--no-deps", str(old))
    assert done.returncode == 0, done.stderr[-2000:]
    name = CHAPTERS[0]
    folder = tmp_path / name
    shutil.copytree(released / "release" / name, folder)
    wheel = next(folder.glob("*.whl")).name
    assert re.fullmatch(r"horn_essential_matrix-\d+\.\d+\.\d+\+[0-9a-f]{12}-py3-none-any\.whl", wheel), wheel
    install = next(c for c in nbformat.read(folder / f"{name}.ipynb", 4).cells if c.cell_type == "code").source
    done = fresh.run("-c", install, cwd=folder)
    assert done.returncode == 0, done.stderr[-2000:]
    version = fresh.run("-c", f"import importlib.metadata as m; print(m.version({distribution.DIST!r}))", cwd=folder)
    assert version.stdout.strip() == wheel.split("-")[1], version.stdout
    assert fresh.missing(["horn.symbolic"], cwd=folder) == [], "the earlier horn is still installed"
