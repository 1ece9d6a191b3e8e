"""nbgrader's side of the course's grading, copied into the course directory as ``grading/cells.py``:
three of nbgrader's own preprocessors, each with one change.

- :class:`OverwriteCells` restores a locked cell that a student submitted as an earlier release had
  it (a statement corrected in the middle of the term) without nbgrader's warning "checksum has
  changed".  ``make assignments`` records every locked cell it releases in ``grading/released.json``;
  a locked cell changed in any other way is still reported.
- :class:`SaveAutoGrades` keeps an answer graded by hand as graded: nbgrader marks every hand-graded
  cell for grading again at each autograde, and this marks it only if the answer changed since it
  was graded (a hash of each written answer is kept in ``grading/answers.json``).
- :class:`WithoutWheel` leaves horn's wheel out of the autograded folder, and so out of the feedback
  that nbgrader copies from it: the students have it, from the release.
"""
import hashlib
import json
import os
from pathlib import Path

from nbgrader import utils
from nbgrader.api import MissingEntry
from nbgrader.preprocessors import NbGraderPreprocessor
from nbgrader.preprocessors import OverwriteCells as _OverwriteCells
from nbgrader.preprocessors import SaveAutoGrades as _SaveAutoGrades



def _folder(config):
    """The course's ``grading/`` folder, from nbgrader's configuration."""
    return Path(config.CourseDirectory.root).resolve() / "grading"


def _load(path):
    return json.loads(path.read_text(encoding="utf-8")) if path.exists() else {}


def record_release(notebook, grading):
    """Add each locked cell of a released notebook (its grade id and nbgrader checksum) to
    ``released.json`` in the course's ``grading`` folder: the versions of the cells students may have."""
    path = Path(grading) / "released.json"
    released = _load(path)
    for cell in notebook.cells:
        meta = cell.metadata.get("nbgrader", {})
        if meta.get("locked") and meta.get("grade_id"):
            known = released.setdefault(meta["grade_id"], [])
            checksum = utils.compute_checksum(cell)
            if checksum not in known:
                known.append(checksum)
    path.write_text(json.dumps(released, indent=0, sort_keys=True), encoding="utf-8")
    os.chmod(path, 0o600)


class OverwriteCells(_OverwriteCells):
    """nbgrader's OverwriteCells; a locked cell as an earlier release had it is brought up to date silently."""

    def preprocess(self, nb, resources):
        self._released = _load(_folder(self.config) / "released.json")
        return super().preprocess(nb, resources)

    def preprocess_cell(self, cell, resources, cell_index):
        grade_id = cell.metadata.get("nbgrader", {}).get("grade_id")
        if grade_id and cell.metadata["nbgrader"].get("locked") \
                and utils.compute_checksum(cell) in self._released.get(grade_id, []):
            try:
                source = self.gradebook.find_source_cell(grade_id, self.notebook_id, self.assignment_id)
            except MissingEntry:         # not in the gradebook: nbgrader's own code says so
                source = None
            if source is not None and source.cell_type == cell.cell_type:
                cell.source = source.source
        return super().preprocess_cell(cell, resources, cell_index)


def _answer_key(resources, cell):
    nbgrader = resources["nbgrader"]
    return "/".join((nbgrader["student"], nbgrader["assignment"], nbgrader["notebook"], cell.metadata.nbgrader["grade_id"]))


class SaveAutoGrades(_SaveAutoGrades):
    """nbgrader's SaveAutoGrades; a hand grade stays final while the answer it graded is unchanged."""

    def preprocess(self, nb, resources):
        path = _folder(self.config) / "answers.json"
        self._answers = _load(path)
        try:
            return super().preprocess(nb, resources)
        finally:
            path.write_text(json.dumps(self._answers, indent=0, sort_keys=True), encoding="utf-8")
            os.chmod(path, 0o600)

    def _add_score(self, cell, resources):
        super()._add_score(cell, resources)
        if not utils.is_solution(cell):
            return
        key = _answer_key(resources, cell)
        digest = hashlib.sha256(cell.source.encode("utf-8")).hexdigest()
        grade = self.gradebook.find_grade(cell.metadata.nbgrader["grade_id"], self.notebook_id, self.assignment_id,
                                          self.student_id)
        if grade.manual_score is not None and self._answers.get(key) == digest:
            grade.needs_manual_grade = False
            self.gradebook.db.commit()
        self._answers[key] = digest


class WithoutWheel(NbGraderPreprocessor):
    """Removes horn's wheel (``*.whl``) from the notebook's autograded folder."""

    def preprocess(self, nb, resources):
        folder = Path(resources.get("metadata", {}).get("path") or ".")
        for wheel in folder.glob("*.whl"):
            wheel.unlink()
        return nb, resources
