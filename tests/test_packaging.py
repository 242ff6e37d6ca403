"""The package as a user installs it: a locked environment, a layered tree, a working wheel."""

from __future__ import annotations

import ast
import json
import os
import subprocess
import tomllib
from importlib import metadata
from pathlib import Path

import pytest
from packaging.requirements import Requirement

import vmwbc

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "vmwbc"

#: The tree's layers, lowest first: a module may import only from its own layer or below, and
#: within a layer of several subpackages only from its own subpackage.
LAYERS = [
    {"vmwbc.errors", "vmwbc.frames", "vmwbc.files", "vmwbc.package_data", "vmwbc.exports",
     "vmwbc.numerics", "vmwbc.checked_toml", "vmwbc.notebook_assets"},
    {"vmwbc.method"},
    {"vmwbc.model"},
    {"vmwbc.sim", "vmwbc.wbc"},
    {"vmwbc.runs"},
    {"vmwbc.views"},
    {"vmwbc.studies"},
    {"vmwbc.course"},
    {"vmwbc.cli", "vmwbc"},
]


def _locked() -> dict[str, str]:
    lines = (ROOT / "requirements.lock").read_text().splitlines()
    pins = [line.split("==") for line in lines if line and not line.startswith("#")]
    return {_normal(name): version for name, version in pins}


def _normal(name: str) -> str:
    """A distribution name as the lock and pip compare it (PEP 503, less the dots)."""
    return name.lower().replace("_", "-")


def test_the_lock_pins_every_package_of_this_environment() -> None:
    locked = _locked()
    for dist in metadata.distributions():
        name = _normal(dist.metadata["Name"])
        if name in ("vmwbc", "pip"):
            continue
        assert locked.get(name) == dist.version, (
            f"{name} {dist.version} is installed but the lock says {locked.get(name)}: "
            "run `python3 bootstrap.py lock` and re-record the notebooks")


def test_the_lock_satisfies_the_ranges_of_pyproject() -> None:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    locked = _locked()
    wanted = [*project["dependencies"],
              *(r for extra in project["optional-dependencies"].values() for r in extra)]
    for text in wanted:
        requirement = Requirement(text)
        version = locked.get(_normal(requirement.name))
        assert version is not None, f"{requirement.name} is not in requirements.lock"
        assert requirement.specifier.contains(version, prereleases=True), (
            f"requirements.lock pins {requirement.name}=={version}, outside {requirement}")


def _module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _layer(module: str) -> tuple[int, str]:
    """The layer of ``module`` and the unit (subpackage or top-level module) it belongs to."""
    for level, units in enumerate(LAYERS):
        for unit in sorted(units, key=len, reverse=True):
            if module == unit or (unit != "vmwbc" and module.startswith(unit + ".")):
                return level, unit
    raise AssertionError(f"{module} is in no layer of tests/test_packaging.py")


def _imports(path: Path) -> set[str]:
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("vmwbc"):
            found.add(node.module)
        elif isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names if alias.name.startswith("vmwbc")}
    return found


def test_imports_point_down_the_layers_only() -> None:
    upward = []
    for path in sorted(PACKAGE.rglob("*.py")):
        module = _module_name(path)
        level, unit = _layer(module)
        for target in _imports(path):
            if module == "vmwbc":
                continue  # the top-level package exports every layer's names
            target_level, target_unit = _layer(target)
            if target_level > level or (target_level == level and target_unit != unit
                                        and level > 0):
                upward.append(f"{module} imports {target}")
    assert not upward, "imports against the layers: " + "; ".join(upward)


def test_every_subpackage_is_in_the_wheel_list() -> None:
    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
                 ["packages"])
    found = {_module_name(path) for path in PACKAGE.rglob("__init__.py")}
    shipped = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
                  ["package-dir"])  # data/, the lessons, the course, docs/
    assert found | shipped == listed


def test_every_public_name_resolves() -> None:
    for name in vmwbc.__all__:
        assert getattr(vmwbc, name) is not None, name


def _environment() -> dict[str, str]:
    return {**os.environ, "MPLBACKEND": "Agg"}


def test_the_wheel_carries_its_data_and_imports_from_its_own_folder(installed) -> None:
    site = installed.site_packages()
    assert (site / "vmwbc" / "data" / "scenarios" / "balance_perturbation.toml").is_file()
    demonstrations = site / "vmwbc" / "data" / "scenarios"
    assert len(list(demonstrations.glob("constrained_configuration_demonstrated_*.csv"))) == 2
    assert not (demonstrations / "make_demonstrations.py").exists()  # the script stays out
    assert (site / "vmwbc" / "data" / "postures" / "standing.toml").is_file()
    assert not (site / "vmwbc" / "data" / "images").exists()  # the README's pictures stay out
    where = subprocess.run(
        [str(installed.python), "-c", "import vmwbc, vmwbc.data, vmwbc.lessons; "
         "print(vmwbc.__file__); print(vmwbc.data.__file__); print(vmwbc.lessons.__file__)"],
        cwd=installed.work, env=_environment(), check=True, capture_output=True, text=True)
    for line in where.stdout.split():
        assert Path(line).is_relative_to(site), f"{line} is not the installed copy"


def test_the_wheel_enables_its_jupyter_server_extension(installed) -> None:
    listed = subprocess.run(
        [str(installed.python), "-m", "jupyter_server", "extension", "list"],
        cwd=installed.work, env={**_environment(), "JUPYTER_CONFIG_DIR": str(installed.work)},
        capture_output=True, text=True, timeout=120)
    assert listed.returncode == 0, listed.stderr
    lines = (listed.stdout + listed.stderr).splitlines()
    assert any("vmwbc_jupyter" in line and "enabled" in line for line in lines), lines
    assert any("vmwbc_jupyter" in line and "OK" in line for line in lines), lines  # it loads


@pytest.mark.parametrize("name", ["balance_perturbation",
                                  "constrained_configuration_demonstrated"])  # its .csv files
def test_the_installed_command_runs_a_shipped_scenario_elsewhere(installed, name) -> None:
    site, elsewhere = installed.site_packages(), installed.work / f"elsewhere_{name}"
    elsewhere.mkdir()
    before = _files(site)
    run = subprocess.run(
        [str(installed.vmwbc), "run", name,
         "--weights", "variable", "--duration", "0.2", "--json", "out/run.json",
         "--rrd", "out/run.rrd"],
        cwd=elsewhere, env=_environment(), capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    metrics = json.loads((elsewhere / "out" / "run.json").read_text())
    assert metrics["scenario"] == name and metrics["status"] == "completed"
    assert (elsewhere / "out" / "run.rrd").stat().st_size > 0
    assert _files(site) == before  # the outputs went where the user asked, not into the package


def test_the_wheel_s_requirements_are_met_by_the_lock(installed) -> None:
    requires = subprocess.run(
        [str(installed.python), "-c", "from importlib.metadata import requires; "
         "print('\\n'.join(requires('vmwbc')))"],
        check=True, capture_output=True, text=True).stdout.splitlines()
    locked = _locked()
    for text in requires:
        requirement = Requirement(text)
        if requirement.marker is not None and not requirement.marker.evaluate({"extra": ""}):
            continue
        version = locked.get(_normal(requirement.name))
        assert version is not None and requirement.specifier.contains(version), text


def _files(folder: Path) -> set[Path]:
    return {path for path in folder.rglob("*") if "__pycache__" not in path.parts}


#: The page whose table maps the package (one row per folder, naming its modules).
PACKAGE_MAP = ROOT / "docs" / "package.md"


def test_the_package_map_names_every_module_and_folder() -> None:
    rows = [line for line in PACKAGE_MAP.read_text().splitlines() if line.startswith("| `")]
    for path in sorted(PACKAGE.rglob("*.py")):
        if path.name == "__init__.py" and path.parent == PACKAGE:
            continue
        relative = path.relative_to(PACKAGE)
        folder = f"`vmwbc/{relative.parts[0]}/`" if len(relative.parts) > 1 else None
        if folder is None:
            assert any(f"`vmwbc/{path.name}`" in row or f"`{path.name}`" in row.split("|")[1]
                       for row in rows), f"{relative} is not in {PACKAGE_MAP.name}'s table"
            continue
        row = next((row for row in rows if row.startswith(f"| {folder}")), None)
        assert row is not None, f"{folder} has no row in {PACKAGE_MAP.name}'s table"
        if path.name != "__init__.py" and relative.parts[1] != "tasks":
            if relative.parts[0] != "course":
                assert f"`{path.name}`" in row, f"{relative} is not named in its folder's row"
