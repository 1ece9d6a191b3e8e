# make book       strict HTML build of the book into _build/html
# make test       unit and property tests, docstring examples, and nbval of every notebook
# make notebooks  re-execute every notebook in place (authors, after editing a chapter)
# make student    the course edition, every solution removed, into _build/student/_build/html, then its
#                 pages in the browser (needs chromium)
# make assignments  the nbgrader course in _build/course: source/ (with solutions) and release/ (for students)
# make lab        JupyterLab from the venv, to open the notebooks
# make portable   the portability passes: BLAS/LAPACK results perturbed, numpy's SIMD dispatch
#                 switched off, every notebook executed twice; no stored output may change
# make browser    open every page of the built book in headless Chromium (after make book)
# make bench      speed and accuracy against the SVD method and OpenCV (benchmarks/bench.py)
# Each target creates .venv and installs the pinned requirements if needed.

PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: install test portable book student assignments lab browser notebooks bench clean

$(STAMP): requirements.txt requirements-course.txt pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r requirements-course.txt
	$(PY) -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	touch $(STAMP)

install: $(STAMP)

test: $(STAMP)
	PYTHONHASHSEED=0 $(PY) -m pytest tests horn --doctest-modules
	PYTHONHASHSEED=0 $(PY) -m pytest --nbval --nbval-current-env --nbval-sanitize-with book/sanitize.cfg book

portable: $(STAMP)
	$(PY) tools/portable.py perturbed
	$(PY) tools/portable.py reduced-simd
	$(PY) tools/portable.py twice

book: $(STAMP)
	rm -rf _build/html
	$(VENV)/bin/jupyter-book build . --builder html -W -n --keep-going

student: $(STAMP)
	rm -rf _build/student
	$(PY) tools/course.py student _build/student/src
	$(VENV)/bin/jupyter-book build _build/student/src --path-output _build/student --builder html -W -n --keep-going
	BROWSER_EDITIONS=course $(PY) -m pytest browser

assignments: $(STAMP)
	$(PY) tools/course.py assignments _build/course

lab: $(STAMP)
	$(VENV)/bin/jupyter-lab book

browser: $(STAMP)
	$(PY) -m pytest browser

notebooks: $(STAMP)
	$(PY) tools/execute_notebooks.py

bench: $(STAMP)
	$(PY) benchmarks/bench.py

clean:
	rm -rf _build $(VENV)
