"""The paper's study (Lozia & Zdanowicz 2016, sections 7-8, figures 2-5): the
runs, the findings set beside the paper's, and the report files."""

from quartercar.paper.findings import Finding, comparison
from quartercar.paper.report import OUTPUTS, run, write_outputs
from quartercar.paper.study import PaperStudy, run_study

__all__ = ["OUTPUTS", "Finding", "PaperStudy", "comparison", "run", "run_study", "write_outputs"]
