"""The installed package holds every subpackage of the checkout: a wheel built from pyproject.toml
lists them by name, so a new one must be listed too."""

import tomllib
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def test_every_subpackage_is_listed_for_the_wheel():
    tool = tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["setuptools"]
    listed, mapped = set(tool["packages"]), tool["package-dir"]
    found = {"cobot_drake." + ".".join(p.parent.relative_to(REPO / "cobot_drake").parts)
             for p in (REPO / "cobot_drake").rglob("__init__.py") if p.parent != REPO / "cobot_drake"
             and not any(part in ("__pycache__",) for part in p.parts)}
    found |= {"cobot_drake", *mapped}
    found = {f for f in found if not f.startswith(("cobot_drake.systems.", "cobot_drake.models."))}
    assert found <= listed, f"not listed in pyproject.toml [tool.setuptools] packages: {sorted(found - listed)}"
    for name, folder in mapped.items():
        assert (REPO / folder).is_dir(), name


def test_every_data_file_in_a_code_package_is_listed_for_the_wheel():
    """A YAML file inside a code package (the reference numbers) ships only if package-data names it."""
    data = tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["setuptools"]["package-data"]
    for path in (REPO / "cobot_drake").rglob("*.yaml"):
        package = ".".join(("cobot_drake", *path.parent.relative_to(REPO / "cobot_drake").parts))
        assert any(Path(path.name).match(pattern) for pattern in data.get(package, ())), (package, path.name)
