"""The book's table of contents, its notebooks and their hygiene agree."""
import json
import re
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
BOOK = ROOT / "book"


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


def test_notebooks_show_no_absolute_paths():
    pattern = re.compile(r"(?<![\w.])/(?:work|tmp|root|home|usr|opt)/[\w./-]+")
    for path in BOOK.glob("*.ipynb"):
        for cell in json.loads(path.read_text())["cells"]:
            for out in cell.get("outputs", []):
                text = json.dumps({k: v for k, v in out.get("data", {}).items() if k.startswith("text")}) + "".join(out.get("text", ""))
                assert not pattern.search(text), f"{path.name}: {pattern.search(text).group(0)}"


def test_every_cited_key_is_in_the_bibliography():
    bib = (ROOT / "references.bib").read_text()
    keys = set(re.findall(r"@\w+\{([^,]+),", bib))
    for path in BOOK.glob("*.ipynb"):
        for cell in json.loads(path.read_text())["cells"]:
            for cited in re.findall(r"\{(?:foot)?cite(?::\w+)?\}`([^`]+)`", "".join(cell["source"])):
                for key in cited.split(","):
                    assert key.strip() in keys, f"{path.name} cites unknown {key}"


def test_online_book_settings():
    config = yaml.safe_load((ROOT / "_config.yml").read_text())
    assert config["repository"]["url"].startswith("https://github.com/")
    assert config["launch_buttons"]["binderhub_url"] and config["launch_buttons"]["colab_url"]
    assert "sphinx-mathjax-offline" in config["sphinx"]["extra_extensions"]
    workflow = yaml.safe_load((ROOT / ".github" / "workflows" / "book.yml").read_text())
    steps = [s.get("uses", "") for s in workflow["jobs"]["build"]["steps"]]
    assert any(s.startswith("actions/upload-pages-artifact") for s in steps)
