"""Per-period net motion of a tracked swimmer (the paper's Section VII; docs/model.md §9).

With ``q_k`` the pose at ``t_k = start + k T`` (interpolated at exactly that time), the motion of period
``k`` is ``A[k] = A(q_{k-1})^-1 A(q_k)``: the displacement and rotation in the body frame at the start
of the period, the quantity the simulation's net motion of one period is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._errors import DataError
from ._clean import Cleaned

__all__ = ["Period", "PeriodMotion", "per_period"]


@dataclass(frozen=True)
class Period:
    """Period ``k`` (from 1): ``x``, ``y`` (length unit of the pose), ``theta`` (rad), and whether it is
    used; ``None`` where its ends are hidden. ``reason`` says why a period is not used: ``"gap"`` (an
    unfilled gap touches it) or ``"edge"`` (it reaches into the ends of the take, where the smoothing
    window does not fit); ``None`` for a used one."""

    k: int
    start_s: float
    x: float | None
    y: float | None
    theta: float | None
    usable: bool
    reason: str | None = None

    def record(self) -> dict:
        return {
            "k": self.k,
            "start_s": self.start_s,
            "x": self.x,
            "y": self.y,
            "theta": self.theta,
            "usable": self.usable,
            "reason": self.reason,
        }


@dataclass(frozen=True)
class PeriodMotion:
    """Every whole period of the take from ``start``, and the mean and standard deviation (``ddof=1``)
    of ``x``, ``y``, ``theta`` over the usable ones."""

    period: float
    start: float
    periods: tuple[Period, ...]
    mean: dict[str, float]
    std: dict[str, float]

    @property
    def usable(self) -> tuple[Period, ...]:
        return tuple(p for p in self.periods if p.usable)

    def values(self) -> np.ndarray:
        """``(m, 3)`` motions of the usable periods."""
        return np.array([[p.x, p.y, p.theta] for p in self.usable], dtype=float)


def per_period(cleaned: Cleaned, period: float, start: float = 0.0) -> PeriodMotion:
    """The net motion of each whole period from ``start`` (s from the take's first frame).

    Raises
    ------
    DataError
        A period that is not positive or longer than the take, a start outside it, fewer than two whole
        usable periods.
    """
    t, pose = cleaned.time, cleaned.pose
    duration = float(t[-1])
    if not (math.isfinite(period) and period > 0):
        raise DataError(f"--period {period!r}: give a positive number of seconds")
    if not (math.isfinite(start) and 0.0 <= start < duration):
        raise DataError(f"--start {start:g} s is outside the take (0 to {duration:g} s)")
    count = int(math.floor((duration - start) / period + 1e-9))
    if count < 1:
        raise DataError(
            f"--period {period:g} s is longer than the take from --start {start:g} s "
            f"({duration - start:g} s): no whole period"
        )
    t_k = start + period * np.arange(count + 1)
    q = np.column_stack([_at(t, pose[:, c], t_k) for c in range(3)])
    periods = []
    for k in range(1, count + 1):
        # the samples from the last at or before t_{k-1} to the first at or after t_k
        lo = max(int(np.searchsorted(t, t_k[k - 1], side="right")) - 1, 0)
        hi = min(int(np.searchsorted(t, t_k[k] - 1e-9 * period, side="left")), len(t) - 1)
        missing = np.flatnonzero(~np.all(np.isfinite(pose[lo : hi + 1]), axis=1)) + lo
        motion = _relative(q[k - 1], q[k])
        known = bool(np.all(np.isfinite(motion)))
        values = [float(v) for v in motion] if known else [None, None, None]
        reason = None
        if len(missing) or not known:
            edge = cleaned.edge
            at_ends = (missing < edge) | (missing > len(t) - 1 - edge)
            reason = "edge" if len(missing) and np.all(at_ends) else "gap"
        periods.append(Period(k, float(t_k[k - 1]), *values, usable=reason is None, reason=reason))
    used = np.array([[p.x, p.y, p.theta] for p in periods if p.usable], dtype=float)
    if len(used) < 2:
        raise DataError(
            f"{len(used)} whole usable period{'s' if len(used) != 1 else ''} of {period:g} s from "
            f"--start {start:g} s in this take ({count} whole, {count - len(used)} of them touched by gaps "
            "or by the ends of the take, where the smoothing window does not fit): at least 2 are needed "
            "for a mean and a standard deviation"
        )
    names = ("x", "y", "theta")
    mean = {n: float(v) for n, v in zip(names, used.mean(axis=0))}
    std = {n: float(v) for n, v in zip(names, used.std(axis=0, ddof=1))}
    return PeriodMotion(float(period), float(start), tuple(periods), mean, std)


def _at(t: np.ndarray, v: np.ndarray, at: np.ndarray) -> np.ndarray:
    """``v`` interpolated linearly at ``at`` (NaN if a neighbouring sample is NaN)."""
    i = np.clip(np.searchsorted(t, at, side="right") - 1, 0, len(t) - 2)
    w = (at - t[i]) / (t[i + 1] - t[i])
    exact = np.isclose(w, 0.0, atol=1e-9)  # on a sample: its value alone (a NaN neighbour does not matter)
    out = v[i] + w * (v[i + 1] - v[i])
    return np.where(exact, v[i], out)


def _relative(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``A(a)^-1 A(b)`` as ``(x, y, theta)``: ``b`` seen from ``a``'s body frame."""
    if not np.all(np.isfinite(a)):
        return np.full(3, np.nan)
    c, s = math.cos(a[2]), math.sin(a[2])
    dx, dy = b[0] - a[0], b[1] - a[1]
    return np.array([c * dx + s * dy, -s * dx + c * dy, b[2] - a[2]])
