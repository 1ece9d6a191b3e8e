# Table of contents.  tests/book/test_book.py checks that it lists exactly the notebooks in book/.
format: jb-book
root: book/00-intro
parts:
  - caption: Getting started
    chapters:
      - file: book/01-notation
      - file: book/02-worked-example
  - caption: The essential matrix
    chapters:
      - file: book/03-coplanarity
      - file: book/04-essential-matrix
  - caption: Recovering the baseline
    chapters:
      - file: book/05-baseline
      - file: book/06-baseline-columns
  - caption: Recovering the orientation
    chapters:
      - file: book/07-orientation
      - file: book/08-solutions
      - file: book/09-how-many-solutions
  - caption: Beyond the paper
    chapters:
      - file: book/10-svd-method
      - file: book/11-noisy-essential
  - caption: Back matter
    chapters:
      - file: book/12-errata
      - file: book/13-proof-ledger
      - file: book/14-api
      - file: book/15-test-suite
      - file: book/16-references
      - file: book/17-for-instructors
