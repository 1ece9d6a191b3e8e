# Jupyter Book 1.x configuration.  The notebooks are committed executed; nbval checks them.
title: "Baseline and Orientation from the Essential Matrix"
author: The horn authors
copyright: "2026"
only_build_toc_files: true
exclude_patterns: [".venv", "_build", "tests", "horn", "tools", "benchmarks", "README.md", "**.ipynb_checkpoints"]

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
  extra_extensions:
    - sphinx_proof
    - sphinx_exercise
    - sphinx-mathjax-offline     # MathJax served from the book itself: it works with no internet
  config:
    nitpicky: true
    myst_footnote_transition: false
    nb_render_markdown_format: myst      # the proof ledger is a table computed in a cell
    numfig: true
    bibtex_reference_style: author_year
    bibtex_default_style: plain
    # footcite references are resolved by the footbibliography at the end of each chapter,
    # after the markdown parser has already looked for their definitions.
    suppress_warnings: ["myst.footnote"]
