"""``python -m cobot_drake.pomdp``: the solver's command."""

import sys

from ..process_exit import skip_final_collection
from .cli import main

skip_final_collection()
sys.exit(main())
