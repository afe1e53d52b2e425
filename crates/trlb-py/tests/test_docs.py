"""Every Python example of README.md and docs/*.md runs (issue 31), the rules of
crates/trlb-cli/tests/e2e/docs.rs: a ```python block is executed (it must not raise); a
```pycon block is a doctest (``>>>`` lines, their printed output compared, ``...`` standing
for any text); the option ``no-run`` shows a block without running it. The blocks of one
document run in order, sharing their names, in a fresh folder with links to the checkout's
``examples/`` and ``tests/``."""

import doctest
import os
import re

import pytest

from conftest import ROOT

FENCE = re.compile(r"^( *)```(\S*)(.*)$")


def documents():
    return [ROOT / "README.md"] + sorted((ROOT / "docs").glob("*.md"))


def python_blocks(path):
    """``(line, lang, options, code)`` of the fenced python/pycon blocks of a Markdown file."""
    out, open_block = [], None
    for i, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
        m = FENCE.match(line)
        if m and open_block is None:
            open_block = (i, m.group(2), m.group(3).split(), [], len(m.group(1)))
        elif m and open_block is not None:
            if open_block[1] in ("python", "pycon"):
                out.append((open_block[0], open_block[1], open_block[2], "\n".join(open_block[3]) + "\n"))
            open_block = None
        elif open_block is not None:
            open_block[3].append(line[open_block[4]:])
    return out


DOCS = [d for d in documents() if any("no-run" not in b[2] for b in python_blocks(d))]


def test_the_docs_have_python_examples():
    assert len(DOCS) >= 2, DOCS


@pytest.mark.parametrize("doc", DOCS, ids=lambda d: str(d.relative_to(ROOT)))
def test_every_python_example_runs_and_prints_what_the_doc_says(doc, tmp_path, monkeypatch):
    for linked in ("examples", "tests"):
        os.symlink(ROOT / linked, tmp_path / linked)
    monkeypatch.chdir(tmp_path)
    names = {"__name__": "__docs__"}
    parser = doctest.DocTestParser()
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    where = doc.relative_to(ROOT)
    for line, lang, options, code in python_blocks(doc):
        if "no-run" in options:
            continue
        if lang == "python":
            exec(compile(code, f"{where}:{line}", "exec"), names)
            continue
        test = parser.get_doctest(code, names, f"{where}:{line}", str(doc), line)
        out = []
        result = runner.run(test, out=out.append, clear_globs=False)
        assert result.failed == 0, f"{where}:{line}:\n" + "".join(out)
        names.update(test.globs)
