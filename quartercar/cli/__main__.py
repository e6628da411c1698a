"""``python -m quartercar.cli``."""

import sys

from quartercar.cli.app import main

sys.exit(main())
