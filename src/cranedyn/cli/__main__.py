"""``python -m cranedyn.cli COMMAND ...``: the same as ``cranedyn COMMAND ...``."""

import sys

from . import main

sys.exit(main())
