"""Every relative link in the lessons, exercises and READMEs reaches a file, and its anchor."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SOURCES = sorted([ROOT / "README.md", ROOT / "course" / "README.md",
                  *ROOT.glob("docs/*.md"), *ROOT.glob("notebooks/[0-9]*.py"),
                  *ROOT.glob("course/src/*.py")])
LINK = re.compile(r"\]\(([^)\s]+)\)")


def anchors(path: Path) -> set[str]:
    """The ids a Markdown file defines: ``<a id="...">`` and its headings' GitHub slugs."""
    text = path.read_text()
    ids = set(re.findall(r'<a id="([^"]+)"', text))
    for heading in re.findall(r"^#+ (.+)$", text, flags=re.MULTILINE):
        ids.add(re.sub(r"[^\w\- ]", "", heading.lower()).replace(" ", "-"))
    return ids


def relative_links(text: str) -> list[str]:
    """The links of Markdown ``text`` that point to a file of the tree (not a URL, not ``#``)."""
    return [link for link in LINK.findall(text)
            if not re.match(r"[a-z]+:", link) and not link.startswith("#")]


@pytest.mark.parametrize("source", SOURCES, ids=lambda path: str(path.relative_to(ROOT)))
def test_relative_links_resolve(source: Path) -> None:
    for link in relative_links(source.read_text()):
        target, _, anchor = link.partition("#")
        # course/src/ is a sibling of the exercises' and solutions' folders: links resolve alike
        path = (source.parent / target).resolve()
        assert path.exists(), f"{source.name}: {link} points to {path}, which is not there"
        if anchor:
            assert anchor in anchors(path), f"{source.name}: {link}: no anchor {anchor!r} there"
