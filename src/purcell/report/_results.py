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
from .._history import Trajectory, trajectory
from .._motion import net_motion
from .._paths import ShapePath
from .._presets import swimmer_preset
from .._swimmer import Swimmer
from ..analysis._gait_structure import GaitStructure, gait_structures
from ..analysis._geometric import CurvatureMap, curvature_map
from ..analysis._perturbation import Perturbation, perturbation
from ..analysis._scaling import DEFAULT_AMPLITUDES, TABLE_I, ScalingResult, scaling
from ._paper import (
    LOOP_AMPLITUDES,
    PRINTED_DIGITS,
    TABLE1_SWIMMERS,
    TABLE2_EXPERIMENT,
    TABLE2_SETTINGS,
    TABLE2_SIMULATION,
)

__all__ = [
    "table2",
    "Fig15",
    "fig15",
    "first_clash_amplitude",
    "Loop",
    "loops",
    "Run",
    "runs",
    "ScalingRow",
    "table1",
    "CurvatureView",
    "curvature_views",
]

_COMPONENTS = ("x_over_l0", "y_over_l0", "theta")


def table2(*, backend: str | None = None) -> dict[str, dict]:
    """Table II's simulation rows recomputed, beside the paper's simulation and experiment rows.

    ``backend`` is that of :func:`purcell.net_motion`.

    Returns
    -------
    dict
        Per gait ``"1"``-``"4"``: ``swimmer``, ``gait``, ``phi0_deg``, ``ours`` (``x_over_l0``,
        ``y_over_l0``, ``theta`` rad), ``paper`` (as printed), ``agrees`` (per component: whether
        ``|ours|`` rounds to the printed magnitude at its 4 significant figures), and ``experiment``
        (mean, std) with ``sigmas``, how many of the experiment's standard deviations ``|ours|`` lies
        from its mean (the table prints magnitudes: gait 3's ``y`` is negative here).
    """
    out = {}
    for key, (name, number, phi0, _period) in TABLE2_SETTINGS.items():
        swimmer = swimmer_preset(name)
        m = net_motion(swimmer, gait_preset(number, math.radians(phi0)), backend=backend)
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
            "sigmas": {c: abs(abs(ours[c]) - experiment[c][0]) / experiment[c][1] for c in _COMPONENTS},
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
            "phi0_deg": np.round(np.degrees(self.phi0), 10).tolist(),  # 1.5, not 1.5000000000000002
            "x_over_l0": self.x_over_l0.tolist(),
            "clash_deg": None if self.clash is None else math.degrees(self.clash),
            "peak_deg": math.degrees(self.peak),
            "reversal_deg": None if self.reversal is None else math.degrees(self.reversal),
        }


def fig15(swimmer_name: str = "paper", *, points: int = 359, backend: str | None = None) -> Fig15:
    """The square gait's ``x / l0`` per period from 1 to 180 deg (``points`` amplitudes, 0.5 deg apart
    by default), its peak before the first link collision, and where its direction reverses
    (``backend``: that of :func:`purcell.amplitude_sweep`)."""
    swimmer = swimmer_preset(swimmer_name)
    clash = first_clash_amplitude(swimmer, 1)
    phi0 = np.radians(np.linspace(1.0, 180.0, points))
    _budget.progress(f"Fig. 15: the square gait at {points} amplitudes")
    x = amplitude_sweep(swimmer, 1, phi0, backend=backend)[:, 0] / swimmer.l0
    reachable = np.ones_like(phi0, dtype=bool) if clash is None else phi0 < clash
    k = int(np.argmax(np.where(reachable, x, -np.inf)))
    beyond = np.flatnonzero(x[k:] < 0)
    reversal = None
    if beyond.size:
        j = k + int(beyond[0])  # x changes sign between j - 1 and j: linear interpolation
        reversal = float(phi0[j - 1] - x[j - 1] * (phi0[j] - phi0[j - 1]) / (x[j] - x[j - 1]))
    paper = (phi0 >= math.radians(20) - 1e-12) & (phi0 <= math.radians(50) + 1e-12)
    return Fig15(phi0, x, paper, clash, float(phi0[k]), reversal)


@dataclass(frozen=True)
class Loop:
    """A preset gait and the reflection structure that makes it its type (the paper's Figs. 1b, 5, 8)."""

    number: int
    phi0_deg: float
    path: ShapePath
    structure: GaitStructure

    def record(self) -> dict:
        return {"gait": self.number, "phi0_deg": self.phi0_deg, **self.structure.as_dict()}


def loops() -> tuple[Loop, ...]:
    """Gaits 1-5 at their default amplitudes, each with its sub-path ``gamma1`` found by
    :func:`purcell.analysis.gait_structures` (of the gait's own type)."""
    out = []
    for number, degrees in LOOP_AMPLITUDES.items():
        path = gait_preset(number, math.radians(degrees))
        own = [s for s in gait_structures(path) if s.type == number]
        out.append(Loop(number, degrees, path, own[0]))
    return tuple(out)


@dataclass(frozen=True)
class Run:
    """One gait on one swimmer over one period, sampled in time (the paper's Figs. 6 and 9)."""

    number: int
    swimmer_name: str
    swimmer: Swimmer
    phi0_deg: float
    path: ShapePath
    trajectory: Trajectory

    def sphere_intrusion(self) -> tuple[float, float] | None:
        """Where an outer link passes into a sphere of the swimmer (the model neglects contact between
        bodies): the fraction of the period's samples at which one does, and the closest a link comes to
        a sphere's centre, over its radius; ``None`` for a swimmer without spheres."""
        if not self.swimmer.spheres:
            return None
        from .._geometry import outline

        t = self.trajectory
        o = outline(self.swimmer, t.shape, t.pose)
        s = np.linspace(0.0, 1.0, 101)[
            1:-1
        ]  # along each link, its ends left out (a joint may be on a sphere)
        closest = np.full(len(t.time), np.inf)
        for k in (1, 2):
            a, b = o.links[:, k, 0], o.links[:, k, 1]
            points = a[:, None, :] + (b - a)[:, None, :] * s[None, :, None]
            for j, r in enumerate(o.radii):
                d = np.linalg.norm(points - o.spheres[:, None, j, :], axis=-1).min(axis=1) / r
                closest = np.minimum(closest, d)
        return float(np.mean(closest < 1.0)), float(closest.min())

    def record(self) -> dict:
        net, l0 = self.trajectory.net, self.swimmer.l0
        return {
            "gait": self.number,
            "swimmer": self.swimmer_name,
            "phi0_deg": self.phi0_deg,
            "period_s": self.trajectory.period,
            "final": {"x_over_l0": net.x / l0, "y_over_l0": net.y / l0, "theta": net.theta},
        }


def runs(settings, *, samples: int = 200) -> tuple[Run, ...]:
    """``(gait, swimmer preset, phi0 deg, period s)`` each run over one period, ``samples`` steps."""
    out = []
    for number, name, degrees, period in settings:
        swimmer, path = swimmer_preset(name), gait_preset(number, math.radians(degrees))
        history = trajectory(swimmer, path, period=period, periods=1, samples=samples)
        out.append(Run(number, name, swimmer, degrees, path, history))
    return tuple(out)


@dataclass(frozen=True)
class ScalingRow:
    """One row of Table I: the orders measured over a sweep of ``phi0`` and those predicted by the
    expansion of the connection composed through the gait's reflection structure.

    In :meth:`record`, ``coefficient`` is ``c`` of the predicted ``c eps^p`` with ``eps`` in rad, ``x`` and
    ``y`` in units of ``l0``, ``theta`` in rad; ``table_i`` is the paper's order (``None``: cancels)."""

    number: int
    swimmer_name: str
    result: ScalingResult
    prediction: Perturbation

    def record(self) -> dict:
        out = {"swimmer": self.swimmer_name}
        for c in self.result.components:
            fit, lead = c.fit, self.prediction.leading[c.name]
            unit = 1.0 if c.name == "theta" else self.result.l0
            out[c.name] = {
                "measured": None if fit is None else fit.exponent,
                "measured_error": None if fit is None else _finite(fit.exponent_error),
                "points": None if fit is None else fit.points,
                "vanishes": c.vanishes,
                "predicted": None if lead is None else lead[0],
                "coefficient": None if lead is None else lead[1] / unit,
                "table_i": None
                if TABLE_I[self.number][c.name] is None
                else int(TABLE_I[self.number][c.name]),
            }
        return out


def _finite(value: float) -> float | None:
    return value if math.isfinite(value) else None


def table1(amplitudes=DEFAULT_AMPLITUDES) -> tuple[ScalingRow, ...]:
    """Table I measured and predicted: each gait type on a swimmer of exactly the symmetry class it
    needs (:data:`TABLE1_SWIMMERS`), over ``amplitudes`` (``phi0``, rad)."""
    out = []
    for number, name in TABLE1_SWIMMERS.items():
        swimmer = swimmer_preset(name)
        result = scaling(swimmer, number, amplitudes)
        out.append(ScalingRow(number, name, result, perturbation(swimmer, gait_preset(number, 1.0))))
    return tuple(out)


@dataclass(frozen=True)
class CurvatureView:
    """A swimmer's constraint-curvature maps and the gaits to draw over them."""

    swimmer_name: str
    curvature: CurvatureMap
    gaits: tuple[tuple[int, ShapePath], ...]


def curvature_views(runs_shown, *, points: int = 61) -> tuple[CurvatureView, ...]:
    """One view per swimmer of ``runs_shown`` (:class:`Run`), with that swimmer's gaits overlaid."""
    names = dict.fromkeys(r.swimmer_name for r in runs_shown)
    out = []
    for name in names:
        gaits = tuple((r.number, r.path) for r in runs_shown if r.swimmer_name == name)
        out.append(CurvatureView(name, curvature_map(swimmer_preset(name), points=points), gaits))
    return tuple(out)
