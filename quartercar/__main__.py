"""``python -m quartercar``: the ``quartercar`` command (:func:`quartercar.cli.main`).

The same entry point as the console script, exit status included;
``python -m quartercar.cli`` runs this module.
"""

import sys

from quartercar.cli import main

if __name__ == "__main__":
    sys.exit(main())
