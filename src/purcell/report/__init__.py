"""The paper's simulation results, recomputed with the public API, beside what the paper states.

A first part of ``purcell reproduce`` (docs/model.md §8-9): :func:`table2` (Table II's simulation
rows, with the experiment's for comparison) and :func:`fig15` (the square gait's forward motion
against its amplitude, up to the first link collision). The report, its figures and the command come
next.
"""

from ._paper import TABLE2_EXPERIMENT, TABLE2_SETTINGS, TABLE2_SIMULATION
from ._results import Fig15, fig15, first_clash_amplitude, table2

__all__ = [
    "TABLE2_EXPERIMENT",
    "TABLE2_SETTINGS",
    "TABLE2_SIMULATION",
    "Fig15",
    "fig15",
    "first_clash_amplitude",
    "table2",
]
