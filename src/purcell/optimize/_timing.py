"""The best time law of a closed Fourier gait, written as a gait of Fourier arcs, and its gait file.

The best-timed efficiency of :func:`purcell.optimize.efficiency`, ``c_t L d^2 / Lambda^2``, assumes the
loop is run at constant dissipated power (constant metric speed ``sqrt(phi'^T M phi')``). A gait of
:class:`purcell.ShapePath` runs each piece at uniform parameter speed for its share
``duration_k / sum(durations)`` of the period, so that law is represented by cutting the loop into
``M`` arcs ``[t_k, t_(k+1)]`` of equal parameter span and timing each one. At uniform speed within arc
``k``, taking ``tau_k`` of the period ``T``, the energy dissipated is ``D_k / tau_k`` with

    D_k = int_0^1 (dphi/ds)^T M(phi) (dphi/ds) ds = (t_(k+1) - t_k) int_(t_k)^(t_(k+1)) phi'^T M phi' dt,

(``phi' = dphi/dt``, ``s`` the arc's own parameter: what :meth:`purcell._motion.Resolved.energy`
divides by each piece's time). Minimising ``sum_k D_k / tau_k`` under ``sum_k tau_k = T`` gives
``tau_k`` proportional to ``sqrt(D_k)`` and the energy ``(sum_k sqrt(D_k))^2 / T``. By Cauchy-Schwarz on
each arc, ``sqrt(D_k) >= int_arc sqrt(phi'^T M phi') dt``, so the energy is at least ``Lambda^2 / T``
and tends to it as ``M`` grows, with a relative excess of order ``M^-2`` (the variation of the metric
speed within an arc). The net motion is that of the loop itself: the time law does not change it.

:func:`pieces_gait_text` writes any path as a ``kind = "pieces"`` gait file that reads back
(:func:`purcell.load_gait`) to the same pieces, every number at full precision.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable

import numpy as np

from .. import _budget
from .._config import _MAX_FILE
from .._errors import GaitError
from .._hydrodynamics import dissipation_metric
from .._paths import ShapePath
from .._pieces import Edge, FourierArc
from .._sampling import sample_pieces
from .._swimmer import Swimmer
from .._validate import whole

__all__ = ["MAX_SAMPLES_PER_ARC", "MAX_METRIC_SHAPES", "best_timed", "pieces_gait_text"]

#: Most Gauss-Legendre points per arc (or per sub-panel of an arc of many harmonics).
MAX_SAMPLES_PER_ARC = 1024
#: Most shapes the dissipation metric is evaluated at to time one gait (~20 us each for three links in
#: numpy: ~20 s at the limit; 64 arcs of 16 points are 1024).
MAX_METRIC_SHAPES = 1_000_000


def _series_arcs(path: ShapePath) -> tuple[FourierArc, ...]:
    """The arcs of ``path``, checked to be one Fourier series along a closed loop, one way, at uniform
    parameter speed (what :func:`purcell.fourier` and ``FourierParameters.to_path`` make)."""
    if not isinstance(path, ShapePath):
        raise GaitError(f"best timing takes a ShapePath, got {type(path).__name__}")
    name = path.name
    pieces = path.pieces
    if not path.closed:
        raise GaitError(
            f"best timing needs a closed gait; {name!r} is open (it does not end where it starts)"
        )
    if not all(isinstance(p, FourierArc) for p in pieces):
        kinds = sorted({type(p).__name__ for p in pieces})
        raise GaitError(
            f"best timing needs a gait of one Fourier series; {name!r} has pieces of kind {', '.join(kinds)}"
        )
    first = pieces[0]
    if any((p.mean, p.cos, p.sin) != (first.mean, first.cos, first.sin) for p in pieces):
        raise GaitError(f"best timing needs a gait of one Fourier series; {name!r} joins several series")
    spans = np.array([p.t1 - p.t0 for p in pieces])
    joined = all(abs(b.t0 - a.t1) <= 1e-12 * max(1.0, abs(a.t1)) for a, b in zip(pieces, pieces[1:]))
    if not joined or not (np.all(spans > 0) or np.all(spans < 0)):
        raise GaitError(
            f"best timing needs one Fourier series run through its parameter in one direction; the arcs "
            f"of {name!r} do not follow one another"
        )
    rates = np.array([p.duration for p in pieces]) / np.abs(spans)
    if not np.all(np.abs(rates - rates[0]) <= 1e-9 * rates[0]):
        raise GaitError(
            f"best timing needs a gait at uniform parameter speed (a Fourier gait as written); {name!r} "
            "already has a time law of its own"
        )
    return pieces


def best_timed(
    swimmer: Swimmer | str, path: ShapePath, *, arcs: int = 128, samples_per_arc: int = 16
) -> ShapePath:
    """The closed Fourier gait ``path`` with the time law of least energy per period, as ``arcs`` arcs.

    The loop is cut into ``arcs`` Fourier arcs of equal parameter span, each run at uniform speed for a
    duration proportional to ``sqrt(D_k)``, ``D_k`` its dissipation at unit speed (module docstring):
    the best time law among those uniform on each arc. Its energy per period ``T`` is
    ``(sum_k sqrt(D_k))^2 / T``, which tends to ``Lambda^2 / T`` (the constant-power law the best-timed
    :func:`purcell.optimize.efficiency` assumes) with a relative excess of order ``arcs^-2``; its net
    motion is the original's.

    Parameters
    ----------
    swimmer : Swimmer or str
        A swimmer or a preset name, whose dissipation metric (:func:`purcell.dissipation_metric`) times
        the gait.
    path : ShapePath
        A closed gait of one Fourier series at uniform parameter speed (:func:`purcell.fourier`,
        :meth:`FourierParameters.to_path`, a ``kind = "fourier"`` gait file), in the swimmer's joint
        angles.
    arcs : int, default 128
        Arcs of the result, from 1 to :data:`purcell._budget.MAX_PIECES`. The energy's relative excess
        over ``Lambda^2 / T`` is about ``C / arcs^2``, ``C`` from 0.2 to 4 on the two- and three-harmonic
        gaits tried (``5e-5`` to ``1e-3`` at 64 arcs): each doubling divides it by four.
    samples_per_arc : int, default 16
        Gauss-Legendre points of each arc's ``D_k`` (on each of ``ceil(2 K span / pi)`` sub-panels of an
        arc spanning ``span`` of a series of ``K`` harmonics, so that a panel holds at most a quarter
        period of the highest harmonic), from 1 to :data:`MAX_SAMPLES_PER_ARC`, and at most
        :data:`MAX_METRIC_SHAPES` points in all. The default gives ``D_k`` to rounding on smooth gaits.

    Returns
    -------
    ShapePath
        The same loop, ``arcs`` :class:`~purcell.FourierArc` pieces sharing the series' coefficients,
        durations summing to the original's total, named ``"<name>, best timing"``.

    Raises
    ------
    GaitError
        If ``path`` is open, is not one uniform Fourier series (a polygon, several series, a time law of
        its own), does not match the swimmer, dissipates nothing on some arc, or ``arcs`` or
        ``samples_per_arc`` is out of range.

    Examples
    --------
    >>> from purcell import EQUAL3, ellipse, net_motion
    >>> gait = ellipse(radii=(1.0, 0.6))
    >>> timed = best_timed(EQUAL3, gait, arcs=32)
    >>> len(timed.pieces), timed.name
    (32, 'ellipse, best timing')
    >>> bool(abs(net_motion(EQUAL3, timed).x - net_motion(EQUAL3, gait).x) < 1e-12)
    True
    """
    from .._batch import _as_swimmer

    swimmer = _as_swimmer(swimmer)
    arcs = whole("arcs", arcs, GaitError, 1, _budget.MAX_PIECES)
    samples = whole("samples_per_arc", samples_per_arc, GaitError, 1, MAX_SAMPLES_PER_ARC)
    pieces = _series_arcs(path)
    if path.n_joints != swimmer.n_joints:
        raise GaitError(
            f"the gait {path.name!r} has {path.n_joints} joint angles, the swimmer {swimmer.name!r} "
            f"{swimmer.n_joints}"
        )
    first = pieces[0]
    start, stop = pieces[0].t0, pieces[-1].t1
    cuts = np.linspace(start, stop, arcs + 1)
    cuts[0], cuts[-1] = start, stop
    total = float(sum(p.duration for p in pieces))
    harmonics = len(first.cos[0])
    panels = max(1, math.ceil(2 * harmonics * abs(stop - start) / (math.pi * arcs)))
    evaluations = arcs * panels * samples
    if evaluations > MAX_METRIC_SHAPES:
        raise GaitError(
            f"timing {path.name!r} on {arcs:,} arcs of {panels * samples} points each would evaluate the "
            f"dissipation metric at {evaluations:,} shapes, beyond the budget of {MAX_METRIC_SHAPES:,}: "
            "give fewer arcs or samples_per_arc"
        )
    unit = tuple(
        FourierArc(first.mean, first.cos, first.sin, float(a), float(b), 1.0)
        for a, b in zip(cuts[:-1], cuts[1:])
    )
    x, w = np.polynomial.legendre.leggauss(samples)
    s = ((np.arange(panels)[:, None] + (x[None, :] + 1) / 2) / panels).ravel()
    weights = np.tile(w / (2 * panels), panels)
    dissipation = np.empty(arcs)
    rows = max(1, _budget.shapes_at_once(swimmer) // s.size)
    for lo in range(0, arcs, rows):
        chunk = unit[lo : lo + rows]
        phi, dphi = sample_pieces(chunk, s)
        M = dissipation_metric(swimmer, phi)
        speed = np.einsum("msi,msij,msj->ms", dphi, M, dphi)
        dissipation[lo : lo + len(chunk)] = speed @ weights
    if not np.all(np.isfinite(dissipation)):
        raise GaitError(f"the dissipation along {path.name!r} is not finite: it cannot be timed")
    root = np.sqrt(np.maximum(dissipation, 0.0))
    if not np.all(root > 0):
        still = int(np.sum(~(root > 0)))
        raise GaitError(
            f"{still:,} of the {arcs:,} arcs of {path.name!r} dissipate nothing (the gait stands still "
            "there): no time law of positive durations is best; give fewer arcs or a moving gait"
        )
    durations = total * root / root.sum()
    timed = tuple(FourierArc(p.mean, p.cos, p.sin, p.t0, p.t1, float(d)) for p, d in zip(unit, durations))
    return ShapePath(timed, f"{path.name}, best timing")


# ---- the gait file -------------------------------------------------------------------------------


def _plain(c: str) -> bool:
    """A character TOML allows as it is in a string or a comment: not a control character other than tab,
    nor a lone surrogate (no Unicode scalar value, so no UTF-8)."""
    code = ord(c)
    return c == "\t" or (code >= 0x20 and code != 0x7F and not 0xD800 <= code <= 0xDFFF)


def _string(text: str) -> str:
    """A TOML basic string: JSON's escapes (all valid TOML), non-ASCII as is, DEL escaped too."""
    if any(0xD800 <= ord(c) <= 0xDFFF for c in text):
        raise GaitError(f"the name {text!r} holds a lone surrogate: no gait file can hold it")
    return json.dumps(text, ensure_ascii=False).replace("\x7f", "\\u007f")


def _comment(line: str) -> str:
    """``line`` as a TOML comment, what a comment may not hold (control characters but tab, lone
    surrogates) as spaces."""
    return ("# " + "".join(c if _plain(c) else " " for c in line)).rstrip()


def _floats(values: Iterable[float]) -> str:
    return "[" + ", ".join(repr(float(v)) for v in values) + "]"


def pieces_gait_text(path: ShapePath, header: Iterable[str] | str = ()) -> str:
    """The text of a ``kind = "pieces"`` gait file of ``path``: it reads back to the same pieces.

    Each piece is a ``[[pieces]]`` table: ``kind = "fourier_arc"`` with ``interval = [t0, t1]``,
    ``duration`` and the sub-tables ``[pieces.phi1]`` ... ``[pieces.phiJ]`` (``mean``, ``cos``,
    ``sin``), or ``kind = "edge"`` with ``start``, ``end`` and ``duration``; angles in radians
    (``units = "rad"``), every number written by ``repr`` so that it reads back exactly (the layout of
    :func:`purcell.gait_to_dict` for a gait of pieces).

    Parameters
    ----------
    path : ShapePath
        Any path of edges and Fourier arcs (:func:`best_timed` makes one).
    header : iterable of str, or str, optional
        Lines written first, each as a ``# ...`` comment (a line with line breaks becomes several;
        control characters become spaces).

    Returns
    -------
    str
        The file's text, ending in a newline.

    Raises
    ------
    GaitError
        If a piece is of another kind, the name holds a lone surrogate, or the text is larger than a
        gait file may be (1 MiB): it could not be read back.

    Examples
    --------
    >>> import tomllib
    >>> from purcell import ellipse, gait_from_dict
    >>> gait = ellipse(radii=(1.0, 0.5))
    >>> text = pieces_gait_text(gait, header=["an ellipse"])
    >>> text.splitlines()[:3]
    ['# an ellipse', 'kind = "pieces"', 'units = "rad"']
    >>> gait_from_dict(tomllib.loads(text)).pieces == gait.pieces
    True
    """
    if not isinstance(path, ShapePath):
        raise GaitError(f"a gait file is written of a ShapePath, got {type(path).__name__}")
    lines = [
        _comment(part)
        for line in ([header] if isinstance(header, str) else header or ())
        for part in (str(line).splitlines() or [""])
    ]
    lines += ['kind = "pieces"', 'units = "rad"', f"name = {_string(path.name)}"]
    for j, piece in enumerate(path.pieces):
        lines += ["", "[[pieces]]"]
        if isinstance(piece, Edge):
            lines += [
                'kind = "edge"',
                f"start = {_floats(piece.start)}",
                f"end = {_floats(piece.end)}",
                f"duration = {float(piece.duration)!r}",
            ]
            continue
        if not isinstance(piece, FourierArc):
            raise GaitError(
                f"piece {j} of {path.name!r} is a {type(piece).__name__}: a gait file holds edges and "
                "Fourier arcs"
            )
        lines += [
            'kind = "fourier_arc"',
            f"interval = {_floats((piece.t0, piece.t1))}",
            f"duration = {float(piece.duration)!r}",
        ]
        for i, mean in enumerate(piece.mean):
            lines += [
                f"[pieces.phi{i + 1}]",
                f"mean = {float(mean)!r}",
                f"cos = {_floats(piece.cos[i])}",
                f"sin = {_floats(piece.sin[i])}",
            ]
    text = "\n".join(lines) + "\n"
    size = len(text.encode("utf-8"))
    if size > _MAX_FILE:
        raise GaitError(
            f"the gait file of {path.name!r} would be {size:,} bytes, more than the {_MAX_FILE:,} a gait "
            f"file may hold: it could not be read back; give it fewer pieces ({len(path.pieces):,} now)"
        )
    return text
