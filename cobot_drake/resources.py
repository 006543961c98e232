"""Model files and a Drake Parser that works offline.

Drake's default package map registers the remote ``drake_models`` package. When package-map
networking is disabled (``DRAKE_ALLOW_NETWORK`` set without ``package_map``, as in our CI) and the
download cache lacks it, merely constructing a ``Parser`` raises. This project never uses
``drake_models``: every model is our own, under ``package://cobot_drake/``. So, only while a Parser
is constructed and only under that policy, Drake's cache is pointed at a private directory
holding an empty placeholder for ``drake_models``; the user's own cache is never touched, and a
``package://drake_models/...`` URL still fails (file not found), as a blocked download should.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
from pathlib import Path

from .collab.config import shipped_models_dir


def _package_map_networking_allowed() -> bool:
    policy = os.environ.get("DRAKE_ALLOW_NETWORK")
    if policy is None:
        return True
    return "package_map" in policy.split(":")


@contextlib.contextmanager
def _offline_drake_models():
    if _package_map_networking_allowed():
        yield
        return
    import pydrake
    spec_file = Path(pydrake.__file__).parent / "share" / "drake" / "multibody" / "parsing" / "drake_models.json"
    spec = json.loads(spec_file.read_text())
    base = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "cobot_drake" / "offline-drake-cache"
    placeholder = base / "drake" / "package_map" / (
        f"{spec['sha256']}-{hashlib.sha256(spec.get('strip_prefix', '').encode()).hexdigest()}")
    placeholder.mkdir(parents=True, exist_ok=True)
    saved = {k: os.environ.get(k) for k in ("XDG_CACHE_HOME", "TEST_TMPDIR")}
    os.environ["XDG_CACHE_HOME"] = str(base)
    os.environ.pop("TEST_TMPDIR", None)
    try:
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def make_parser(plant):
    """A Parser for ``plant`` that resolves ``package://cobot_drake/`` to the shipped models."""
    from pydrake.multibody.parsing import Parser
    with _offline_drake_models():
        parser = Parser(plant)
    parser.package_map().AddPackageXml(str(shipped_models_dir() / "package.xml"))
    return parser


def add_shipped_model(parser, name: str) -> list:
    """The models of the shipped file ``name`` (an SDFormat file of ``models/``) added by
    ``parser``: their model instances. The file's text is parsed as a string: pydrake 1.58 spends
    about 45 ms on each SDFormat file it loads by name, whatever its size, and 2 ms on the same
    text, so a station is built about 0.09 s sooner. A shipped model therefore names every file
    it refers to by ``package://cobot_drake/`` (``tests/test_resources.py`` checks it); an error
    names the file."""
    path = shipped_models_dir() / name
    try:
        return parser.AddModelsFromString(path.read_text(), "sdf")
    except RuntimeError as exc:
        raise RuntimeError(f"{path}: {exc}") from None
