"""Every fact the prose states says how it is supported, and every symbol it uses is in the index.

A statement of the book is *certified* (registered in ``horn/statements/`` and decided by a proof
cell's ``establish``), *argued* (a proof in words, in a ``{prf:proof}`` box) or *measured* (an
experiment cell asserts it, with a bound and a sample size); ``horn.statements.support`` says
which.  These tests check:

- that every bullet of a Key points box and of the summary cites a label of one of the three kinds,
  unless it opens with a marker saying it states no fact (a definition, a convention, advice, or
  what a ``horn`` function does), and that one citing only measurements never says "proved" or
  "always";
- that every argued statement has its box and its written argument, and every measured one its
  experiment cell, which asserts, and its sample size;
- that the notation index lists every symbol the chapters' mathematics uses.

The planted cases at the end show that each check fails where it should.
"""
import ast
import json
import re
from pathlib import Path

import pytest

from horn import statements

ROOT = Path(__file__).resolve().parents[2]
BOOK = ROOT / "book"
SUMMARY = next(BOOK.glob("*-summary.ipynb")).stem
INDEX = next(BOOK.glob("*-notation-index.ipynb")).stem

#: How a bullet that states no fact opens, and what it states instead.
NOT_A_FACT = {
    "*Definition.*": "a definition",
    "*Convention.*": "a convention of the book or of a library",
    "*Advice.*": "advice on what to do",
    "*In `horn`.*": "what a function of the package does (its tests are on the test-suite page)",
}
#: Words that claim a proof or a statement without exception.
STRONG = re.compile(r"\b(prov(?:e|es|ed|en|ing)|proofs?|always|never|for (?:every|all|any))\b", re.IGNORECASE)
CITATION = re.compile(r"\{(?:prf:)?ref\}`(?:[^`<]*<)?([^`<>]+)>?`")


def cells(stem):
    return json.loads((BOOK / f"{stem}.ipynb").read_text(encoding="utf-8"))["cells"]


def python(cell):
    """A code cell's source as Python: IPython's ``%`` magics and ``!`` commands left out."""
    return "\n".join(line for line in "".join(cell["source"]).split("\n") if not line.lstrip().startswith(("%", "!")))


def markdown(stem):
    return ["".join(c["source"]) for c in cells(stem) if c["cell_type"] == "markdown"]


def chapters():
    return sorted(p.stem for p in BOOK.glob("*.ipynb"))


def bullets(text):
    """The items of the top-level lists of ``text``, each joined into one line."""
    items, current = [], None
    for line in text.split("\n"):
        if line.startswith("- ") or line.startswith("* "):
            if current is not None:
                items.append(current)
            current = line[2:].strip()
        elif current is not None and line.startswith("  ") and line.strip():
            current += " " + line.strip()
        else:
            if current is not None:
                items.append(current)
            current = None
    if current is not None:
        items.append(current)
    return items


def key_points(stem):
    """The bullets of a chapter's Key points box."""
    for text in markdown(stem):
        if "```{admonition} Key points" in text:
            return bullets(text.split("```{admonition} Key points", 1)[1].split("```", 1)[0])
    return []


def summary_bullets():
    """Every bullet of the summary page, its Key points included."""
    return [item for text in markdown(SUMMARY) for item in bullets(text)]


def problems(bullet):
    """What is wrong with one bullet: an empty list when it is backed, or states no fact."""
    cited = CITATION.findall(bullet)
    found = []
    marker = next((m for m in NOT_A_FACT if bullet.startswith(m)), None)
    if marker:
        if marker == "*In `horn`.*" and "{py:func}`horn." not in bullet:
            found.append("it says what horn does but links no horn function")
        if STRONG.search(bullet):
            found.append(f"it states no fact ({NOT_A_FACT[marker]}) yet says {STRONG.search(bullet).group(0)!r}")
        return found
    if not cited:
        return ["it states a fact and cites no certified, argued or measured statement"]
    kinds = []
    for label in cited:
        try:
            kinds.append(statements.support(label)[0])
        except KeyError:
            found.append(f"it cites {label!r}, which is not registered")
    if kinds and set(kinds) == {"measured"} and STRONG.search(bullet):
        found.append(f"it cites only measurements yet says {STRONG.search(bullet).group(0)!r}")
    return found


BULLETS = [(stem, b) for stem in chapters() if stem <= SUMMARY for b in key_points(stem)]
BULLETS += [(SUMMARY, b) for b in summary_bullets() if (SUMMARY, b) not in BULLETS]


@pytest.mark.parametrize("stem, bullet", BULLETS, ids=[f"{s}-{i}" for i, (s, _) in enumerate(BULLETS)])
def test_every_key_point_and_summary_bullet_cites_its_support(stem, bullet):
    assert not problems(bullet), f"{stem}: {bullet[:90]!r}: " + "; ".join(problems(bullet))


def test_every_chapter_has_key_points_and_the_summary_bullets():
    for stem in chapters():
        if stem <= SUMMARY:
            assert len(key_points(stem)) >= 3, stem
    assert len(summary_bullets()) >= 10


def targets(stem):
    """The MyST targets ``(name)=`` and box labels of a chapter."""
    text = "\n".join(markdown(stem))
    return set(re.findall(r"^\(([\w/-]+)\)=\s*$", text, re.MULTILINE)) | set(re.findall(r":label: (\S+)", text))


@pytest.mark.parametrize("label", list(statements.ARGUED))
def test_every_argued_statement_has_its_box_and_its_written_argument(label):
    entry = statements.ARGUED[label]
    assert label not in statements.registry() and label.split("/")[0] not in {k.split("/")[0] for k in statements.registry()}, \
        f"{label} is certified; it cannot be argued as well"
    text = "\n".join("".join(c["source"]) if c["cell_type"] == "markdown" else "(a code cell)"
                     for c in cells(entry.chapter))
    box = re.search(rf"```\{{prf:\w+\}}[^\n]*\n(?::[\w-]+:[^\n]*\n)*:label: {re.escape(label)}\n.*?\n```\n", text, re.DOTALL)
    assert box, f"{entry.chapter} has no statement box labelled {label}"
    proof = re.match(r"\s*```\{prf:proof\}\n(.*?)\n```", text[box.end():], re.DOTALL)
    assert proof, f"{entry.chapter}: no prf:proof box follows the box {label} directly"
    assert len(proof.group(1).split()) >= 30, f"{label}: the written argument is {len(proof.group(1).split())} words"


@pytest.mark.parametrize("label", list(statements.MEASURED))
def test_every_measured_statement_has_an_experiment_cell_that_asserts_it(label):
    entry = statements.MEASURED[label]
    assert label in targets(entry.chapter), f"{entry.chapter} has no target ({label})= to link to"
    code = [c for c in cells(entry.chapter) if c["cell_type"] == "code"]
    tagged = [k for k, c in enumerate(code) if label in c["metadata"].get("tags", [])]
    assert len(tagged) == 1, f"{entry.chapter}: {len(tagged)} code cells are tagged {label}"
    tree = ast.parse(python(code[tagged[0]]))
    assert any(isinstance(n, ast.Assert) for n in ast.walk(tree)), f"{label}: the experiment cell asserts nothing"
    literals = {n.value for c in code[:tagged[0] + 1] for n in ast.walk(ast.parse(python(c)))
                if isinstance(n, ast.Constant) and isinstance(n.value, int)}
    assert entry.sample in literals, f"{label}: the sample size {entry.sample} is not in the chapter's code"
    assert entry.bound and entry.statement, label


def test_every_cited_label_is_a_target_in_the_book():
    defined = set().union(*(targets(stem) for stem in chapters()))
    for stem, bullet in BULLETS:
        for label in CITATION.findall(bullet):
            assert label in defined or label.split("/")[0] in defined, f"{stem} cites {label}, which no page defines"


# The notation index.  A symbol is a bold letter, a Greek letter, an operator name, or a bare italic
# letter, as the chapters' mathematics writes it; subscripts and superscripts decorate a symbol and
# are not symbols of their own.
GREEK = ("alpha beta gamma delta epsilon varepsilon zeta eta theta vartheta iota kappa lambda mu nu xi pi "
         "rho sigma tau upsilon phi varphi chi psi omega Gamma Delta Theta Lambda Xi Pi Sigma Phi Psi Omega ell").split()
#: Letters of the mathematics that are not symbols, such as an index, each with the reason.
NOT_SYMBOLS = {
    "d": "the d of a derivative, d/dt",
    "T": "the transpose, as a superscript",
    "i": "an index, i = 1, 2, 3",
    "j": "an index",
}
_MATH = re.compile(r"\$\$(.+?)\$\$|\$([^$\n]+?)\$|```\{math\}\n(.*?)```", re.DOTALL)
_WORDS = re.compile(r"\\(?:text|mathrm|operatorname|tag|label|quad|qquad|left|right|big|Big|bigl|bigr|tfrac|frac|sqrt|hat|tilde|bar|cdot|cdots|ldots|dots|times|in|ne|neq|le|ge|leq|geq|approx|to|mapsto|pm|mp|sum|prod|min|max|arg|argmin|det|cos|sin|exp|log|lim|mathbb|infty|partial|nabla|circ|lVert|rVert|Vert|lvert|rvert|vert|langle|rangle|begin|end|pmatrix|bmatrix|cases|quad|,|;|!|:|\{|\}|\\)")


def symbols_in(tex):
    """The symbols of a piece of TeX: ``\\mathbf{E}``, ``\\alpha``, ``\\operatorname{Tr}``, ``k``."""
    found = {f"bold {m}" for m in re.findall(r"\\(?:mathbf|boldsymbol)\{\\?(\w+)\}", tex)}
    found |= {f"operator {m}" for m in re.findall(r"\\operatorname\{(\w+)\}", tex)}
    rest = re.sub(r"\\(?:mathbf|boldsymbol|operatorname|text|mathrm|label|tag|mathbb|begin|end)\{[^{}]*\}", " ", tex)
    rest = re.sub(r"[_^](?:\{[^{}]*\}|\\\w+|.)", " ", rest)           # subscripts and superscripts
    found |= {g for g in re.findall(r"\\([A-Za-z]+)", rest) if g in GREEK}
    rest = re.sub(r"\\[A-Za-z]+", " ", rest)
    found |= set(re.findall(r"(?<![A-Za-z])[A-Za-z](?![A-Za-z])", rest))
    return found


def math_of(text):
    text = re.sub(r"```\{code-cell\}.*?```|`[^`\n]*`", " ", text, flags=re.DOTALL)
    return " ".join(next(g for g in m.groups() if g) for m in _MATH.finditer(text))


def index_symbols():
    """The symbols of the index table's first column."""
    text = "\n".join(markdown(INDEX))
    column = [line.split("|")[1] for line in text.split("\n") if line.startswith("| $")]
    return set().union(*(symbols_in(math_of(c)) for c in column))


def unlisted(text):
    """The symbols of the mathematics of ``text`` that the index does not list."""
    return symbols_in(math_of(text)) - index_symbols() - set(NOT_SYMBOLS)


def undefined_symbols(stems):
    """``{symbol: [chapters]}`` for symbols used in the chapters and not listed in the index."""
    missing = {}
    for stem in stems:
        for sym in unlisted("\n".join(markdown(stem))):
            missing.setdefault(sym, []).append(stem)
    return missing


INDEXED = [s for s in chapters() if s not in {INDEX, "20-api", "21-test-suite", "22-references"}]


def test_the_notation_index_lists_every_symbol_the_chapters_use():
    missing = undefined_symbols(INDEXED)
    assert not missing, "used but not in the notation index: " + "; ".join(
        f"{s} ({', '.join(c)})" for s, c in sorted(missing.items()))


# Each check fails where it should.

def test_a_planted_always_bullet_citing_only_a_measurement_fails(monkeypatch):
    label = "meas-planted"
    monkeypatch.setitem(statements.MEASURED, label, statements.Measured(label, "13-least-squares", "fit", "<= 1", 10))
    assert problems(f"The fit is always the most accurate ({{ref}}`{label}`).")
    assert not problems(f"The fit was the most accurate in the runs measured ({{ref}}`{label}`).")


def test_a_planted_bullet_without_support_or_with_an_unknown_label_fails():
    assert problems("The rotation is unique.")
    assert problems("The rotation is unique ({prf:ref}`eq-99`).")
    assert not problems("The baseline's outer product is eq 12 ({prf:ref}`eq-12`).")
    assert problems("*Advice.* This always works.")


def test_a_planted_undefined_symbol_fails_the_notation_index():
    assert symbols_in(r"\mathbf{Y}\mathbf{r}_k") == {"bold Y", "bold r"}
    assert unlisted(r"The rays $\mathbf{Y}\boldsymbol{\ell}$ meet.") == {"bold Y"}
    assert unlisted(r"The rays $\mathbf{R}\boldsymbol{\ell}$ meet.") == set()
