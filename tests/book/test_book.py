"""The book's table of contents, its notebooks and their hygiene agree."""
import json
import re
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
BOOK = ROOT / "book"
sys.path.insert(0, str(ROOT / "tools"))
import distribution  # noqa: E402


def toc_files():
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    files = [toc["root"]]
    for part in toc.get("parts", [{"chapters": toc.get("chapters", [])}]):
        for chapter in part["chapters"]:
            files.append(chapter["file"])
            files.extend(section["file"] for section in chapter.get("sections", []))
    return files


def test_toc_lists_exactly_the_notebooks_in_book():
    listed = toc_files()
    assert len(listed) == len(set(listed)), "a notebook is listed twice"
    on_disk = sorted(str(p.relative_to(ROOT).with_suffix("")) for p in BOOK.glob("*.ipynb"))
    assert sorted(listed) == on_disk


def test_notebooks_are_executed_in_order_with_python3_and_no_errors():
    for path in BOOK.glob("*.ipynb"):
        nb = json.loads(path.read_text())
        assert nb["metadata"]["kernelspec"]["name"] == "python3", path.name
        counts = [c["execution_count"] for c in nb["cells"] if c["cell_type"] == "code" and "".join(c["source"]).strip()]
        assert counts == list(range(1, len(counts) + 1)), f"{path.name} was not run top to bottom"
        for cell in nb["cells"]:
            for out in cell.get("outputs", []):
                assert out["output_type"] != "error", path.name


def test_notebooks_store_no_stderr():
    # Warnings differ between machines and runs (a kernel's start-up notice, a library's
    # deprecation): a stored one breaks nbval elsewhere, and a reader should not see it.
    for path in BOOK.glob("*.ipynb"):
        for cell in json.loads(path.read_text())["cells"]:
            for out in cell.get("outputs", []):
                assert out.get("name") != "stderr", f"{path.name}: {''.join(out.get('text', ''))[:120]}"


def test_notebooks_show_no_absolute_paths():
    pattern = re.compile(r"(?<![\w.])/(?:work|tmp|root|home|usr|opt)/[\w./-]+")
    for path in BOOK.glob("*.ipynb"):
        for cell in json.loads(path.read_text())["cells"]:
            for out in cell.get("outputs", []):
                text = json.dumps({k: v for k, v in out.get("data", {}).items() if k.startswith("text")}) + "".join(out.get("text", ""))
                assert not pattern.search(text), f"{path.name}: {pattern.search(text).group(0)}"


def test_the_bibliography_is_what_the_book_cites():
    """Every citation is in references.bib, and every entry there is cited somewhere in the text."""
    bib = (ROOT / "references.bib").read_text()
    keys = set(re.findall(r"@\w+\{([^,]+),", bib))
    used = set()
    for path in BOOK.glob("*.ipynb"):
        for cell in json.loads(path.read_text())["cells"]:
            for cited in re.findall(r"\{(?:foot)?cite(?::\w+)?\}`([^`]+)`", "".join(cell["source"])):
                for key in cited.split(","):
                    assert key.strip() in keys, f"{path.name} cites unknown {key}"
                    used.add(key.strip())
    assert keys == used, f"never cited: {sorted(keys - used)}"


def test_online_book_settings():
    config = yaml.safe_load((ROOT / "_config.yml").read_text())
    assert config["repository"]["url"].startswith("https://github.com/")
    assert config["launch_buttons"]["binderhub_url"] and config["launch_buttons"]["colab_url"]
    assert "sphinx-mathjax-offline" in config["sphinx"]["extra_extensions"]
    workflow = yaml.safe_load((ROOT / ".github" / "workflows" / "book.yml").read_text())
    steps = [s.get("uses", "") for s in workflow["jobs"]["build"]["steps"]]
    assert any(s.startswith("actions/upload-pages-artifact") for s in steps)


def markdown_cells():
    for path in sorted(BOOK.glob("*.ipynb")):
        for cell in json.loads(path.read_text())["cells"]:
            if cell["cell_type"] == "markdown":
                yield path.stem, "".join(cell["source"])


def test_display_math_stands_in_a_paragraph_of_its_own():
    # A $$ display that starts or ends inside a paragraph is paired as inline math by MyST: the
    # equation loses its number and the rest of the paragraph shows raw TeX.
    for stem, text in markdown_cells():
        lines = text.split("\n")
        inside = False
        for i, line in enumerate(lines):
            stripped = line.strip()
            if not inside and stripped.startswith("$$"):
                before = lines[i - 1].strip() if i else ""
                assert not before or before.startswith(":"), f"{stem}: no blank line before {stripped[:50]}"
                inside = "$$" not in stripped[2:]
                closing = i if not inside else None
            elif inside and "$$" in stripped:
                inside, closing = False, i
            else:
                continue
            if closing is not None:
                assert lines[closing].rstrip().endswith("$$"), f"{stem}: text after a display: {lines[closing][-50:]}"
                after = lines[closing + 1].strip() if closing + 1 < len(lines) else ""
                assert not after, f"{stem}: no blank line after a display, before {after[:50]}"
        assert "\\begin{equation}" not in text, f"{stem}: use $$ ... \\tag{{N}} $$, not a numbered environment"


def test_no_line_of_inline_math_starts_like_a_list_item():
    # Inside $...$ that spans lines, a line that starts with "+ ", "- " or "* " opens a list item:
    # the math is cut in two and the page shows raw TeX.
    for stem, text in markdown_cells():
        for paragraph in re.split(r"\n\s*\n", text):
            lines = paragraph.split("\n")
            for i, line in enumerate(lines):
                if i and re.match(r"\s*[-+*] ", line):
                    open_math = "\n".join(lines[:i]).replace("$$", "").count("$") % 2
                    assert not open_math, f"{stem}: inline math continues on a line that starts a list: {line[:60]!r}"


def test_theorem_boxes_show_the_papers_number_and_none_of_their_own():
    boxes = 0
    for stem, text in markdown_cells():
        for kind, title, options in re.findall(r"```\{prf:(\w+)\} ?([^\n]*)\n((?::[\w-]+:[^\n]*\n)*)", text):
            if kind == "proof":
                continue
            boxes += 1
            label = re.search(r":label: (\S+)", options).group(1)
            assert ":nonumber:" in options, f"{stem} {label}: a box numbered by sphinx-proof competes with the paper's"
            eq = re.fullmatch(r"eq-(\d+)", label)
            if eq:
                assert re.match(rf"Eqs? (?:[\d ,]+and )?{eq.group(1)}\b", title), f"{stem} {label}: the title {title!r}"
            else:
                assert title and not re.match(r"Eqs? \d", title), f"{stem} {label}: a claim box has a name, not a number"
    assert boxes >= 30


def test_every_link_to_a_theorem_box_names_it():
    # Every box is unnumbered, so {prf:ref}`eq-12` without link text renders as the bare word
    # "Theorem"; the text must say which box it is, as {prf:ref}`eq 12 <eq-12>` does.
    for stem, text in markdown_cells():
        bare = re.findall(r"\{prf:ref\}`[^`<]+`", text)
        assert not bare, f"{stem}: {bare[:3]} shows only the kind of box: give it link text"
        same = re.findall(r"\{prf:ref\}`\s*([^`<]+?)\s*<\1>`", text)     # sphinx-proof drops such text too
        assert not same, f"{stem}: the link text of {same[:3]} is its label, which shows only the kind of box"


#: Each chapter with a module or a package of the same name, as book/06-baseline.ipynb has horn/baseline.py and
#: book/13-least-squares.ipynb has horn/least_squares/.
CHAPTER_MODULES = {p.stem: name for p in sorted(BOOK.glob("*.ipynb"))
                   if (name := re.sub(r"^\d\d-", "", p.stem).replace("-", "_"))
                   and ((ROOT / "horn" / f"{name}.py").exists() or (ROOT / "horn" / name / "__init__.py").exists())}


def test_the_api_page_documents_every_public_name():
    import horn
    api = "".join(text for stem, text in markdown_cells() if stem == "20-api")
    documented = set(re.findall(r"\.\. auto(?:function|class|data):: (\w+)", api))
    assert set(horn.__all__) <= documented, f"not on the API page: {sorted(set(horn.__all__) - documented)}"
    assert ".. automodule:: horn._kernel" in api and ".. automodule:: horn.symbolic" in api


def test_every_test_file_is_on_the_test_suite_page():
    page = "".join(text for stem, text in markdown_cells() if stem == "21-test-suite")
    for path in sorted((ROOT / "tests").glob("*/test_*.py")):
        assert f".. automodule:: tests.{path.parent.name}.{path.stem}" in page, f"{path} is not on the test-suite page"


def test_every_chapter_ends_with_the_functions_it_explains():
    import horn
    assert len(CHAPTER_MODULES) == 14
    for stem, module in CHAPTER_MODULES.items():
        boxes = [t for s, t in markdown_cells() if s == stem and "Functions in this chapter" in t]
        assert len(boxes) == 1, f"{stem} has {len(boxes)} 'Functions in this chapter' boxes"
        names = re.findall(r"\{py:obj\}`horn\.(\w+)`", boxes[0])
        assert names and set(names) <= set(horn.__all__), f"{stem}: {names}"
        home = lambda n: getattr(getattr(horn, n), "__module__", "") + "."     # horn.least_squares.steps.
        own = {n for n in horn.__all__ if home(n).startswith(f"horn.{module}.")}
        assert own <= set(names), f"{stem} does not list {sorted(own - set(names))}"


def test_figures_have_alt_text_and_twice_the_pixel_density():
    """PNG figures, and the JPEG ones of photographs."""
    import base64
    import io

    from PIL import Image
    figures = 0
    for path in sorted(BOOK.glob("*.ipynb")):
        for cell in json.loads(path.read_text())["cells"]:
            for out in cell.get("outputs", []):
                kind = next((k for k in ("image/png", "image/jpeg") if k in out.get("data", {})), None)
                if kind is None:
                    continue
                figures += 1
                alt = cell["metadata"].get("mystnb", {}).get("image", {}).get("alt", "")
                assert len(alt.split()) >= 8 and not re.search(r"\.(png|svg|jpe?g)\b", alt), f"{path.name}: alt {alt!r}"
                width = Image.open(io.BytesIO(base64.b64decode(out["data"][kind]))).size[0]
                shown = out.get("metadata", {}).get(kind, {}).get("width", width)
                assert width >= 1.5 * shown, f"{path.name}: a {width}-px figure shown at {shown} CSS px"
    assert figures >= 10


def test_the_readme_examples_run():
    blocks = re.findall(r"```python\n(.*?)```", (ROOT / "README.md").read_text(), re.S)
    assert len(blocks) >= 2
    namespace = {}
    for block in blocks:
        exec(block, namespace)
    assert not namespace["got"].valid[7] and namespace["got"].valid.sum() == 999


def _exercises():
    """``(notebook, label, statement, solution prose, solution and check code)`` of every exercise."""
    for path in sorted(BOOK.glob("*.ipynb")):
        cells = json.loads(path.read_text())["cells"]
        for i, cell in enumerate(cells):
            text = "".join(cell["source"])
            found = re.search(r"```\{exercise\}\n:label: ([\w-]+)\n(.*?)```", text, re.S)
            if cell["cell_type"] != "markdown" or not found:
                continue
            label, statement = found.group(1), found.group(2)
            prose, code = "", ""
            for later in cells[i + 1:]:
                src = "".join(later["source"])
                if later["cell_type"] == "markdown" and src.lstrip().startswith("```{solution-end}"):
                    break
                if later["cell_type"] == "markdown" and src.lstrip().startswith(f"```{{solution-start}} {label}"):
                    prose = src.split("```", 2)[2]
                elif later["cell_type"] == "code":
                    code += src + "\n"
            yield path.stem, label, statement, prose, code


ASSIGNMENT = re.compile(r"^[A-Za-z_]\w*(\s*,\s*[A-Za-z_]\w*)*\s*=[^=]|^(horn|hs|np|sp)\.")


def test_every_solution_begins_in_prose():
    count = 0
    for stem, label, _, prose, _ in _exercises():
        count += 1
        first = next((line for line in prose.splitlines() if line.strip()), "")
        assert first, f"{stem} {label}: the solution has no prose"
        assert not ASSIGNMENT.search(first.strip()), f"{stem} {label}: the solution begins with code as prose: {first!r}"
        assert "general_pose" not in prose, f"{stem} {label}: names the stale general_pose()"
    assert count >= 30


def _latex_number(text):
    """A number as the exercises write it in math: 1, -2.5, 10^{-9}."""
    text = text.strip()
    power = re.fullmatch(r"(-?)10\^\{?(-?\d+)\}?", text)
    if power:
        return float(f"{power.group(1)}1e{power.group(2)}")
    return float(text)


def test_every_vector_an_exercise_states_is_the_one_its_solution_uses():
    """A vector written in a statement, as in b = (1, 10^{-9}, 0), appears in the solution's code."""
    checked = 0
    for stem, label, statement, _, code in _exercises():
        for vector in re.findall(r"=\s*\(([-\d., ^{}]+)\)", statement):
            values = [_latex_number(v) for v in vector.split(",")]
            literals = [[float(eval(x)) for x in re.split(r",\s*", t)]
                        for t in re.findall(r"[\[(]((?:-?[\d.e-]+\s*,\s*)+-?[\d.e-]+)[\])]", code)]
            assert values in literals, f"{stem} {label}: the statement gives {values}, the solution uses {literals}"
            checked += 1
    assert checked >= 2


def test_every_notebook_with_code_installs_horn_where_it_is_missing():
    """The first code cell installs horn with its book extras from the book's own repository (Colab),
    hidden from the pages: the one cell ``tools/distribution.py`` writes."""
    url = yaml.safe_load((ROOT / "_config.yml").read_text())["repository"]["url"]
    with_code = 0
    for path in sorted(BOOK.glob("*.ipynb")):
        code = [c for c in json.loads(path.read_text())["cells"] if c["cell_type"] == "code"]
        if not code:
            continue
        with_code += 1
        first = code[0]
        assert {"remove-cell", "install"} <= set(first["metadata"].get("tags", [])), path.name
        assert "".join(first["source"]) == distribution.install_source(f"git+{url}") and not first["outputs"], path.name
    assert with_code >= 14


def test_every_chapter_and_the_summary_end_with_their_key_points():
    """00 to the summary: one 'Key points' box, after the exercises and before the list of functions."""
    summary = next(p.stem for p in BOOK.glob("*-summary.ipynb"))
    for path in sorted(BOOK.glob("*.ipynb")):
        if path.stem > summary:
            break
        texts = [t for s, t in markdown_cells() if s == path.stem]
        boxes = [k for k, t in enumerate(texts) if "```{admonition} Key points" in t]
        assert len(boxes) == 1, f"{path.stem} has {len(boxes)} key-points boxes"
        assert ":class: important" in texts[boxes[0]] and texts[boxes[0]].count("\n- ") >= 3, path.stem
        later = "".join(texts[boxes[0] + 1:])
        assert "{exercise}" not in later and "## " not in later.replace("## References", ""), \
            f"{path.stem}: the key points are not at the end"


def test_no_docstring_that_the_api_or_test_pages_show_has_bars_read_as_a_substitution():
    """Outside literals, ``|t|`` in a docstring is a reStructuredText substitution, an error of the strict build."""
    import ast
    bars = re.compile(r"(?<![\w`|])\|[^\s|`](?:[^|`]*[^\s|`])?\|(?![\w`|])")
    found = []
    for path in sorted((ROOT / "horn").glob("*.py")) + sorted((ROOT / "tests").glob("*/test_*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.Module, ast.FunctionDef, ast.ClassDef)):
                doc = ast.get_docstring(node) or ""
                plain = re.sub(r"``.*?``|:math:`[^`]*`|`[^`]*`", "", doc, flags=re.S)
                plain = "\n".join(line for line in plain.splitlines() if not line.lstrip().startswith(">>>"))
                found += [f"{path.name}: {m.group(0)}" for m in bars.finditer(plain)]
    assert not found, found[:5]
