"""Analysis of stored studies: the papers' tables and figures, statistics,
anytime performance and exports.

In a notebook::

    from mwt.analysis import gaps, summarize, paired_comparison
    df = gaps("dorzan2012")          # the runs with optimum and gap_pct per run
    table = summarize(df)            # per instance and setting, as in the papers
    paired_comparison(df)            # each setting against the best, per instance

:func:`write_report` renders everything into ``reports/<name>/``;
:func:`export` writes the run table, the traces and IOHprofiler files.
See docs/analysis.md.
"""

from mwt.analysis.anytime import ert_table, hitting_times
from mwt.analysis.export import export, run_table, trace_table, write_iohprofiler
from mwt.analysis.labels import add_setting, natural_key, setting_columns, setting_label
from mwt.analysis.plots import boxplot, convergence, ecdf_plot, sweep_plot
from mwt.analysis.report import apply_where, write_report
from mwt.analysis.stats import FriedmanResult, a12, friedman_test, holm, paired_comparison
from mwt.analysis.study import certified_optima, gaps, provenance, study_configs, study_plan
from mwt.analysis.summary import add_gaps, best_settings, share_table, summarize
from mwt.analysis.tables import ga_examples_table, reference_table, sweep_table

__all__ = [
    "FriedmanResult",
    "a12",
    "add_gaps",
    "add_setting",
    "apply_where",
    "best_settings",
    "boxplot",
    "certified_optima",
    "convergence",
    "ecdf_plot",
    "ert_table",
    "export",
    "friedman_test",
    "ga_examples_table",
    "gaps",
    "hitting_times",
    "holm",
    "natural_key",
    "paired_comparison",
    "provenance",
    "reference_table",
    "run_table",
    "setting_columns",
    "setting_label",
    "share_table",
    "study_configs",
    "study_plan",
    "summarize",
    "sweep_plot",
    "sweep_table",
    "trace_table",
    "write_iohprofiler",
    "write_report",
]
