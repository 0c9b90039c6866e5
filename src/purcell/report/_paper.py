"""What the paper states, as data: Table II's simulation and experiment rows (docs/model.md §8-9).

These are published numbers, for comparison only: nothing in purcell computes with them.
"""

from __future__ import annotations

#: The settings of Table II's columns: swimmer preset, gait type, ``phi0`` (deg), period of the
#: experiment (s).
TABLE2_SETTINGS = {
    "1": ("paper", 1, 55.0, 16.0),
    "2": ("paper", 2, 65.0, 32.0),
    "3": ("paper", 3, 50.0, 32.0),
    "4": ("asymmetric", 4, 50.0, 32.0),
}

#: Table II, simulation rows: ``x_f / l0``, ``y_f / l0``, ``theta_f`` (rad), as printed.
TABLE2_SIMULATION = {
    "1": {"x_over_l0": 0.2686, "y_over_l0": 0.0, "theta": 0.0},
    "2": {"x_over_l0": 0.0, "y_over_l0": 0.04866, "theta": 0.0},
    "3": {"x_over_l0": 8.721e-5, "y_over_l0": 0.002503, "theta": 0.06966},
    "4": {"x_over_l0": 0.0606, "y_over_l0": 1.793e-4, "theta": 0.0},
}

#: Table II, experiment rows: (mean, standard deviation) over the recorded periods.
TABLE2_EXPERIMENT = {
    "1": {"x_over_l0": (0.1263, 0.0061), "y_over_l0": (0.0084, 0.0016), "theta": (0.00063, 0.0041)},
    "2": {"x_over_l0": (0.0075, 0.0037), "y_over_l0": (0.0325, 0.0030), "theta": (0.0018, 0.0027)},
    "3": {"x_over_l0": (0.0034, 0.0019), "y_over_l0": (0.0192, 0.0043), "theta": (0.0306, 0.0038)},
    "4": {"x_over_l0": (0.0827, 0.0113), "y_over_l0": (0.00055, 0.0061), "theta": (0.0012, 0.0026)},
}

#: The digits Table II prints for each simulated value (4 significant figures).
PRINTED_DIGITS = 4
