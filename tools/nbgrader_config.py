"""nbgrader's configuration of the horn course, copied into the course directory by
``make assignments`` (once: an instructor's later changes to the copy are kept).

Every path is this file's folder, so the course directory can be copied or moved; run nbgrader, or
``make formgrader``, from it.
"""
import os
import sys

from nbconvert.preprocessors import CSSHTMLHeaderPreprocessor
from nbgrader.preprocessors import (CheckCellMetadata, ClearHiddenTests, ClearOutput, DeduplicateIds, GetGrades,
                                    OverwriteKernelspec)

c = get_config()  # noqa: F821 (defined by the configuration loader)
root = os.path.dirname(os.path.abspath(__file__))
c.CourseDirectory.course_id = "horn"
c.CourseDirectory.root = root
sys.path.insert(0, root)
from grading.cells import OverwriteCells  # noqa: E402 (grading/: the graded checks, never released)

# A released test cell gets its hidden tests back without a warning; any other change to a locked
# cell still warns ("checksum has changed").
c.Autograde.sanitize_preprocessors = [ClearOutput, DeduplicateIds, OverwriteKernelspec, OverwriteCells,
                                      CheckCellMetadata]
# The feedback shows each failed test's message, never the hidden tests' source: the source is
# cleared, and the kernel that grades reports an error by its message alone, without the lines of
# the cell around it.
c.GenerateFeedback.preprocessors = [GetGrades, CSSHTMLHeaderPreprocessor, ClearHiddenTests]
c.Execute.extra_arguments = ["--InteractiveShell.xmode=Minimal"]
