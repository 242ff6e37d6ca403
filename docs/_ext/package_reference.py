"""The ``package-reference`` directive: a package's API reference, found by walking it.

``{package-reference} vmwbc`` writes, for the package and each of its subpackages, a section with
the subpackage's docstring and a table of its public names (its ``__all__``), then a section per
module with the module's docstring and its documented members (autodoc). Nothing lists the
modules by hand: a module moved, split or renamed appears where it now is at the next build.

Each object is documented once, in the module that defines it; the subpackages' tables link to
it there (a name documented twice would make Sphinx's cross-references ambiguous).
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import re
from types import ModuleType

from docutils import nodes
from docutils.parsers.rst import Parser
from docutils.utils import new_document
from sphinx.application import Sphinx
from sphinx.pycode import ModuleAnalyzer
from sphinx.util.docutils import SphinxDirective

UNDERLINES = "=-~^"
"""The rST underlines of a page's levels: a subpackage, its modules, a subpackage's own
subpackage, its modules."""


def modules_of(package: ModuleType) -> list[ModuleType]:
    """Every module and subpackage under ``package``, imported, in the order of their names."""
    found = [importlib.import_module(info.name) for info in
             pkgutil.walk_packages(package.__path__, prefix=f"{package.__name__}.")]
    return sorted(found, key=lambda module: module.__name__)


def is_package(module: ModuleType) -> bool:
    return hasattr(module, "__path__")


def data_flow_order(package: ModuleType, subpackages: list[ModuleType]) -> list[ModuleType]:
    """The subpackages in the order the package's docstring names them (the data flow), others
    after them by name."""
    doc = package.__doc__ or ""
    named = re.findall(r":mod:`~?([\w.]+)`", doc)

    def rank(module: ModuleType) -> tuple[int, str]:
        name = module.__name__
        return (named.index(name) if name in named else len(named), name)

    return sorted(subpackages, key=rank)


def home(package: ModuleType, name: str, modules: list[ModuleType]) -> tuple[str, str]:
    """Where ``package.name`` is documented (the module that defines it), and its summary: the
    first paragraph of its docstring, or of the ``#:`` comment above a constant."""
    value = getattr(package, name)
    if inspect.ismodule(value):  # a function named as its module, which an import has shadowed
        value = getattr(value, name)
    if inspect.isclass(value) or inspect.isfunction(value):
        full, doc = f"{value.__module__}.{value.__qualname__}", inspect.getdoc(value) or ""
    else:
        holders = [module.__name__ for module in modules if not is_package(module)
                   and module.__name__.startswith(f"{package.__name__}.")
                   and vars(module).get(name) is value]
        where = holders[0] if holders else package.__name__
        full = f"{where}.{name}"
        doc = "\n".join(ModuleAnalyzer.for_module(where).find_attr_docs().get(("", name), []))
    return full, " ".join(doc.strip().split("\n\n")[0].split())


def heading(text: str, level: int) -> list[str]:
    return [text, UNDERLINES[level] * len(text), ""]


def package_lines(package: ModuleType, level: int, modules: list[ModuleType],
                  root: bool = False) -> list[str]:
    """The rST of a package's section: its docstring, its public names, then its modules.

    The root package's own modules come under it, its subpackages beside it (at its level);
    a subpackage's subpackages come inside it.
    """
    lines = [*heading(package.__name__, level), f".. automodule:: {package.__name__}", ""]
    public = getattr(package, "__all__", [])
    if public and not root:  # the root's names are its subpackages' names again
        lines += [".. rubric:: Public names", "", ".. list-table::", "   :widths: 35 65", ""]
        for name in public:
            full, summary = home(package, name, modules)
            lines += [f"   * - :py:obj:`~{full}`", f"     - {summary}"]
        lines.append("")
    inside = [module for module in modules
              if module.__name__.rpartition(".")[0] == package.__name__]
    for module in inside:
        if not is_package(module):
            lines += [*heading(module.__name__, level + 1),
                      f".. automodule:: {module.__name__}", "   :members:", ""]
    children = [module for module in inside if is_package(module)]
    for child in data_flow_order(package, children):
        lines += package_lines(child, level if root else level + 1, modules)
    return lines


class PackageReference(SphinxDirective):
    """``{package-reference} PACKAGE``: the API reference of PACKAGE and everything under it."""

    required_arguments = 1

    def run(self) -> list[nodes.Node]:
        package = importlib.import_module(self.arguments[0])
        modules = modules_of(package)
        for module in modules:
            if module.__file__:
                self.env.note_dependency(module.__file__)
        # The sections are reStructuredText (autodoc writes rST), whatever the page's markup:
        # parsed into a document of their own, as MyST's eval-rst does, then moved here.
        document = self.state.document
        sections = new_document(document["source"], document.settings)
        sections.reporter = document.reporter
        Parser().parse("\n".join(package_lines(package, 0, modules, root=True)), sections)
        return sections.children


def setup(app: Sphinx) -> dict[str, object]:
    app.setup_extension("sphinx.ext.autodoc")
    app.add_directive("package-reference", PackageReference)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
