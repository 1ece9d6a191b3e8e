# Table of contents.  tests/test_book.py checks that it lists exactly the notebooks in book/.
format: jb-book
root: book/intro
parts:
  - caption: Getting started
    chapters:
      - file: book/notation
      - file: book/worked-example
  - caption: The essential matrix
    chapters:
      - file: book/coplanarity
      - file: book/essential-matrix
  - caption: Recovering the baseline
    chapters:
      - file: book/baseline
      - file: book/baseline-columns
  - caption: Recovering the orientation
    chapters:
      - file: book/orientation
      - file: book/solutions
      - file: book/how-many-solutions
  - caption: Beyond the paper
    chapters:
      - file: book/svd-method
      - file: book/noisy-essential
  - caption: Back matter
    chapters:
      - file: book/errata
      - file: book/proof-ledger
      - file: book/api
      - file: book/test-suite
      - file: book/references
