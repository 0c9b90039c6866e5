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

#: The runs of the paper's time-history figures: (gait type, swimmer preset, ``phi0`` deg, period s).
#: Fig. 6: gaits 1-3 on the prototype; Fig. 9: gait 4 on the head-sphere swimmer, gait 5 on the
#: body-sphere one. The paper gives no period for Fig. 9 (its time axis is in units of ``T``): 8 s is
#: ours, and the net motion of a period does not depend on it.
FIG6_RUNS = ((1, "paper", 55.0, 4.0), (2, "paper", 65.0, 8.0), (3, "paper", 50.0, 8.0))
FIG9_RUNS = ((4, "sperm", 60.0, 8.0), (5, "chlamy", 80.0, 8.0))

#: Where each row of Table I is measured: a swimmer of exactly the symmetry class the gait type needs
#: (both symmetries for gaits 1-3, the axial one for gait 4, the front-back one for gait 5).
TABLE1_SWIMMERS = {1: "paper", 2: "paper", 3: "paper", 4: "sperm", 5: "chlamy"}

#: The amplitude ``phi0`` (deg) at which the loops of gaits 1-5 are drawn: the presets' defaults.
LOOP_AMPLITUDES = {1: 55.0, 2: 65.0, 3: 50.0, 4: 50.0, 5: 50.0}
