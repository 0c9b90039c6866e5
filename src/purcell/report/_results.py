"""The paper's simulation results, computed by the package's public API (docs/model.md §8-9).

Each function returns plain values (JSON-ready dicts and arrays) for the report, its figures and
``results.json``; nothing here draws.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import _budget
from .._batch import amplitude_sweep
from .._gait_types import gait_preset
from .._geometry import find_clash
from .._motion import net_motion
from .._presets import swimmer_preset
from ._paper import PRINTED_DIGITS, TABLE2_EXPERIMENT, TABLE2_SETTINGS, TABLE2_SIMULATION

__all__ = ["table2", "Fig15", "fig15", "first_clash_amplitude"]

_COMPONENTS = ("x_over_l0", "y_over_l0", "theta")


def table2() -> dict[str, dict]:
    """Table II's simulation rows recomputed, beside the paper's simulation and experiment rows.

    Returns
    -------
    dict
        Per gait ``"1"``-``"4"``: ``swimmer``, ``gait``, ``phi0_deg``, ``ours`` (``x_over_l0``,
        ``y_over_l0``, ``theta`` rad), ``paper`` (as printed), ``agrees`` (per component: whether
        ``|ours|`` rounds to the printed magnitude at its 4 significant figures), and ``experiment``
        (mean, std) with ``sigmas``, how many of the experiment's standard deviations ours lies away.
    """
    out = {}
    for key, (name, number, phi0, _period) in TABLE2_SETTINGS.items():
        swimmer = swimmer_preset(name)
        m = net_motion(swimmer, gait_preset(number, math.radians(phi0)))
        ours = {"x_over_l0": m.x / swimmer.l0, "y_over_l0": m.y / swimmer.l0, "theta": m.theta}
        paper = TABLE2_SIMULATION[key]
        experiment = TABLE2_EXPERIMENT[key]
        out[key] = {
            "swimmer": name,
            "gait": number,
            "phi0_deg": phi0,
            "ours": ours,
            "paper": paper,
            "agrees": {c: _agrees(ours[c], paper[c]) for c in _COMPONENTS},
            "experiment": {c: list(experiment[c]) for c in _COMPONENTS},
            "sigmas": {c: abs(ours[c] - experiment[c][0]) / experiment[c][1] for c in _COMPONENTS},
        }
    return out


def _agrees(ours: float, printed: float) -> bool:
    """``|ours|`` shown as the table shows it: 4 significant figures (an exact zero as zero, to 1e-12)."""
    if printed == 0.0:
        return abs(ours) < 1e-12
    return float(f"{abs(ours):.{PRINTED_DIGITS}g}") == abs(printed)


def first_clash_amplitude(swimmer, gait_number: int = 1, *, tolerance: float = 1e-6) -> float | None:
    """The smallest ``phi0`` (rad, up to pi) at which preset gait ``gait_number`` makes the links clash,
    by bisection on whether :func:`purcell.find_clash` finds one; ``None`` if none does up to pi."""

    def clashes(a: float) -> bool:
        return find_clash(swimmer, gait_preset(gait_number, a)) is not None

    low, high = 1e-3, math.pi
    if not clashes(high):
        return None
    while high - low > tolerance:
        mid = 0.5 * (low + high)
        low, high = (low, mid) if clashes(mid) else (mid, high)
    return high


@dataclass(frozen=True)
class Fig15:
    """Net forward motion per period of the square gait against its amplitude (the paper's Fig. 15).

    The sweep runs from 1 to 180 deg; beyond the first link collision (``clash``) the links would
    pass through one another, so that part is the model's, not a motion the robot can make.

    Attributes
    ----------
    phi0 : ndarray
        Amplitudes, rad.
    x_over_l0 : ndarray
    paper_range : ndarray of bool
        Where ``phi0`` is within the paper's 20-50 deg.
    clash : float or None
        The first amplitude at which the links clash.
    peak : float
        The amplitude of the largest forward motion before the clash.
    reversal : float or None
        The first amplitude beyond the peak at which the motion changes sign (backwards), if any.
    """

    phi0: np.ndarray
    x_over_l0: np.ndarray
    paper_range: np.ndarray
    clash: float | None
    peak: float
    reversal: float | None

    @property
    def reachable(self) -> np.ndarray:
        """Where the links do not clash (below the first collision)."""
        return np.ones_like(self.phi0, dtype=bool) if self.clash is None else self.phi0 < self.clash

    def record(self) -> dict:
        return {
            "phi0_deg": np.degrees(self.phi0).tolist(),
            "x_over_l0": self.x_over_l0.tolist(),
            "clash_deg": None if self.clash is None else math.degrees(self.clash),
            "peak_deg": math.degrees(self.peak),
            "reversal_deg": None if self.reversal is None else math.degrees(self.reversal),
        }


def fig15(swimmer_name: str = "paper", *, points: int = 359) -> Fig15:
    """The square gait's ``x / l0`` per period from 1 to 180 deg (``points`` amplitudes, 0.5 deg apart
    by default), its peak before the first link collision, and where its direction reverses."""
    swimmer = swimmer_preset(swimmer_name)
    clash = first_clash_amplitude(swimmer, 1)
    phi0 = np.linspace(math.radians(1.0), math.pi, points)
    _budget.progress(f"Fig. 15: the square gait at {points} amplitudes")
    x = amplitude_sweep(swimmer, 1, phi0)[:, 0] / swimmer.l0
    reachable = np.ones_like(phi0, dtype=bool) if clash is None else phi0 < clash
    k = int(np.argmax(np.where(reachable, x, -np.inf)))
    beyond = np.flatnonzero(x[k:] < 0)
    reversal = None
    if beyond.size:
        j = k + int(beyond[0])  # x changes sign between j - 1 and j: linear interpolation
        reversal = float(phi0[j - 1] - x[j - 1] * (phi0[j] - phi0[j - 1]) / (x[j] - x[j - 1]))
    paper = (phi0 >= math.radians(20) - 1e-12) & (phi0 <= math.radians(50) + 1e-12)
    return Fig15(phi0, x, paper, clash, float(phi0[k]), reversal)
