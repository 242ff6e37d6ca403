"""Links written with the repository's paths, resolved on the site.

The pages, the lessons and the course link to each other by their paths in the repository (a
lesson in ``notebooks/`` links to ``../docs/conventions.md#balance``), so that each link works
where the file is read: on a forge, in JupyterLab, in an editor. The site has ``docs/`` at its
root and shows the lessons and the course through the links ``docs/notebooks`` → ``../notebooks``
and ``docs/course`` → ``../course``, whose targets Sphinx resolves (so a path into them, or out
of them, does not name a page). So, before a page is parsed, each relative Markdown link is
resolved from the file's real place in the repository:

- a link to a page of the site becomes a reference to that page by its name (its anchor kept);
- a link to a file or folder of the repository that the site does not show becomes its text;
- images, and links to other sites, are left as they are.

The raw ``<a id="...">`` anchors of ``conventions.md`` (those a forge shows) are made labels of
their page, so that ``conventions.md#balance`` finds its anchor on the site too.
"""

from __future__ import annotations

import re
from pathlib import Path

from docutils import nodes
from sphinx import addnodes
from sphinx.application import Sphinx
from sphinx.transforms.post_transforms import SphinxPostTransform

LINK = re.compile(r"\]\(([^)\s\"]+)\)")
"""A Markdown link's target (in a page, or inside a notebook's JSON)."""
RAW_ANCHOR = re.compile(r'<a id="([\w-]+)">')
IMAGES = {".png", ".jpg", ".jpeg", ".gif", ".svg", ".webp"}
PAGE = "vmwbc-page:"
"""The scheme a link to a page of the site is rewritten to (then resolved as a document)."""
ELSEWHERE = "vmwbc-repository:"
"""The scheme a link to a file the site does not show is rewritten to (then shown as text)."""


def site_folders(srcdir: Path) -> list[tuple[Path, Path]]:
    """(real folder, its place on the site): the source folder and each folder linked into it,
    deepest real folder first."""
    pairs = [(srcdir.resolve(), srcdir)]
    pairs += [(child.resolve(), child) for child in sorted(srcdir.iterdir())
              if child.is_symlink() and child.is_dir()]
    return sorted(pairs, key=lambda pair: len(pair[0].parts), reverse=True)


def page_name(path: Path, srcdir: Path, folders: list[tuple[Path, Path]],
              suffixes: set[str]) -> str | None:
    """The name of the site's page that is the repository's file ``path``, if there is one."""
    if path.suffix not in suffixes or not path.is_file():
        return None
    for real, placed in folders:
        if path.is_relative_to(real):
            return (placed / path.relative_to(real)).relative_to(srcdir).with_suffix("").as_posix()
    return None


def rewrite_links(real_page: Path, text: str, srcdir: Path, suffixes: set[str]) -> str:
    """``text`` of the page whose file is ``real_page``, its relative links rewritten."""
    folders = site_folders(srcdir)

    def rewrite(match: re.Match[str]) -> str:
        link = match.group(1)
        if re.match(r"[a-z][a-z0-9+.-]*:", link) or link.startswith(("#", "/")):
            return match.group(0)
        target, hash_, anchor = link.partition("#")
        path = (real_page.parent / target).resolve()
        if path.suffix in IMAGES:
            return match.group(0)
        name = page_name(path, srcdir, folders, suffixes)
        if name is not None:
            return f"]({PAGE}{name}{hash_}{anchor})"
        return f"]({ELSEWHERE}{target})"

    return LINK.sub(rewrite, text)


def on_source_read(app: Sphinx, docname: str, source: list[str]) -> None:
    real_page = Path(app.env.doc2path(docname)).resolve()
    source[0] = rewrite_links(real_page, source[0], Path(app.srcdir),
                              set(app.config.source_suffix))


def register_raw_anchors(app: Sphinx, doctree: nodes.document) -> None:
    """Make each raw ``<a id="name">`` of the page a label of it (``page.md#name``)."""
    labels = app.env.get_domain("std").anonlabels
    for raw in doctree.findall(nodes.raw):
        if "html" in raw.get("format", "").split():
            for name in RAW_ANCHOR.findall(raw.astext()):
                labels[name] = (app.env.docname, name)


class PageReferences(SphinxPostTransform):
    """Turn the rewritten links into references to pages, or into their text."""

    default_priority = 5  # before MyST resolves its references (9)

    def run(self, **kwargs: object) -> None:
        for node in list(self.document.findall(addnodes.pending_xref)):
            target = node.get("reftarget", "")
            if node.get("reftype") != "myst":
                continue
            if target.startswith(PAGE):
                name, _, anchor = target.removeprefix(PAGE).partition("#")
                node["refdomain"], node["reftarget"] = "doc", name
                node["reftargetid"] = anchor or None
            elif target.startswith(ELSEWHERE):
                node.replace_self(node.children)


def setup(app: Sphinx) -> dict[str, object]:
    app.connect("source-read", on_source_read)
    app.connect("doctree-read", register_raw_anchors)
    app.add_post_transform(PageReferences)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
