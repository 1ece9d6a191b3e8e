"""nbgrader's side of the course's grading, copied into the course directory as ``grading/cells.py``.

:class:`OverwriteCells` is nbgrader's own preprocessor with one difference: a locked test cell whose
only change is the hidden tests that the release removed gets them back without a warning.  Any other
change to a locked cell is still reported ("checksum has changed"), so a real tampering warning shows.
"""
import nbformat
from nbgrader.api import MissingEntry
from nbgrader.preprocessors import ClearHiddenTests
from nbgrader.preprocessors import OverwriteCells as _OverwriteCells


def without_hidden_tests(source):
    """A test cell's source as nbgrader's release leaves it: nbgrader's own ClearHiddenTests applied."""
    cell = nbformat.v4.new_code_cell(source)
    ClearHiddenTests()._remove_hidden_test_region(cell)
    return cell.source


class OverwriteCells(_OverwriteCells):
    """nbgrader's OverwriteCells, restoring the released test cells' hidden tests silently."""

    def preprocess_cell(self, cell, resources, cell_index):
        grade_id = cell.metadata.get("nbgrader", {}).get("grade_id")
        if grade_id and cell.metadata["nbgrader"].get("locked"):
            try:
                source = self.gradebook.find_source_cell(grade_id, self.notebook_id, self.assignment_id).source
            except MissingEntry:     # not in the gradebook: nbgrader's own code says so
                source = None
            if source is not None and "### BEGIN HIDDEN TESTS" in source \
                    and cell.source.rstrip() == without_hidden_tests(source).rstrip():
                cell.source = source
        return super().preprocess_cell(cell, resources, cell_index)
