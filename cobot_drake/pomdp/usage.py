"""Command-line misuse, for every command of the project: reported in one line, exit code 2."""

from __future__ import annotations

import argparse


class UsageError(Exception):
    """Bad command-line input: reported in one line, exit code 2."""


class Parser(argparse.ArgumentParser):
    """An argument parser whose errors are :class:`UsageError` (one line), not argparse's exit."""

    def error(self, message):
        raise UsageError(f"{self.prog}: {message}")
