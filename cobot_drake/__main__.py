"""``python -m cobot_drake``: the ``cobot-drake`` command."""

import sys

from .cli import command

sys.exit(command())
