# SPDX-License-Identifier: MIT
"""``python -m ussr`` is the ``ussr`` command."""

import sys

from .cli import main

sys.exit(main())
