"""report.md says that Qz depends on the speeds studied together (issue 11, bug 4)."""

from __future__ import annotations

from dataclasses import replace

from quartercar.paper import report, study
from quartercar.parameters import paper_case


def test_report_explains_the_qz_shift_over_the_speeds() -> None:
    base = paper_case()
    params = replace(base, study=replace(base.study, speeds_kmh=(30.0, 90.0)))
    ps = study.run_study(params, quick=True, variant_keys=("linear",))
    md = " ".join(report.report_markdown(ps).split())
    assert "all the speeds of this study (30, 90 km/h" in md
