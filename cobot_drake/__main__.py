"""``python -m cobot_drake``: the ``cobot-drake`` command."""

import sys

from .cli import main

sys.exit(main())
