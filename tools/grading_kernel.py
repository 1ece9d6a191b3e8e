"""Start the kernel that runs one submission: copied into the course directory as ``grading/kernel.py``,
and named by the kernel spec that the grader (``grading/__init__.py``) gives nbgrader.

Usage (the grader's kernel spec): ``python kernel.py CONNECTION_FILE [ipykernel's arguments]``, started
by nbgrader in the submission's autograded folder, with ``HORN_GRADING_WORK`` naming a folder of the
grader's, ``HORN_GRADING_USER`` the user to run as (empty: the same user) and ``HORN_GRADING_EXPOSE``
the closed folders to open, in a mount namespace of the kernel's own, on the way to Python.

It makes a folder of the kernel's own inside ``HORN_GRADING_WORK``, copies into it the submission's
own files (not its notebooks or the wheel of horn: the notebook is executed from outside, and the
grading environment has horn), and the connection file; then, if a user is named, hands the folder
to that user and becomes it, with no supplementary groups; and then replaces itself with ipykernel,
there, with ``HOME`` and every cache in that folder.  The kernel never sees the course directory.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile


def expose(folders, staging):
    """In the kernel's own mount namespace: each closed folder becomes an empty one open to all, with
    only the named entries of the real one carried through (``HORN_GRADING_EXPOSE``)."""
    for folder, names in folders:
        staged = []
        for name in names:
            stage = tempfile.mkdtemp(dir=staging)
            subprocess.run(["mount", "--bind", os.path.join(folder, name), stage], check=True)
            staged.append((name, stage))
        subprocess.run(["mount", "-t", "tmpfs", "-o", "mode=0755", "tmpfs", folder], check=True)
        for name, stage in staged:
            os.mkdir(os.path.join(folder, name))
            subprocess.run(["mount", "--bind", stage, os.path.join(folder, name)], check=True)


def main(connection_file, *arguments):
    work = tempfile.mkdtemp(prefix="submission-", dir=os.environ["HORN_GRADING_WORK"])
    for name in os.listdir("."):
        if name.endswith((".ipynb", ".whl")) or name.startswith(".") or os.path.islink(name):
            continue                         # a link could lead anywhere: it is not the submission's own file
        if os.path.isdir(name):
            shutil.copytree(name, os.path.join(work, name), symlinks=True)
        else:
            shutil.copy(name, os.path.join(work, name))
    connection = shutil.copy(connection_file, os.path.join(work, ".kernel.json"))
    user = os.environ.get("HORN_GRADING_USER")
    expose(json.loads(os.environ.get("HORN_GRADING_EXPOSE", "[]")), os.environ["HORN_GRADING_WORK"])
    env = {k: v for k, v in os.environ.items() if not k.startswith("HORN_GRADING")}
    env.update(HOME=work, MPLCONFIGDIR=os.path.join(work, ".matplotlib"), IPYTHONDIR=os.path.join(work, ".ipython"),
               JUPYTER_RUNTIME_DIR=os.path.join(work, ".runtime"), XDG_CACHE_HOME=os.path.join(work, ".cache"),
               TMPDIR=work, PYTHONNOUSERSITE="1")
    if user:
        import pwd
        entry = pwd.getpwnam(user)
        for folder, folders, files in os.walk(work):
            for name in [folder] + [os.path.join(folder, f) for f in folders + files]:
                os.chown(name, entry.pw_uid, entry.pw_gid, follow_symlinks=False)
        os.setgroups([])
        os.setgid(entry.pw_gid)
        os.setuid(entry.pw_uid)
        env.update(USER=user, LOGNAME=user)
    os.chdir(work)
    os.execve(sys.executable, [sys.executable, "-m", "ipykernel_launcher", "-f", connection, *arguments], env)


if __name__ == "__main__":
    main(*sys.argv[1:])
