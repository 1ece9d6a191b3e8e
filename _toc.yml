# Table of contents.  tests/test_book.py checks that it lists exactly the notebooks in book/.
format: jb-book
root: book/intro
parts:
  - caption: Getting started
    chapters:
      - file: book/notation
      - file: book/worked-example
  - caption: Back matter
    chapters:
      - file: book/references
