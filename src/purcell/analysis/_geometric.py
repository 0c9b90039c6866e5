r"""Geometric views of a swimmer: connection vector fields, constraint curvature, body-velocity integral.

The local connection ``G(phi)`` (body velocity ``xi = G(phi) phidot``, docs/model.md §3) is read row by row
as three vector fields on the shape plane ``(phi1, phi2)``. Their **constraint curvature**

.. math::

    F = \mathrm{d}G + [G_1, G_2], \qquad
    (\mathrm{d}G)_r = \frac{\partial G_{r2}}{\partial \phi_1} - \frac{\partial G_{r1}}{\partial \phi_2}

(``G_k`` is column ``k`` of ``G``, a twist ``(v_x, v_y, omega)``; ``[., .]`` the se(2) bracket) is what a
small loop feels: a counter-clockwise loop of area ``A`` (rad^2) around ``phi`` moves the swimmer by
``A F(phi) + O(A^(3/2))`` in the body frame of its start. The **body-velocity integral**
``integral G(phi) dphi`` along a gait is the first-order (no rotation) estimate of the net motion.

Hatton and Choset's GeometricSystemPlotter writes the connection as ``A = -G`` (``xi = -A phidot``), so
its connection fields are ``-G``; its curvature ``D(-A) = -dA + [A_1, A_2]`` equals :math:`F` above.
Grids are indexed ``[i, j]`` at ``(phi1[i], phi2[j])``; angles are radians. The results hold read-only
arrays and compare by identity.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import _budget
from .. import _chebyshev as cheb
from .._errors import ModelError
from .._hydrodynamics import local_connection
from .._motion import (
    DEFAULT_TOLERANCE,
    FIRST_NODES,
    ROUNDING_FACTOR,
    body_velocities,
    resolve,
    warn_unsettled,
)
from .._paths import ShapePath
from .._swimmer import Swimmer
from .._validate import choice, finite_array, positive
from ._derivatives import connection_gradient

__all__ = [
    "CONVENTIONS",
    "DEFAULT_EXTENT",
    "ConnectionField",
    "CurvatureMap",
    "BodyVelocityIntegral",
    "shape_grid",
    "connection_field",
    "exterior_derivative",
    "constraint_curvature",
    "curvature_map",
    "body_velocity_integral",
]

#: Default half-width of the shape-space grids, rad (120 deg: beyond it the paper's links clash).
DEFAULT_EXTENT = 2 * math.pi / 3
#: Sign conventions of the connection fields: ours (``G``) or Hatton's (``A = -G``).
CONVENTIONS = ("purcell", "hatton")
_MAX_NODES = 1024


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


def shape_grid(extent: float = DEFAULT_EXTENT, points: int = 41) -> tuple[np.ndarray, np.ndarray]:
    """The axis ``(points,)`` and the shapes ``(points, points, 2)`` of a square grid ``[-extent, extent]^2``.

    ``shapes[i, j] = (axis[i], axis[j])``.

    Raises
    ------
    ModelError
        ``extent`` not in ``(0, pi]`` or ``points`` not a whole number ``>= 2``.
    """
    extent = positive("grid extent", extent, ModelError)
    if extent > math.pi:
        raise ModelError(f"grid extent must be at most pi (180 deg), got {extent!r}")
    if isinstance(points, bool) or not isinstance(points, (int, np.integer)) or points < 2:
        raise ModelError(f"grid points must be a whole number >= 2, got {points!r}")
    axis = np.linspace(-extent, extent, int(points))
    return axis, np.stack(np.meshgrid(axis, axis, indexing="ij"), axis=-1)


@dataclass(frozen=True, slots=True, eq=False)
class ConnectionField:
    """The rows of the connection as vector fields on a grid of shapes.

    Attributes
    ----------
    phi1, phi2 : ndarray, shape (n,)
        Grid axes, rad.
    field : ndarray, shape (n, n, 3, 2)
        ``field[i, j, r]`` is row ``r`` (``v_x``, ``v_y``, ``omega``) at ``(phi1[i], phi2[j])``, times
        ``sign``: a vector in the shape plane (length unit or rad, per rad).
    convention : {"purcell", "hatton"}
        ``"purcell"``: ``G`` itself (``sign = +1``); ``"hatton"``: ``A = -G`` (``sign = -1``).
    swimmer : str
        The swimmer's name, for labels.
    """

    phi1: np.ndarray
    phi2: np.ndarray
    field: np.ndarray
    convention: str
    swimmer: str

    @property
    def sign(self) -> int:
        return 1 if self.convention == "purcell" else -1


def connection_field(
    swimmer: Swimmer, *, extent: float = DEFAULT_EXTENT, points: int = 21, convention: str = "purcell"
) -> ConnectionField:
    """The connection's rows ``G_x``, ``G_y``, ``G_theta`` as vector fields over ``[-extent, extent]^2``.

    Parameters
    ----------
    swimmer : Swimmer
    extent : float, default 2 pi / 3
        Half-width of the grid, rad.
    points : int, default 21
        Grid points per axis.
    convention : {"purcell", "hatton"}, default "purcell"
        ``"purcell"`` gives ``G`` (``xi = G phidot``); ``"hatton"`` gives GeometricSystemPlotter's
        ``A = -G`` (``xi = -A phidot``), so the arrows point the other way.

    Examples
    --------
    >>> from purcell import PAPER
    >>> from purcell.analysis._geometric import connection_field
    >>> connection_field(PAPER, points=5).field.shape
    (5, 5, 3, 2)
    """
    convention = choice("convention", convention, CONVENTIONS, ModelError)
    axis, shapes = shape_grid(extent, points)
    sign = 1.0 if convention == "purcell" else -1.0
    field = sign * local_connection(swimmer, shapes)
    return ConnectionField(_readonly(axis), _readonly(axis), _readonly(field), convention, swimmer.name)


def _parts(swimmer: Swimmer, phi: object, step: float) -> tuple[np.ndarray, np.ndarray]:
    """Exterior derivative ``dG`` and bracket ``[G_1, G_2]`` at shapes ``(..., 2)``: ``(..., 3)`` each."""
    phi = finite_array("phi", phi, (2,), ModelError)
    step = positive("step", step, ModelError)
    G = local_connection(swimmer, phi)
    dG = connection_gradient(swimmer, phi, step=step)  # [..., row, column, derivative]
    curl = dG[..., :, 1, 0] - dG[..., :, 0, 1]
    g1, g2 = G[..., 0], G[..., 1]  # the twists of unit phi1-dot and phi2-dot
    bracket = np.stack(
        [
            g1[..., 1] * g2[..., 2] - g2[..., 1] * g1[..., 2],
            g1[..., 2] * g2[..., 0] - g2[..., 2] * g1[..., 0],
            np.zeros(G.shape[:-2]),
        ],
        axis=-1,
    )
    return curl, bracket


def exterior_derivative(swimmer: Swimmer, phi: object, *, step: float = 1e-3) -> np.ndarray:
    """The curl of each row of ``G``: ``(dG)_r = dG_r2/dphi1 - dG_r1/dphi2`` at shapes ``(..., 2)``.

    Returns
    -------
    ndarray, shape (..., 3)
        ``(x, y, theta)`` components; ``x``, ``y`` in the swimmer's length unit per rad^2, ``theta`` in
        rad per rad^2. By Stokes' theorem its integral over the region a closed gait encloses
        (counted with the winding number) is the gait's body-velocity integral.
    """
    return _parts(swimmer, phi, step)[0]


def constraint_curvature(swimmer: Swimmer, phi: object, *, step: float = 1e-3) -> np.ndarray:
    r"""The constraint curvature ``F = dG + [G_1, G_2]`` at shapes ``(..., 2)`` (rad).

    Parameters
    ----------
    swimmer : Swimmer
    phi : array_like, shape (..., 2)
        Shapes ``(phi1, phi2)``, rad; any batch shape.
    step : float, default 1e-3
        Step of the fourth-order differences for ``dG / dphi`` (error ~1e-12 relative).

    Returns
    -------
    ndarray, shape (..., 3)
        ``(F_x, F_y, F_theta)``: ``x``, ``y`` in the swimmer's length unit per rad^2, ``theta`` in rad
        per rad^2, in the body frame.

    Notes
    -----
    Integrate eq. (6) around a small loop ``phi0 + delta(t)``: ``theta(t)`` is the line integral of
    ``G_theta``, ``theta(t) = G_theta(phi0) (delta - delta(0)) + O(delta^2)``, and
    ``x' = v_x - theta v_y + O(theta^2)``, ``y' = v_y + theta v_x + O(theta^2)``. With
    ``oint (a . delta)(b . d delta) = A (a_1 b_2 - a_2 b_1)`` for a counter-clockwise loop of area ``A``,

    .. math::

        F_x = \mathrm{curl}\, G_x + (G_{y1} G_{\theta 2} - G_{y2} G_{\theta 1}), \quad
        F_y = \mathrm{curl}\, G_y + (G_{\theta 1} G_{x2} - G_{\theta 2} G_{x1}), \quad
        F_\theta = \mathrm{curl}\, G_\theta,

    the se(2) bracket ``[G_1, G_2]`` of the columns (matrix commutator), and the net motion is
    ``A F(phi0) + O(A^(3/2))`` (``theta`` is exactly the area integral of ``F_theta``).

    Examples
    --------
    Three equal links of length 1: a small loop at ``phi = 0`` moves ``x = (5/81) A``.

    >>> from purcell import Swimmer
    >>> from purcell.analysis._geometric import constraint_curvature
    >>> round(float(constraint_curvature(Swimmer((1, 1, 1), 0.01), [0, 0])[0]) * 81, 9)
    5.0
    """
    curl, bracket = _parts(swimmer, phi, step)
    return curl + bracket


@dataclass(frozen=True, slots=True, eq=False)
class CurvatureMap:
    """The constraint curvature and its exterior-derivative part on a grid of shapes.

    Attributes
    ----------
    phi1, phi2 : ndarray, shape (n,)
        Grid axes, rad.
    curvature : ndarray, shape (n, n, 3)
        ``F`` at ``(phi1[i], phi2[j])``: ``(x, y, theta)`` per rad^2 (see :func:`constraint_curvature`).
    exterior : ndarray, shape (n, n, 3)
        Its exterior-derivative part ``dG``; ``curvature - exterior`` is the bracket ``[G_1, G_2]``.
    swimmer : str
    l0 : float
        The swimmer's middle-link length, to show ``x``, ``y`` in units of ``l0``.
    """

    phi1: np.ndarray
    phi2: np.ndarray
    curvature: np.ndarray
    exterior: np.ndarray
    swimmer: str
    l0: float

    @property
    def bracket(self) -> np.ndarray:
        """The Lie-bracket part ``[G_1, G_2]``, ``(n, n, 3)``."""
        return self.curvature - self.exterior


def curvature_map(swimmer: Swimmer, *, extent: float = DEFAULT_EXTENT, points: int = 61) -> CurvatureMap:
    """:func:`constraint_curvature` over the grid ``[-extent, extent]^2`` (rad), ``points`` per axis.

    Examples
    --------
    >>> from purcell import PAPER
    >>> from purcell.analysis._geometric import curvature_map
    >>> curvature_map(PAPER, points=9).curvature.shape
    (9, 9, 3)
    """
    axis, shapes = shape_grid(extent, points)
    rows = max(1, (1 << 14) // points)  # ~16000 shapes at a time, saying how far it is on a long map
    parts = []
    for start in range(0, points, rows):
        _budget.progress(f"curvature maps, row {start:,} of {points:,}")
        parts.append(_parts(swimmer, shapes[start : start + rows], 1e-3))
    curl, bracket = (np.concatenate([p[i] for p in parts]) for i in (0, 1))
    a = _readonly(axis)
    return CurvatureMap(a, a, _readonly(curl + bracket), _readonly(curl), swimmer.name, swimmer.l0)


@dataclass(frozen=True, slots=True, eq=False)
class BodyVelocityIntegral:
    """The body-velocity integral of a path beside its exact net motion, ``(x, y, theta)`` each.

    Attributes
    ----------
    bvi : ndarray, shape (3,)
        ``integral G(phi) dphi`` along the path (no rotation of the body frame).
    exact : ndarray, shape (3,)
        The net motion from :func:`purcell.net_motion`.
    error : ndarray, shape (3,)
        ``bvi - exact``. Its ``theta`` component vanishes: ``theta`` is a line integral.
    error_estimate : float
        Bound on the quadrature errors of both (positions relative to ``l0``, radians).
    rounding_floor : ndarray, shape (3,)
        What rounding alone can make of each of ``bvi``, ``exact`` and ``error`` (length unit, radians):
        the net motion's :attr:`~purcell._motion.Resolved.rounding_floor` plus the same multiple of the
        machine epsilon times the sum of the magnitudes the BVI adds up (``x`` and ``y`` mixed, as the
        connection's solve mixes them). A value within it is zero to rounding.
    """

    bvi: np.ndarray
    exact: np.ndarray
    error: np.ndarray
    error_estimate: float
    rounding_floor: np.ndarray


def _bvi_at(swimmer: Swimmer, path: ShapePath, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Clenshaw-Curtis sums of ``G(phi(s)) phi'(s)`` over every piece at ``n + 1`` nodes, ``(3,)``, and
    the sums of the magnitudes of their terms, ``(3,)`` (what rounding in the sums scales with)."""
    xi = body_velocities(swimmer, path, n)
    weights = cheb.antiderivative_matrix(n)[-1]
    return np.einsum("mni,n->i", xi, weights), np.einsum("mni,n->i", np.abs(xi), np.abs(weights))


def _quadrature(swimmer: Swimmer, path: ShapePath, tol: float) -> tuple[np.ndarray, float, np.ndarray]:
    """The body-velocity integral, its error estimate and its rounding floor ``(3,)``, doubling the nodes
    per piece until two resolutions agree."""
    scale = np.array([1.0 / swimmer.l0, 1.0 / swimmer.l0, 1.0])
    fits = _budget.check_integration(path, FIRST_NODES)  # the work, estimated before any is done
    n, previous, capped = FIRST_NODES, _bvi_at(swimmer, path, FIRST_NODES // 2)[0], ""
    while True:
        current, magnitude = _bvi_at(swimmer, path, n)
        error = float(np.max(np.abs(current - previous) * scale))
        if error <= tol or 2 * n > _MAX_NODES:
            break
        capped = fits(2 * n)
        if capped:
            break
        previous, n = current, 2 * n
        _budget.progress(f"body-velocity integral with {n + 1} nodes on each of {len(path.pieces):,} pieces")
    if error > tol:
        warn_unsettled("body-velocity integral", tol, n + 1, error, capped, stacklevel=4)
    x, y, theta = magnitude
    return current, error, ROUNDING_FACTOR * np.finfo(float).eps * np.array([x + y, x + y, theta])


def body_velocity_integral(
    swimmer: Swimmer, path: ShapePath, *, tol: float = DEFAULT_TOLERANCE
) -> BodyVelocityIntegral:
    """The body-velocity integral (BVI) of ``path`` and its error against the exact net motion.

    Parameters
    ----------
    swimmer : Swimmer
    path : ShapePath
        Open or closed.
    tol : float, default 1e-11
        Target of both quadratures' error estimates (positions relative to ``l0``, radians).

    Returns
    -------
    BodyVelocityIntegral

    Notes
    -----
    ``BVI = integral xi dt = sum over pieces of integral_0^1 G(phi(s)) phi'(s) ds``, by Clenshaw-Curtis
    quadrature per piece (spectral accuracy). It omits the rotation of the body frame during the gait,
    so for a small loop of area ``A`` its error is ``-A [G_1, G_2] + O(A^(3/2))``: only the
    exterior-derivative part of the curvature is captured (Stokes' theorem), and in the middle link's
    frame the bracket is as large as the rest (Gutman & Or criticise the approximation for this).

    Examples
    --------
    >>> import math
    >>> from purcell import PAPER, gait_preset
    >>> from purcell.analysis._geometric import body_velocity_integral
    >>> r = body_velocity_integral(PAPER, gait_preset(1, math.radians(55)))
    >>> bool(r.bvi[0] > 2 * r.exact[0] > 0), bool(abs(r.error[2]) < 1e-12)
    (True, True)
    """
    tol = positive("tol", tol, ModelError)
    bvi, quadrature_error, bvi_floor = _quadrature(swimmer, path, tol)
    resolved = resolve(swimmer, path, tol=tol)
    exact = resolved.net.as_array()
    return BodyVelocityIntegral(
        _readonly(bvi),
        _readonly(exact),
        _readonly(bvi - exact),
        quadrature_error + resolved.net.error_estimate,
        _readonly(bvi_floor + resolved.rounding_floor),
    )
