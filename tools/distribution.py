"""How a notebook installs horn where it is missing: the distribution's name, its extras, and the
install cell, written once for the book's chapters and for the released assignments.

The import name is ``horn``; the distribution is ``horn-essential-matrix``, a name no other package
on the registry has (``pip install horn`` would fetch an unrelated package).  The ``book`` extra
brings what the chapters and assignments import besides numpy: sympy, matplotlib and OpenCV.
"""
DIST = "horn-essential-matrix"
EXTRAS = "book"


def install_source(where):
    """The install cell's source.  ``where`` is a ``git+https://...`` address (the book, on Colab or
    Binder: horn is installed where it is missing) or the file name of the wheel that sits beside a
    released assignment (horn is installed from it where it is missing or another version is
    installed, an earlier release's, say)."""
    if where.startswith("git+"):
        requirement = f"{DIST}[{EXTRAS}] @ {where}"
        return (f"# Where horn is not installed (on Colab, say), install it and what the notebook needs ({EXTRAS} extras).\n"
                "import importlib.metadata\n"
                "import subprocess\n"
                "import sys\n"
                "\n"
                "try:\n"
                f"    importlib.metadata.distribution(\"{DIST}\")\n"
                "except importlib.metadata.PackageNotFoundError:\n"
                f"    subprocess.run([sys.executable, \"-m\", \"pip\", \"install\", \"--quiet\", \"{requirement}\"], check=True)")
    version = where.split("-")[1]
    return (f"# Where horn is missing, or another version than the wheel beside this notebook, install the wheel\n"
            f"# and what the notebook needs ({EXTRAS} extras).\n"
            "import importlib.metadata\n"
            "import pathlib\n"
            "import subprocess\n"
            "import sys\n"
            "\n"
            "try:\n"
            f"    installed = importlib.metadata.version(\"{DIST}\")\n"
            "except importlib.metadata.PackageNotFoundError:\n"
            "    installed = None\n"
            f"if installed != \"{version}\" and pathlib.Path(\"{where}\").exists():\n"
            f"    subprocess.run([sys.executable, \"-m\", \"pip\", \"install\", \"--quiet\", \"./{where}[{EXTRAS}]\"], check=True)")


def build_wheel(dest):
    """Build the distribution's wheel into the folder ``dest`` and return its path.

    Offline and quick: no build isolation (setuptools and wheel come from the running environment)
    and no dependencies.  The build runs on a copy of what the wheel is made of (``pyproject.toml``,
    the README it names, the ``horn`` package), so that it leaves no ``build/`` or ``*.egg-info``
    in the checkout and two builds at the same time do not share a build folder.  A process that
    builds again from the same sources (``make assignments`` run twice, the tests' mid-term rebuild)
    gets a copy of the wheel it built before: the key is the content of every file it is made of.
    The wheel's version is the project's with that key as its local label (``0.1.0+<12 hex digits>``),
    so that it changes whenever horn does, and an assignment's install cell replaces an earlier one."""
    import hashlib
    import re
    import shutil
    import subprocess
    import sys
    import tempfile
    from pathlib import Path

    root = Path(__file__).resolve().parent.parent
    dest = Path(dest).resolve()
    dest.mkdir(parents=True, exist_ok=True)
    sources = [root / "pyproject.toml", root / "README.md"] + sorted(
        p for p in (root / "horn").rglob("*") if p.is_file() and "__pycache__" not in p.parts and p.suffix != ".pyc")
    key = hashlib.sha256(b"".join(str(p.relative_to(root)).encode() + b"\0" + p.read_bytes() for p in sources)).hexdigest()
    if key in _BUILT:
        name, content = _BUILT[key]
        (dest / name).write_bytes(content)
        return dest / name
    with tempfile.TemporaryDirectory() as tmp:
        project = Path(tmp) / "project"
        project.mkdir()
        shutil.copy(root / "README.md", project / "README.md")
        pyproject = (root / "pyproject.toml").read_text(encoding="utf-8")
        version = re.search(r'^version = "([^"]+)"', pyproject, re.M)
        (project / "pyproject.toml").write_text(
            pyproject[:version.start(1)] + f"{version.group(1)}+{key[:12]}" + pyproject[version.end(1):], encoding="utf-8")
        shutil.copytree(root / "horn", project / "horn", ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
        built = Path(tmp) / "wheel"
        result = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation",
                                 "--no-index", "--quiet", "-w", str(built), str(project)],
                                capture_output=True, text=True)
        if result.returncode:
            raise RuntimeError(f"building the wheel of {DIST} failed:\n{result.stdout}\n{result.stderr}")
        wheels = sorted(built.glob("*.whl"))
        if len(wheels) != 1:
            raise RuntimeError(f"building the wheel of {DIST} made {[w.name for w in wheels]}, not one wheel")
        target = dest / wheels[0].name
        shutil.copy(wheels[0], target)
        _BUILT[key] = (wheels[0].name, wheels[0].read_bytes())
    return target


#: The wheels this process built, ``(file name, bytes)`` by the hash of their sources (:func:`build_wheel`).
_BUILT = {}
