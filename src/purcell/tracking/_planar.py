"""From a tracker's 3-D world to the swimmer's plane: the pose of the middle link, and its shape.

The tracker's world is projected onto the floor plane with a right-handed frame seen from above, so
that ``theta`` grows counter-clockwise seen from the up axis (docs/tracking.md, "Plane and sign"):

=========  ==========  ===================
``plane``  up axis     planar ``(x, y)``
=========  ==========  ===================
``xz``     ``+Y``      ``(X, -Z)`` (Motive's Y-up world: the default)
``xy``     ``+Z``      ``(X, Y)``
``yz``     ``+X``      ``(Y, Z)``
=========  ==========  ===================

The pose ``(x, y, theta)`` is that of the middle link (docs/model.md §1, §9): its centre is the
midpoint of the joint markers, its heading points from the joint-2 marker to the joint-1 marker.
"""

from __future__ import annotations

import numpy as np

from .._errors import DataError

__all__ = ["PLANES", "planar", "pose_from_markers", "yaw_from_rotation", "shape_from_markers"]

#: Each plane: (the index of planar x, of planar y, the sign of planar y) among the world's X, Y, Z.
PLANES = {"xz": (0, 2, -1.0), "xy": (0, 1, 1.0), "yz": (1, 2, 1.0)}


def _plane(plane: str) -> tuple[int, int, float]:
    if plane not in PLANES:
        raise DataError(f"--plane {plane!r}: choose xz (Y up, Motive's default), xy (Z up) or yz (X up)")
    return PLANES[plane]


def planar(points: np.ndarray, plane: str = "xz") -> np.ndarray:
    """World points ``(..., 3)`` as planar ``(..., 2)`` in the floor ``plane`` (see the module)."""
    i, j, sign = _plane(plane)
    points = np.asarray(points, dtype=float)
    return np.stack([points[..., i], sign * points[..., j]], axis=-1)


def pose_from_markers(joint1: np.ndarray, joint2: np.ndarray, plane: str = "xz") -> np.ndarray:
    """``(n, 3)`` poses ``(x, y, theta)`` of the middle link from its joint markers ``(n, 3)``.

    The centre is the midpoint, the heading the direction from ``joint2`` to ``joint1``; ``theta`` is
    unwrapped along the samples (NaN where a marker is missing), so that it counts whole turns.

    Examples
    --------
    >>> j1, j2 = np.array([[1.0, 0.5, 0.0]]), np.array([[0.0, 0.5, -1.0]])
    >>> pose_from_markers(j1, j2).round(4).tolist()  # Y up: (X, -Z); heading (1, -1) in the plane
    [[0.5, 0.5, -0.7854]]
    """
    a, b = planar(joint1, plane), planar(joint2, plane)
    centre = 0.5 * (a + b)
    d = a - b
    theta = unwrap(np.arctan2(d[:, 1], d[:, 0]))
    return np.column_stack([centre, theta])


def unwrap(angle: np.ndarray) -> np.ndarray:
    """``np.unwrap`` over the finite samples, NaN kept where they are."""
    angle = np.array(angle, dtype=float)
    ok = np.isfinite(angle)
    angle[ok] = np.unwrap(angle[ok])
    return angle


def yaw_from_rotation(rotation: np.ndarray, rotation_type: str, plane: str = "xz") -> np.ndarray:
    """The heading (rad, unwrapped) of a rigid body's local x axis projected on the floor ``plane``.

    Parameters
    ----------
    rotation : ndarray, shape (n, 4) or (n, 3)
        Quaternions ``(x, y, z, w)`` (Motive's order), or Euler angles in rad in the order
        ``rotation_type`` names (intrinsic rotations about the body's own axes, e.g. ``"XYZ"``).
    rotation_type : str
        ``"Quaternion"`` or an Euler order such as ``"XYZ"``.
    """
    from scipy.spatial.transform import Rotation

    rotation = np.asarray(rotation, dtype=float)
    ok = np.all(np.isfinite(rotation), axis=1)
    if rotation_type.lower() == "quaternion":
        if rotation.shape[1] != 4:
            raise DataError(f"a quaternion rotation needs 4 columns (X, Y, Z, W), got {rotation.shape[1]}")
        norms = np.linalg.norm(rotation[ok], axis=1)
        if np.any(norms < 1e-6):
            raise DataError("a rigid body's quaternion is zero in some rows: its rotation is unknown there")
        r = Rotation.from_quat(rotation[ok])
    else:
        order = rotation_type.upper()
        if sorted(order) != ["X", "Y", "Z"] or rotation.shape[1] != 3:
            raise DataError(
                f"rotation type {rotation_type!r}: expected Quaternion or an Euler order like XYZ"
            )
        r = Rotation.from_euler(order, rotation[ok])
    heading = np.full((len(rotation), 3), np.nan)
    heading[ok] = r.apply(np.array([1.0, 0.0, 0.0]))
    h = planar(heading, plane)
    level = np.hypot(h[:, 0], h[:, 1])
    if np.any(level[ok] < 1e-3):
        raise DataError(
            "the rigid body's x axis points along the vertical in some rows: its heading in the plane is "
            "undefined (check --plane)"
        )
    return unwrap(np.arctan2(h[:, 1], h[:, 0]))


def shape_from_markers(
    front: np.ndarray, joint1: np.ndarray, joint2: np.ndarray, back: np.ndarray, plane: str = "xz"
) -> np.ndarray:
    """``(n, 2)`` joint angles ``(phi1, phi2)`` (rad, in (-pi, pi]) from markers on the free ends.

    ``phi1`` is the angle of link 1 (joint 1 to the front end) from the middle link's heading, and
    ``phi2`` that of link 2 (joint 2 to the back end) from the reversed heading, with the sign of
    docs/model.md §1 (``alpha2 = theta - phi2``): ``phi1 = phi2 > 0`` is a "C" bent towards +y.
    """
    f, a, b, r = (planar(p, plane) for p in (front, joint1, joint2, back))
    d = a - b
    theta = np.arctan2(d[:, 1], d[:, 0])
    u1, u2 = f - a, r - b
    phi1 = np.arctan2(u1[:, 1], u1[:, 0]) - theta
    phi2 = theta + np.pi - np.arctan2(u2[:, 1], u2[:, 0])
    return np.column_stack([_wrapped(phi1), _wrapped(phi2)])


def _wrapped(angle: np.ndarray) -> np.ndarray:
    return np.pi - np.mod(np.pi - angle, 2 * np.pi)
