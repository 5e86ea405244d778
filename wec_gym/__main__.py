"""``python -m wec_gym ...`` is the ``wec-gym ...`` command."""

import sys

from wec_gym.cli import main

sys.exit(main())
