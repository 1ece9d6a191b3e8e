# make book       strict HTML build of the book into _build/html
# make test       every test: nbval of every notebook (each executed once), then the unit and property
#                 tests, docstring examples and the proof ledger's page, on every core
# make quick      for authors, in about a minute: the package's tests and docstrings, the statements'
#                 tests, and nbval of one notebook with its proofs checked: make quick NB=book/06-baseline.ipynb
# make notebooks  re-execute every notebook in place (authors, after editing a chapter)
# make student    the course edition, every solution removed, into _build/student/_build/html, then its
#                 pages in the browser (needs chromium)
# make assignments  the nbgrader course in _build/course: source/ (with solutions) and release/ (for students)
# make lab        JupyterLab from the venv, to open the notebooks
# make portable   the portability passes: BLAS/LAPACK results perturbed, numpy's SIMD dispatch
#                 switched off; no stored output may change, and the second run must print what
#                 make test's run printed, figures included
# make browser    open every page of the built book in headless Chromium (after make book)
# make bench      speed and accuracy against the SVD method and OpenCV (benchmarks/bench.py)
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
LEDGER := book/18-proof-ledger.ipynb
PROOFS := tests/book/test_proof_ledger.py
NB     ?= book/06-baseline.ipynb

.PHONY: install test quick portable book student assignments lab browser notebooks bench clean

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

book: $(STAMP)
	rm -rf _build/html
	$(VENV)/bin/jupyter-book build . --builder html -W -n --keep-going

student: $(STAMP)
	rm -rf _build/student
	$(PY) tools/course.py student _build/student/src
	$(VENV)/bin/jupyter-book build _build/student/src --path-output _build/student --builder html -W -n --keep-going
	BROWSER_EDITIONS=course $(PY) -m pytest -n auto browser

assignments: $(STAMP)
	$(PY) tools/course.py assignments _build/course

lab: $(STAMP)
	$(VENV)/bin/jupyter-lab book

browser: $(STAMP)
	$(PY) -m pytest -n auto browser

notebooks: $(STAMP)
	$(PY) tools/execute_notebooks.py

bench: $(STAMP)
	$(PY) benchmarks/bench.py

clean:
	rm -rf _build $(VENV)
