"""The paper's simulation results, recomputed with the public API, beside what the paper states.

:func:`reproduce` (``purcell reproduce``) writes them all into one folder: a reproduction note
(``report.md`` and a self-contained ``report.html``), figures (PNG and PDF), animations (GIF) and
``results.json`` (docs/records.md, "The reproduction folder"). The pieces are public too, for a reader
who wants one result in a notebook: :func:`table2` (Table II), :func:`table1` (Table I, measured and
predicted), :func:`fig15` (the square gait against its amplitude, up to the first link collision),
:func:`runs` (the time histories of Figs. 6 and 9), :func:`loops` (the five gait types with their
sub-paths), :func:`curvature_views`; each returns plain values, and :mod:`purcell.report._figures` draws
them with :mod:`purcell.plot`. The paper's own numbers are data here (``TABLE2_*``), for comparison only.
"""

from ._paper import FIG6_RUNS, FIG9_RUNS, TABLE2_EXPERIMENT, TABLE2_SETTINGS, TABLE2_SIMULATION
from ._reproduce import RESULTS, Reproduction, reproduce
from ._results import (
    CurvatureView,
    Fig15,
    Loop,
    Run,
    ScalingRow,
    curvature_views,
    fig15,
    first_clash_amplitude,
    loops,
    runs,
    table1,
    table2,
)

__all__ = [
    "FIG6_RUNS",
    "FIG9_RUNS",
    "RESULTS",
    "TABLE2_EXPERIMENT",
    "TABLE2_SETTINGS",
    "TABLE2_SIMULATION",
    "CurvatureView",
    "Fig15",
    "Loop",
    "Reproduction",
    "Run",
    "ScalingRow",
    "curvature_views",
    "fig15",
    "first_clash_amplitude",
    "loops",
    "reproduce",
    "runs",
    "table1",
    "table2",
]
