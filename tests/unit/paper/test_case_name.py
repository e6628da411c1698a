"""A custom vehicle is not called the paper case (issue 11, bug 3)."""

from __future__ import annotations

from dataclasses import asdict, replace

import matplotlib.pyplot as plt
import pytest

from quartercar.io import to_jsonable
from quartercar.paper import findings, report, study
from quartercar.parameters import case_name, is_paper_case, paper_case
from quartercar.plotting.figures import fig2_travel


@pytest.fixture(scope="module")
def custom_study():
    base = paper_case()
    params = replace(base, vehicle=replace(base.vehicle, k1=1.25 * base.vehicle.k1))
    return study.run_study(params, quick=True, variant_keys=("linear",))


def test_paper_case_is_recognised() -> None:
    base = paper_case()
    assert is_paper_case(base) and case_name(base) == "paper case"
    other = base.updated({"study.roads": ["D"]})  # roads are what a study varies
    assert is_paper_case(other)
    assert case_name(replace(base, vehicle=replace(base.vehicle, m1=600.0))) == "custom case"


def test_results_json_holds_the_custom_parameters(custom_study) -> None:
    data = report.results_json(custom_study)
    assert data["case"] == "custom case"
    assert data["parameters"]["vehicle"] == to_jsonable(asdict(custom_study.params.vehicle))
    assert set(data["parameters"]) == {"vehicle", "study"}
    assert data["parameters"]["study"]["roads"][0]["name"] == "B"
    weights = custom_study.study.weights
    assert data["qz_weights"] == {f"Qz_{n}": list(w) for n, w in enumerate(weights, start=1)}


def test_report_and_findings_do_not_call_it_the_paper_case(custom_study) -> None:
    md = report.report_markdown(custom_study)
    assert "Paper case" not in md and "Custom case" in md


def test_custom_case_is_not_compared_with_the_paper(custom_study) -> None:
    """The paper's findings are about the paper's car: on another car the
    report, results.json and the printed summary say the comparison does not apply."""
    assert findings.comparison(custom_study) == []
    assert report.results_json(custom_study)["comparison"] == []
    md = report.report_markdown(custom_study)
    section = md.split("## Comparison with the paper", 1)[1].split("\n## ", 1)[0]
    assert "custom case" in section and "agrees" not in section and "differs" not in section
    text = report.summary_text(custom_study, [])
    assert "comparison with the paper: not made: this is a custom case" in text
    assert "agrees:" not in text and "differs:" not in text


def test_figure_footer_names_the_case(custom_study) -> None:
    fig = fig2_travel(custom_study)
    texts = " ".join(t.get_text() for t in fig.texts)
    plt.close(fig)
    assert "custom case" in texts and "paper case" not in texts


def test_the_linear_variants_optima_have_no_friction(custom_study) -> None:
    """F_T is 0 for the linear model (not None), so every optimum renders."""
    for o in custom_study.optima["linear"]:
        assert o.friction == 0.0 and not o.has_friction
        assert o.to_dict()["has_friction"] is False
