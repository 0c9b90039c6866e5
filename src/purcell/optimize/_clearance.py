"""Clearances between links: the clash rule of :func:`purcell.clashing` as constraints with gradients.

:func:`purcell.clashing` says whether links pass through one another; the gait optimiser needs *how
far* they are from doing so, as inequality constraints ``c(phi) >= 0`` with derivatives, for joint-angle
boxes wider than the clash-free one and for link lengths that are themselves design variables.

The rule is that of :func:`~purcell.clashing` (docs/model.md §1): links are rods of diameter ``2a``
(``a`` the swimmer's radius). Two links hinged at a joint clash when the free end of either comes
within ``2a`` of the other link; two links not hinged together clash when their centre lines come
closer than ``2a``. Spheres are not bodies of the rule (:func:`~purcell.clashing` ignores them, so
does this module). Each check is a distance minus ``2a``, so that::

    clashing(swimmer, shapes) == np.any(clearance(swimmer, shapes) < 0, axis=-1)

exactly: the distances are computed from the same end points (:func:`purcell.outline`) by the same
floating-point operations as :func:`~purcell.clashing`, and ``d - 2a < 0`` exactly when ``d < 2a``.

**The checks**, ``C = 2 (N - 1) + (N - 1) (N - 2) / 2 = (N - 1) (N + 2) / 2`` of them for ``N``
links (2, 5, 14, 27 for 2, 3, 5, 7 links), links numbered front to back (chain order,
:attr:`purcell.Swimmer.chain_lengths`; the paper's swimmer is the chain (link 1, link 0, link 2)):

- ``2 k`` for the joint ``k = 0 .. N - 2`` between links ``k`` and ``k + 1``: the distance from the free
  (front) end of link ``k`` to link ``k + 1``;
- ``2 k + 1``: the distance from the free (back) end of link ``k + 1`` to link ``k``;
- then ``2 (N - 1) + m`` for the ``m``-th pair ``i < j - 1`` not hinged together, in the order of
  ``numpy.triu_indices(N, k=2)`` ((0, 2), (0, 3), ..., (1, 3), ...): the distance between the two
  links' centre lines.

:func:`clearance_labels` names them. ``C`` depends only on ``N``.

**Crossing centre lines.** Where two links not hinged together cross, their distance is zero over a
whole region of shapes, and a constraint ``d - 2a`` would be flat there (value ``-2a``, gradient zero:
no direction out). By default (``signed=True``) the distance of crossing lines is instead minus the
least distance from an end of either link to the other link (how far one must move for them to stop
crossing), a signed distance: equal to the distance wherever that is positive, continuous, and
differentiable where the end point passes through the other link, so the constraint is smoother than
with the distance itself. The clash rule is unchanged (a crossing is a clash either way).
``signed=False`` gives the plain distance (zero while crossing).

**Derivatives.** Every check is the distance ``|p - q|`` from an end point ``p`` of one link to its
nearest point ``q = (1 - s) a + s b`` on another link ``ab`` (a pair not hinged together: the least
of the four end-to-link distances, as :func:`~purcell.clashing` computes it; crossing: with the sign
above). Where the nearest point is unique and ``p != q``, ``d|p - q| = u . (dp - (1 - s) da - s db)``,
``u = (p - q) / |p - q|`` (the change of ``s`` is along ``b - a``, orthogonal to ``u`` where ``0 < s <
1``, and zero where ``s`` is clipped to 0 or 1). The end points are linear in the link tangents, so
their derivatives with respect to the joint angles (:attr:`purcell._kinematics.LinkFrames.d_center`)
and to the link lengths are exact: both gradients are analytic, exact to rounding. Where the distance
is exactly zero (a free end on the other link) the gradient is returned as zero; at ties (two ends
equally near, the nearest point jumping) it is that of one of them: the checks are continuous, and
differentiable away from such ties.
"""

from __future__ import annotations

from functools import cache

import numpy as np

from .._errors import GaitError
from .._kinematics import Chain
from .._swimmer import Swimmer

__all__ = [
    "clearance",
    "clearance_gradient",
    "clearance_length_gradient",
    "clearance_labels",
    "clearance_count",
]


def clearance_count(links: int) -> int:
    """The number ``C = (N - 1) (N + 2) / 2`` of clearance checks of a swimmer of ``N`` links.

    Examples
    --------
    >>> [clearance_count(n) for n in (2, 3, 5, 7)]
    [2, 5, 14, 27]
    """
    return 2 * (links - 1) + (links - 1) * (links - 2) // 2


def clearance_labels(links: int) -> tuple[str, ...]:
    """What each of the ``C`` checks of :func:`clearance` measures, in order (links front to back).

    Examples
    --------
    >>> clearance_labels(3)  # doctest: +NORMALIZE_WHITESPACE
    ('front end of link 0 to link 1', 'back end of link 1 to link 0',
     'front end of link 1 to link 2', 'back end of link 2 to link 1', 'link 0 to link 2')
    """
    hinged = [
        label
        for k in range(links - 1)
        for label in (f"front end of link {k} to link {k + 1}", f"back end of link {k + 1} to link {k}")
    ]
    i, j = np.triu_indices(links, k=2)
    return tuple(hinged + [f"link {a} to link {b}" for a, b in zip(i.tolist(), j.tolist())])


@cache
def _layout(links: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Candidate (point, segment start, segment end) end-point indices, ``2 k`` the back and
    ``2 k + 1`` the front end of chain link ``k``: first one per hinged check, then four per pair not
    hinged together (in :func:`purcell._geometry._segment_distance`'s order), and those pairs."""
    p, a, b = [], [], []
    for k in range(links - 1):
        p += [2 * k + 1, 2 * k + 2]  # the front end of link k, the back end of link k + 1
        a += [2 * k + 2, 2 * k]
        b += [2 * k + 3, 2 * k + 1]
    i, j = np.triu_indices(links, k=2)
    for m, n in zip(i.tolist(), j.tolist()):  # ends of m to link n, then ends of n to link m
        p += [2 * m, 2 * m + 1, 2 * n, 2 * n + 1]
        a += [2 * n, 2 * n, 2 * m, 2 * m]
        b += [2 * n + 1, 2 * n + 1, 2 * m + 1, 2 * m + 1]
    return np.array(p), np.array(a), np.array(b), i, j


def _shapes(swimmer: Swimmer, shapes: object) -> np.ndarray:
    if np.iscomplexobj(shapes):
        raise TypeError("clearances take real shapes: their derivatives are clearance_gradient's")
    shapes = np.asarray(shapes, dtype=float)
    if shapes.ndim == 0 or shapes.shape[-1] != swimmer.n_joints:
        raise GaitError(
            f"shapes must be (..., {swimmer.n_joints}) joint angles for the {swimmer.n_links} links of "
            f"{swimmer.name!r}, got an array of shape {shapes.shape}"
        )
    return shapes


def _evaluate(swimmer: Swimmer, shapes: np.ndarray, signed: bool):
    """For shapes ``(B, J)``: the clearances ``(B, C)``, the link frames, and the linearisation of
    each check: the weights ``(B, C, 2N, 2)`` of the end points' displacements in its change."""
    n = swimmer.n_links
    frames = swimmer.kinematics.frames(shapes)
    # The end points as purcell.outline computes them (its pose (0, 0, 0) changes no bit), and the
    # distances as purcell._geometry._point_segment, operation for operation: the same bits as clashing.
    half = 0.5 * np.asarray(swimmer.chain_lengths)[:, None] * frames.tangent
    ends = np.stack([frames.center - half, frames.center + half], axis=-2)  # (B, N, 2, 2): back, front
    ex, ey = ends[..., 0].reshape(-1, 2 * n), ends[..., 1].reshape(-1, 2 * n)  # (B, 2N)
    p_idx, a_idx, b_idx, i, j = _layout(n)
    px, py, ax, ay = ex[:, p_idx], ey[:, p_idx], ex[:, a_idx], ey[:, a_idx]
    abx, aby = ex[:, b_idx] - ax, ey[:, b_idx] - ay
    s = np.clip(((px - ax) * abx + (py - ay) * aby) / np.maximum(abx * abx + aby * aby, 1e-300), 0.0, 1.0)
    dx, dy = px - (ax + s * abx), py - (ay + s * aby)
    dist = np.sqrt(dx * dx + dy * dy)  # (B, Q)
    hinged = 2 * (n - 1)
    rows = np.arange(len(shapes))[:, None]
    pick = np.broadcast_to(np.arange(hinged), (len(shapes), hinged))
    value, sign = dist[:, :hinged], np.ones((len(shapes), hinged))
    if i.size:
        group = dist[:, hinged:].reshape(len(shapes), i.size, 4)
        best = np.argmin(group, axis=-1)
        nearest = group[rows, np.arange(i.size), best]  # np.minimum.reduce of the four, as clashing's

        def cross(u: int, v: int, w: int, x: np.ndarray, y: np.ndarray) -> np.ndarray:
            """(end v - end u) x (end w - end u) of ``x, y (B, 2N)``, end indices ``(M,)`` arrays."""
            return (x[:, v] - x[:, u]) * (y[:, w] - y[:, u]) - (y[:, v] - y[:, u]) * (x[:, w] - x[:, u])

        bi, fi, bj, fj = 2 * i, 2 * i + 1, 2 * j, 2 * j + 1
        crossing = (cross(bi, fi, bj, ex, ey) * cross(bi, fi, fj, ex, ey) < 0) & (
            cross(bj, fj, bi, ex, ey) * cross(bj, fj, fi, ex, ey) < 0
        )
        if signed:
            pair_sign = np.where(crossing, -1.0, 1.0)
            pair_value = pair_sign * nearest
        else:
            pair_sign = np.where(crossing, 0.0, 1.0)
            pair_value = np.where(crossing, 0.0, nearest)
        value = np.concatenate([value, pair_value], axis=-1)
        pick = np.concatenate([pick, hinged + 4 * np.arange(i.size) + best], axis=-1)
        sign = np.concatenate([sign, pair_sign], axis=-1)
    return value - 2 * swimmer.radius, frames, (rows, pick, dist, dx, dy, s, sign)


def _chain_rule(n: int, linear, jacobian: np.ndarray) -> np.ndarray:
    """``sign u . (dp - (1 - s) da - s db)`` per check, for the end points' ``jacobian (B, N, 2, 2, P)``
    (link, back/front, x/y, parameter), as ``(B, C, P)``."""
    rows, pick, dist, dx, dy, s, sign = linear
    p_idx, a_idx, b_idx, _, _ = _layout(n)
    d = dist[rows, pick]
    scale = np.divide(sign, d, out=np.zeros_like(d), where=d > 0)  # sign / |p - q|, zero at zero
    u = np.stack([dx[rows, pick], dy[rows, pick]], axis=-1) * scale[..., None]  # (B, C, 2)
    t = s[rows, pick][..., None]
    weights = np.zeros(pick.shape + (2 * n, 2))
    cols = np.arange(pick.shape[1])[None, :]
    weights[rows, cols, p_idx[pick]] = u  # p, a and b are three different end points
    weights[rows, cols, a_idx[pick]] = -(1.0 - t) * u
    weights[rows, cols, b_idx[pick]] = -t * u
    return weights.reshape(pick.shape + (4 * n,)) @ jacobian.reshape(len(pick), 4 * n, jacobian.shape[-1])


def clearance(swimmer: Swimmer, shapes: object, *, signed: bool = True) -> np.ndarray:
    """How far each pair of links is from clashing, at shapes ``(..., J)`` (radians).

    Parameters
    ----------
    swimmer : Swimmer
        Any swimmer of ``N >= 2`` links; its spheres are ignored, as by :func:`purcell.clashing`.
    shapes : array_like, shape (..., J)
        Joint angles, radians, any leading axes.
    signed : bool, default True
        Crossing centre lines of links not hinged together count minus their least end-to-link
        distance (continuous, with a gradient pointing out of the crossing); False: zero, the plain
        distance. Either way a crossing is a clash.

    Returns
    -------
    ndarray, shape (..., C)
        Distance minus ``2a`` of each check, ``C = (N - 1) (N + 2) / 2`` in the order of the module
        docstring (:func:`clearance_labels`): negative where those links clash, so that
        ``np.any(clearance(s, phi) < 0, axis=-1) == purcell.clashing(s, phi)``.

    Raises
    ------
    GaitError
        Shapes whose last axis is not the swimmer's ``J = N - 1`` joint angles.
    TypeError
        Complex shapes (the checks are not written for the complex step; take
        :func:`clearance_gradient`).

    Examples
    --------
    >>> import numpy as np
    >>> from purcell import EQUAL3
    >>> c = clearance(EQUAL3, np.radians([100.0, 100.0]))  # the outer links' ends 0.2176 apart
    >>> round(float(c[-1]), 4)
    0.1976
    """
    shapes = _shapes(swimmer, shapes)
    batch = shapes.shape[:-1]
    return _evaluate(swimmer, shapes.reshape(-1, swimmer.n_joints), signed)[0].reshape(
        batch + (clearance_count(swimmer.n_links),)
    )


def clearance_gradient(swimmer: Swimmer, shapes: object, *, signed: bool = True) -> np.ndarray:
    """Derivatives of :func:`clearance` with respect to the joint angles, analytic.

    Parameters
    ----------
    swimmer, shapes, signed
        As :func:`clearance`.

    Returns
    -------
    ndarray, shape (..., C, J)
        ``d clearance_c / d phi_j``; zero where a distance is exactly zero, that of one side at a tie
        (the module docstring).
    """
    shapes = _shapes(swimmer, shapes)
    batch, n = shapes.shape[:-1], swimmer.n_links
    _, frames, linear = _evaluate(swimmer, shapes.reshape(-1, n - 1), signed)
    half = 0.5 * np.asarray(swimmer.chain_lengths)[:, None, None]  # (N, 1, 1)
    # An end point centre_k -+ (l_k / 2) t_k moves by d centre_k -+ (l_k / 2) n_k d alpha_k.
    lever = half * frames.normal[..., :, :, None] * frames.d_alpha[:, None, :]  # (B, N, 2, J)
    jacobian = np.stack([frames.d_center - lever, frames.d_center + lever], axis=-3)  # (B, N, 2, 2, J)
    return _chain_rule(n, linear, jacobian).reshape(batch + (clearance_count(n), n - 1))


@cache
def _center_length_maps(lengths: int, reference: int) -> np.ndarray:
    """``(N, N, N)``: ``[m, k, q]`` the derivative of the centre map's entry ``[k, q]`` (centre ``k`` =
    ``sum_q map[k, q] t_q``) with respect to the length of link ``m``; the map is linear in the
    lengths, so this is the map of the chain whose only length is link ``m``'s, ``1``."""
    return np.stack([Chain(tuple(np.eye(lengths)[m]), reference).center_map for m in range(lengths)])


def clearance_length_gradient(swimmer: Swimmer, shapes: object, *, signed: bool = True) -> np.ndarray:
    """Derivatives of :func:`clearance` with respect to the link lengths, front to back, analytic.

    The joint angles, the radius and the frame link stay fixed as one length changes (the checks are
    distances between bodies, so the choice of frame link, a rigid motion, does not change them); the
    spheres, which no check involves, do not enter. Lengths are in chain order,
    :attr:`purcell.Swimmer.chain_lengths`: for the paper's swimmer ``(l1, l0, l2)``, front, middle,
    back. This is the limit of central differences of swimmers rebuilt with one chain length changed
    (``dataclasses.replace`` of ``link_lengths``, in the swimmer's own order), which is how the tests
    check it; such a swimmer keeps each sphere at its offset from its link's centre.

    Parameters
    ----------
    swimmer, shapes, signed
        As :func:`clearance`.

    Returns
    -------
    ndarray, shape (..., C, N)
        ``d clearance_c / d l_k``, ``l_k`` the length of chain link ``k`` (the radius enters as
        ``d clearance / d a = -2`` for every check).
    """
    shapes = _shapes(swimmer, shapes)
    batch, n = shapes.shape[:-1], swimmer.n_links
    _, frames, linear = _evaluate(swimmer, shapes.reshape(-1, n - 1), signed)
    d_map = _center_length_maps(n, swimmer.frame_index)
    d_center = np.einsum("mkq,bqi->bkim", d_map, frames.tangent)  # (B, N, 2, N)
    # The end points centre_k -+ (l_k / 2) t_k: their own half length adds -+ t_k / 2 to d / d l_k.
    own = 0.5 * frames.tangent[..., :, :, None] * np.eye(n)[:, None, :]  # (B, N, 2, N)
    jacobian = np.stack([d_center - own, d_center + own], axis=-3)  # (B, N, 2, 2, N)
    return _chain_rule(n, linear, jacobian).reshape(batch + (clearance_count(n), n))
