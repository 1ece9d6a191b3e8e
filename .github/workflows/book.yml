# Run CI's own script, .ci/run, on a clean checkout, then publish _build/html to GitHub Pages,
# with the course edition (no solutions) under /course/.
# The job runs in Debian bookworm with Python 3.11, the system CI uses, so .ci/run installs
# Debian's chromium with apt-get as it does there.
name: book

on:
  push:
    branches: [main]
  workflow_dispatch:

permissions:
  contents: read
  pages: write
  id-token: write

concurrency:
  group: pages
  cancel-in-progress: true

jobs:
  build:
    runs-on: ubuntu-latest
    container: python:3.11-bookworm
    steps:
      - uses: actions/checkout@v4
      - name: CI's script, every step of it
        run: bash .ci/run
        env:
          CI: "true"
      - name: The course edition, published beside the full book under /course/
        run: cp -r _build/student/_build/html _build/html/course
      - uses: actions/upload-pages-artifact@v3
        with:
          path: _build/html

  deploy:
    needs: build
    runs-on: ubuntu-latest
    environment:
      name: github-pages
      url: ${{ steps.deployment.outputs.page_url }}
    steps:
      - id: deployment
        uses: actions/deploy-pages@v4
