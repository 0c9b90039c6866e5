"""Planar kinematics of a serial chain of links, in the body frame of its reference link.

The chain is stored front to back. Joint ``j`` joins the back end of link ``j`` to the front end of
link ``j + 1`` and its angle is the axis angle of the link ahead minus that of the link behind,
``phi_j = alpha_j - alpha_(j+1)``. The reference link sits at the origin along +x, front end at
``+L_r / 2``. Purcell's swimmer is the chain (link 1, link 0, link 2) with reference link 0, which gives
docs/model.md §1: ``alpha1 = phi1``, ``alpha2 = -phi2``. Everything here is linear in the unit tangents
``t_k``, so positions and their shape derivatives are two small constant matrices applied to them.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["Chain", "LinkFrames"]


@dataclass(frozen=True, eq=False)
class Chain:
    """A serial chain of ``N`` links with ``N - 1`` revolute joints.

    Parameters
    ----------
    lengths : tuple of float
        Link lengths, front to back.
    reference : int
        Index (front to back) of the link whose centre and axis define the body frame.
    """

    lengths: tuple[float, ...]
    reference: int
    angle_map: np.ndarray = field(init=False, repr=False)
    center_map: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        n = len(self.lengths)
        r = self.reference
        angle_map = np.zeros((n, n - 1))  # alpha = angle_map @ phi
        center_map = np.zeros((n, n))  # centre_k = sum_m center_map[k, m] * t_m
        lengths = np.asarray(self.lengths, dtype=float)
        for k in range(n):
            if k < r:  # ahead of the reference: alpha_k = phi_k + ... + phi_(r-1)
                angle_map[k, k:r] = 1.0
                center_map[k, r] = lengths[r] / 2
                center_map[k, k + 1 : r] = lengths[k + 1 : r]
                center_map[k, k] = lengths[k] / 2
            elif k > r:  # behind: alpha_k = -(phi_r + ... + phi_(k-1))
                angle_map[k, r:k] = -1.0
                center_map[k, r] = -lengths[r] / 2
                center_map[k, r + 1 : k] = -lengths[r + 1 : k]
                center_map[k, k] = -lengths[k] / 2
        object.__setattr__(self, "angle_map", angle_map)
        object.__setattr__(self, "center_map", center_map)

    @property
    def n_joints(self) -> int:
        return len(self.lengths) - 1

    def frames(self, phi: np.ndarray) -> LinkFrames:
        """Centres, axis angles and their shape derivatives of every link, for shapes ``(..., J)``."""
        phi = np.asarray(phi)
        phi = phi if np.iscomplexobj(phi) else phi.astype(float, copy=False)  # complex: a complex step
        alpha = phi @ self.angle_map.T  # (..., N)
        tangent = np.stack([np.cos(alpha), np.sin(alpha)], axis=-1)  # (..., N, 2)
        normal = np.stack([-tangent[..., 1], tangent[..., 0]], axis=-1)
        center = np.einsum("km,...mi->...ki", self.center_map, tangent)
        # d t_m / d phi = n_m (d alpha_m / d phi), so the centres' Jacobian is linear in the normals.
        d_center = np.einsum("km,...mi,mj->...kij", self.center_map, normal, self.angle_map)
        return LinkFrames(alpha, tangent, normal, center, d_center, self.angle_map)


@dataclass(frozen=True)
class LinkFrames:
    """Body-frame link geometry at a batch of shapes (arrays batch-first, links second)."""

    alpha: np.ndarray  # (..., N) axis angles
    tangent: np.ndarray  # (..., N, 2) unit tangents t_k (towards the front)
    normal: np.ndarray  # (..., N, 2) unit normals n_k = t_k rotated by +90 deg
    center: np.ndarray  # (..., N, 2)
    d_center: np.ndarray  # (..., N, 2, J) d centre / d phi
    d_alpha: np.ndarray  # (N, J) d alpha / d phi (constant)

    def points(self, link: np.ndarray, offset: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Positions ``(..., B, 2)`` and Jacobians ``(..., B, 2, J)`` of points fixed on links.

        ``link`` (B,) holds chain indices, ``offset`` (B, 2) the ``[u, v]`` offsets along ``t`` and ``n``.
        """
        t, n = self.tangent[..., link, :], self.normal[..., link, :]
        u, v = offset[:, 0, None], offset[:, 1, None]
        position = self.center[..., link, :] + u * t + v * n
        # d(u t + v n)/d alpha = u n - v t
        lever = u * n - v * t
        jac = self.d_center[..., link, :, :] + lever[..., :, None] * self.d_alpha[link][:, None, :]
        return position, jac
