"""``quartercar classify PROFILE``: ISO 8608 class, PSD fit and IRI of a measured profile."""

from __future__ import annotations

import argparse

from quartercar.cli.output import _publish


def cmd_classify(args: argparse.Namespace) -> int:
    """``quartercar classify``: read, classify, print, and optionally write files."""
    from quartercar.parameters.provenance import file_provenance
    from quartercar.road.classify import classify
    from quartercar.road.readers import read_profile_data

    result = classify(read_profile_data(args.profile, args.height_unit))
    return _publish(args, result, "classify", file_provenance(args.profile))
