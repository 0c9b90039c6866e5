"""The robot side: joint-angle commands for a robot's servos, and the flow regime of an experiment.

:func:`joint_commands` samples a gait in time under its own time law (``purcell export-gait``), with
:func:`peak_joint_speed` to hold it against a servo's speed limit; :func:`reynolds` computes the
Reynolds number of an experiment from quantities written with their units (``purcell regime``), to
say whether purcell's Stokes-flow model applies to it (docs/model.md §9).
"""

from ._commands import (
    JointCommands,
    command_rows,
    joint_commands,
    peak_joint_speed,
    piece_joint_speeds,
    velocity_jumps,
    whole_samples,
)
from ._regime import (
    KINDS,
    STOKES_LIMIT,
    UNITS,
    WATER_DENSITY,
    Regime,
    parse_quantity,
    read_quantity,
    reynolds,
)

__all__ = [
    "JointCommands",
    "joint_commands",
    "command_rows",
    "peak_joint_speed",
    "piece_joint_speeds",
    "velocity_jumps",
    "whole_samples",
    "Regime",
    "reynolds",
    "parse_quantity",
    "read_quantity",
    "UNITS",
    "KINDS",
    "STOKES_LIMIT",
    "WATER_DENSITY",
]
