# make book       strict HTML build of the book into _build/html
# make test       every test: nbval of every notebook (each executed once), then the unit and property
#                 tests, docstring examples and the proof ledger's page, on every core
# make quick      for authors, in about a minute: the package's tests and docstrings, the statements'
#                 tests, and nbval of one notebook with its proofs checked: make quick NB=book/06-baseline.ipynb
# make notebooks  re-execute every notebook in place (authors, after editing a chapter)
# make student    the course edition, every solution removed, into _build/student/_build/html, then its
#                 pages in the browser (needs chromium, and npm for axe-core)
# make assignments  the nbgrader course in $(COURSE) (default _build/course): source/ (with solutions),
#                 grading/ (the hidden checks) and release/ (for students); run again mid-term, it keeps
#                 submissions, grades, feedback and the instructor's nbgrader_config.py
# make formgrader JupyterLab on the course, opened at nbgrader's formgrader (grade, give feedback)
# make lab        JupyterLab from the venv, to open the notebooks
# make portable   the portability passes: BLAS/LAPACK results perturbed, numpy's SIMD dispatch
#                 switched off, OpenCV's SIMD dispatch switched off; no stored output may change, and
#                 the second run must print what make test's run printed, figures included
# make browser    open every page of the built book in headless Chromium (after make book; needs npm)
# make bench      speed and accuracy against the SVD method and OpenCV, and the pose fits against PoseLib
#                 (benchmarks/bench.py)
# Each target creates .venv and installs the pinned requirements if needed.

PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

# Tests run on every core (pytest-xdist); each notebook's cells stay together on one worker.
PYTEST := PYTHONHASHSEED=0 $(PY) -m pytest -n auto --dist loadgroup
NBVAL  := --nbval --nbval-current-env --nbval-sanitize-with book/sanitize.cfg
# The proof ledger's page and the proof tests read what the chapters' proofs established in the
# first run, which executes every other notebook once and runs every other test.
LEDGER := book/19-proof-ledger.ipynb
PROOFS := tests/book/test_proof_ledger.py
NB     ?= book/06-baseline.ipynb
COURSE ?= _build/course
# nbgrader starts alembic (its gradebook's migrations) by name: the venv's bin/ goes first on PATH.
WITH_VENV := PATH="$(abspath $(VENV))/bin:$$PATH"

.PHONY: install test quick portable book student assignments formgrader lab browser notebooks bench clean

$(STAMP): requirements.txt requirements-course.txt pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r requirements-course.txt
	$(PY) -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	touch $(STAMP)

install: $(STAMP)

test: $(STAMP)
	$(PYTEST) $(NBVAL) book tests horn --doctest-modules --ignore=$(LEDGER) --ignore=$(PROOFS)
	$(PYTEST) $(NBVAL) $(LEDGER) $(PROOFS)

quick: $(STAMP)
	$(PYTEST) tests/package tests/book/test_statements.py horn --doctest-modules $(NBVAL) $(NB)

portable: $(STAMP)
	$(PY) tools/portable.py perturbed
	$(PY) tools/portable.py reduced-simd
	$(PY) tools/portable.py opencv-baseline

book: $(STAMP)
	rm -rf _build/html
	$(VENV)/bin/jupyter-book build . --builder html -W -n --keep-going

# axe-core, the accessibility rules of the browser test: exactly what browser/package-lock.json pins.
AXE := browser/node_modules/.installed

$(AXE): browser/package.json browser/package-lock.json
	@command -v npm >/dev/null || { echo "npm is not installed (Debian: apt-get install npm)"; exit 1; }
	cd browser && npm ci --ignore-scripts --no-audit --no-fund
	touch $(AXE)

student: $(STAMP) $(AXE)
	rm -rf _build/student
	$(PY) tools/course.py student _build/student/src
	$(VENV)/bin/jupyter-book build _build/student/src --path-output _build/student --builder html -W -n --keep-going
	BROWSER_EDITIONS=course $(PY) -m pytest -n auto browser

assignments: $(STAMP)
	$(WITH_VENV) $(PY) tools/course.py assignments $(COURSE)

formgrader: $(STAMP)
	test -f $(COURSE)/nbgrader_config.py || $(MAKE) assignments
	cd $(COURSE) && $(WITH_VENV) jupyter-lab --LabApp.default_url=/formgrader --allow-root

lab: $(STAMP)
	$(VENV)/bin/jupyter-lab book

browser: $(STAMP) $(AXE)
	$(PY) -m pytest -n auto browser

notebooks: $(STAMP)
	$(PY) tools/execute_notebooks.py

bench: $(STAMP)
	$(PY) benchmarks/bench.py

clean:
	rm -rf _build $(VENV)
