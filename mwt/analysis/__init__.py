"""Analysis of stored studies: summary tables, paper-style tables and figures.

``mwt.load_runs(name)`` gives the DataFrame; :func:`summarize` aggregates it
per instance and setting (average, median, best, std, gap to the certified
optimum when known); :func:`paired_comparison` and :func:`friedman_test`
test differences; :func:`write_report` renders tables and figures into
``reports/<name>/``.
"""

from mwt.analysis.labels import add_setting, setting_columns, setting_label
from mwt.analysis.plots import boxplot, convergence
from mwt.analysis.report import write_report
from mwt.analysis.stats import FriedmanResult, a12, friedman_test, paired_comparison
from mwt.analysis.summary import best_settings, summarize

__all__ = [
    "FriedmanResult",
    "a12",
    "add_setting",
    "best_settings",
    "boxplot",
    "convergence",
    "friedman_test",
    "paired_comparison",
    "setting_columns",
    "setting_label",
    "summarize",
    "write_report",
]
