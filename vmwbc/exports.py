"""A package's public names, each imported from its module only when first used (PEP 562).

``import vmwbc`` stays quick (the command line starts at once, a grader does not load PyBullet),
while ``from vmwbc import run_scenario`` or ``vmwbc.run_scenario`` finds the name in its module.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping, MutableMapping, Sequence


def lazy_exports(package: str, namespace: MutableMapping[str, object],
                 modules: Mapping[str, Sequence[str]],
                 ) -> tuple[Callable[[str], object], Callable[[], list[str]]]:
    """The ``__getattr__`` and ``__dir__`` of ``package`` that export ``modules``' names.

    Args:
        package: the package's ``__name__``.
        namespace: the package's ``globals()``, where a name is kept once imported.
        modules: module path relative to ``package`` → the public names it holds.
    """
    home = {name: f"{package}.{module}" for module, names in modules.items() for name in names}

    def __getattr__(name: str) -> object:  # noqa: N807 (PEP 562's name)
        if name not in home:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(home[name]), name)
        namespace[name] = value
        return value

    def __dir__() -> list[str]:  # noqa: N807
        return sorted({*namespace, *home})

    return __getattr__, __dir__
