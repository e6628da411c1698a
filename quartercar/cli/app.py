"""Entry point of the ``quartercar`` console script: dispatch, exit codes and
the signal policy.
"""

from __future__ import annotations

import signal
import sys
from collections.abc import Sequence

from quartercar.cli.args import build_parser
from quartercar.cli.commands import cmd_optimize, cmd_paper, cmd_simulate, cmd_sweep
from quartercar.cli.design_command import cmd_design
from quartercar.cli.design_commands import (
    cmd_asymmetric,
    cmd_confidence,
    cmd_friction,
    cmd_pareto,
    cmd_sensitivity,
)
from quartercar.errors import QuartercarError
from quartercar.io import Terminated, _on_sigterm

_COMMANDS = {
    "sweep": cmd_sweep,
    "optimize": cmd_optimize,
    "simulate": cmd_simulate,
    "sensitivity": cmd_sensitivity,
    "friction": cmd_friction,
    "pareto": cmd_pareto,
    "confidence": cmd_confidence,
    "asymmetric": cmd_asymmetric,
    "design": cmd_design,
    "paper": cmd_paper,
}


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``quartercar`` console script."""
    parser = build_parser()
    args = parser.parse_args(argv)
    previous = signal.getsignal(signal.SIGTERM)
    try:
        signal.signal(signal.SIGTERM, _on_sigterm)
    except ValueError:  # not the main thread: leave signals alone
        previous = None
    try:
        return _COMMANDS[args.command](args)
    except QuartercarError as exc:
        sys.stderr.write(f"quartercar: error: {exc}\n")
        return 2
    except Terminated:
        sys.stderr.write("quartercar: terminated; no partial output was written\n")
        return 143
    except KeyboardInterrupt:
        sys.stderr.write("quartercar: interrupted; no partial output was written\n")
        return 130
    except Exception as exc:  # an internal error: short message unless --debug
        if getattr(args, "debug", False):
            raise
        sys.stderr.write(
            f"quartercar: internal error: {type(exc).__name__}: {exc} "
            "(run again with --debug for the traceback)\n"
        )
        return 1
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
