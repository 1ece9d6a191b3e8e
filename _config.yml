# Jupyter Book 1.x configuration.  The notebooks are committed executed; nbval checks them.
title: "Baseline and Orientation from the Essential Matrix"
author: The horn authors
copyright: "2026"
only_build_toc_files: true
exclude_patterns: [".venv", "_build", "_ext", "tests", "horn", "tools", "benchmarks", "browser", "README.md", "**.ipynb_checkpoints"]

execute:
  execute_notebooks: "off"

parse:
  myst_enable_extensions:
    - amsmath
    - colon_fence
    - dollarmath

bibtex_bibfiles:
  - references.bib

# The one place that names the repository: launch buttons (Binder, Colab), the repository
# button and the download buttons of every page are built from it.
repository:
  url: https://github.com/horn-book/horn
  path_to_book: .
  branch: main

launch_buttons:
  notebook_interface: classic
  binderhub_url: https://mybinder.org
  colab_url: https://colab.research.google.com

html:
  use_repository_button: true
  use_issues_button: false
  use_download_button: true

sphinx:
  local_extensions:
    horn_book: _ext             # each script once per page; the repository root importable
  extra_extensions:
    - sphinx_proof
    - sphinx_exercise
    - sphinx-mathjax-offline     # MathJax served from the book itself: it works with no internet
    - sphinx.ext.autodoc
    - sphinx.ext.autosummary
    - sphinx.ext.napoleon
    - sphinx.ext.viewcode
  config:
    html_favicon: _static/favicon.svg   # without one the browser asks for /favicon.ico and gets a 404
    html_context:
      default_mode: light                # the theme logs an error when no mode is set
    html_sidebars:                       # one search field (the header's), not two
      "**": ["navbar-logo.html", "icon-links.html", "sbt-sidebar-nav.html"]
    napoleon_numpy_docstring: true
    napoleon_google_docstring: false
    autodoc_member_order: bysource
    autodoc_default_options:
      members: true
    nitpicky: true
    # numpydoc type words of the docstrings, which name no documented class (there is no
    # intersphinx: the book builds without the internet).
    nitpick_ignore_regex:
      - ["py:class", "array_like|ndarray|numpy\\.ndarray|numpy\\.random\\.Generator|shape|optional|n|\\d+|\\.\\.\\.|int|float|bool|tuple|\\{?\"(raise|nan)\"\\}?"]
    myst_footnote_transition: false
    nb_render_markdown_format: myst      # the proof ledger is a table computed in a cell
    numfig: true
    bibtex_reference_style: author_year
    bibtex_default_style: plain
    # footcite references are resolved by the footbibliography at the end of each chapter,
    # after the markdown parser has already looked for their definitions.
    suppress_warnings: ["myst.footnote"]
