"""Command-line misuse, for every command of the project: reported in one line, exit code 2."""

from __future__ import annotations

import argparse
from pathlib import Path


class UsageError(Exception):
    """Bad command-line input: reported in one line, exit code 2."""


class Parser(argparse.ArgumentParser):
    """An argument parser whose errors are :class:`UsageError` (one line), not argparse's exit."""

    def error(self, message):
        raise UsageError(f"{self.prog}: {message}")


def check_writable(path, make_folder: bool = False) -> None:
    """That ``path`` can be written, checked before long work whose result goes there (an existing
    file is left as it was; with ``make_folder`` its folder is made first); else the OSError."""
    path = Path(path)
    if make_folder:
        path.parent.mkdir(parents=True, exist_ok=True)
    existed = path.exists()
    with path.open("a"):
        pass
    if not existed:
        path.unlink()
