#!/usr/bin/env python
"""The checkout's entry point: the same command as ``cobot-drake`` and ``python -m cobot_drake``."""

import sys

from cobot_drake.cli import command

if __name__ == "__main__":
    sys.exit(command())
