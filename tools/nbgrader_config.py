"""nbgrader's configuration of the horn course, copied into the course directory by
``make assignments`` (once: an instructor's later changes to the copy are kept).

Every path is this file's folder, so the course directory can be copied or moved; run nbgrader, or
``make formgrader``, from it.  The grading itself is nbgrader's, with the course's preprocessors in
its lists (``grading/``): see ``grading/__init__.py`` for why the checks run outside the kernel that
runs a submission.
"""
import os
import sys
import warnings

from nbconvert.preprocessors import ClearMetadataPreprocessor
from nbgrader.preprocessors import (AssignLatePenalties, CheckCellMetadata, ClearOutput,
                                    DeduplicateIds, IgnorePattern, LimitOutput, OverwriteKernelspec)
from sqlalchemy.exc import SAWarning

c = get_config()  # noqa: F821 (defined by the configuration loader)
root = os.path.dirname(os.path.abspath(__file__))
c.CourseDirectory.course_id = "horn"
c.CourseDirectory.root = root
c.Exchange.root = os.path.join(root, "exchange")          # the course's own, not /usr/local/share
sys.path.insert(0, root)
from grading import GradedExecute  # noqa: E402 (grading/: the checks, never released)
from grading.cells import OverwriteCells, SaveAutoGrades, WithoutWheel  # noqa: E402

# nbgrader 0.9's gradebook makes SQLAlchemy warn ("not in session") when it records a new
# submission; the warning is about nbgrader's own code, and says nothing to an instructor.
warnings.filterwarnings("ignore", category=SAWarning)

c.Autograde.sanitize_preprocessors = [ClearOutput, DeduplicateIds, OverwriteKernelspec, OverwriteCells,
                                      CheckCellMetadata]
c.Autograde.autograde_preprocessors = [GradedExecute, IgnorePattern, ClearMetadataPreprocessor, LimitOutput,
                                       SaveAutoGrades, AssignLatePenalties, CheckCellMetadata, WithoutWheel]
# The kernel that runs a submission reports its own errors by their message alone, without the
# lines of the cell around them.  (The feedback shows each failed check's message: the grader's.)
c.Execute.extra_arguments = ["--InteractiveShell.xmode=Minimal"]
c.HTMLExporter.sanitize_html = True        # the feedback shows no HTML or script a submission displays
