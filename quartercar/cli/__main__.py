"""``python -m quartercar.cli``: the same as ``python -m quartercar``.

Runs :mod:`quartercar.__main__`, the one entry-point module.
"""

import runpy

runpy.run_module("quartercar", run_name="__main__")
