"""The ``quartercar`` command-line tool: a thin layer over the Python API."""

from quartercar.cli.app import main

__all__ = ["main"]
