"""The experiment pipeline (issue 9): pose from markers, cleaning, per-period motion, synthetic takes.

The answers are known: a synthetic take is a simulated swimmer sampled exactly, so the pipeline must
give back the simulated net motion per period (to rounding without noise, within the noise's standard
error with it), and the relations of the model must hold (a later start conjugates the motion of a
period: ``A' = A(q(s))^-1 A A(q(s))``).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import purcell as pc
from purcell.tracking._clean import clean
from purcell.tracking._periods import per_period
from purcell.tracking._planar import planar, pose_from_markers, shape_from_markers, yaw_from_rotation
from purcell.tracking._synth import synthetic_take

SQUARE = pc.gait_preset(1, math.radians(55))


def _se2(q):
    c, s = math.cos(q[2]), math.sin(q[2])
    return np.array([[c, -s, q[0]], [s, c, q[1]], [0, 0, 1.0]])


def _xyt(a):
    return np.array([a[0, 2], a[1, 2], math.atan2(a[1, 0], a[0, 0])])


@pytest.fixture(scope="module")
def take():
    return synthetic_take(pc.PAPER, SQUARE, period=4.0, periods=5, rate=100.0, ends=True)


def test_the_plane_is_right_handed_about_the_up_axis():
    """Turning about the up axis by +a (counter-clockwise seen from above) turns theta by +a, in every
    plane; Motive's Y-up world maps to (X, -Z)."""
    for plane, up in (("xz", "y"), ("xy", "z"), ("yz", "x")):
        for a in (0.3, 2.0, -1.2):
            body_x = {"y": [1, 0, 0], "z": [1, 0, 0], "x": [0, 1, 0]}[up]
            heading = Rotation.from_euler(up, a).apply(body_x)
            got = planar(heading[None], plane)[0]
            assert math.atan2(got[1], got[0]) == pytest.approx(a)
    assert planar(np.array([[1.0, 2.0, 3.0]]), "xz").tolist() == [[1.0, -3.0]]


def test_a_rigid_body_turned_about_the_vertical_has_that_yaw():
    angles = np.linspace(-3, 9, 50)  # more than a turn: unwrapped
    quaternions = Rotation.from_euler("y", angles[:, None]).as_quat()  # scalar last: Motive's X, Y, Z, W
    assert yaw_from_rotation(quaternions, "Quaternion") == pytest.approx(angles)
    tilted = Rotation.from_euler("YX", np.column_stack([angles, np.full(50, 0.2)]))  # a tilt about x too
    assert yaw_from_rotation(tilted.as_quat(), "Quaternion") == pytest.approx(angles)
    euler = np.column_stack([np.zeros(50), angles, np.zeros(50)])
    assert yaw_from_rotation(euler, "XYZ") == pytest.approx(angles)


def test_the_markers_give_back_the_simulated_pose_and_shape(take):
    pose = pose_from_markers(take.markers["J1"], take.markers["J2"])
    assert np.abs(pose - take.pose).max() < 1e-13
    shape = shape_from_markers(take.markers["F"], take.markers["J1"], take.markers["J2"], take.markers["B"])
    assert np.abs(shape - take.shape).max() < 1e-12


def test_every_period_of_an_exact_take_is_the_simulated_net_motion(take):
    pose = pose_from_markers(take.markers["J1"], take.markers["J2"])
    motion = per_period(clean(take.frames, pose, take.rate, window=1), 4.0)
    net = pc.net_motion(pc.PAPER, SQUARE)
    truth = np.array([net.x, net.y, net.theta]) * np.array([0.01, 0.01, 1.0])  # cm -> m
    assert len(motion.usable) == 5
    assert np.abs(motion.values() - truth).max() < 1e-12
    assert motion.mean["x"] == pytest.approx(truth[0], abs=1e-13)


def test_a_later_start_conjugates_the_motion_of_a_period(take):
    """From a start s inside the period, A' = A(q(s))^-1 A_gamma A(q(s)) (docs/model.md §5)."""
    pose = pose_from_markers(take.markers["J1"], take.markers["J2"])
    cleaned = clean(take.frames, pose, take.rate, window=1)
    s = 1.37
    later = per_period(cleaned, 4.0, s)
    q = np.array([np.interp(s, cleaned.time, pose[:, c]) for c in range(3)])
    net = pc.net_motion(pc.PAPER, SQUARE)
    a = _se2([net.x * 0.01, net.y * 0.01, net.theta])
    expected = _xyt(np.linalg.inv(_se2(q)) @ a @ _se2(q))
    # q(s) between two samples is interpolated linearly: the error is that of the interpolation
    assert np.abs(later.values() - expected).max() < 2e-5


def test_noise_is_averaged_out_within_its_standard_error():
    t = synthetic_take(pc.PAPER, SQUARE, period=4.0, periods=12, rate=100.0, noise=0.5e-3, seed=3)
    pose = pose_from_markers(t.markers["J1"], t.markers["J2"])
    motion = per_period(clean(t.frames, pose, t.rate, window=5), 4.0)
    net = pc.net_motion(pc.PAPER, SQUARE)
    truth = {"x": net.x * 0.01, "y": net.y * 0.01, "theta": net.theta}
    n = len(motion.usable)
    for c in ("x", "y", "theta"):
        assert abs(motion.mean[c] - truth[c]) < 4 * motion.std[c] / math.sqrt(n) + 1e-5, c
    assert 0 < motion.std["x"] < 1e-3  # the noise shows in the scatter, at its scale


def test_short_gaps_are_filled_and_long_ones_leave_their_periods_out():
    t = synthetic_take(
        pc.PAPER, SQUARE, period=4.0, periods=6, rate=100.0, dropout=0.02, gap_frames=150, seed=1
    )
    pose = pose_from_markers(t.markers["J1"], t.markers["J2"])
    cleaned = clean(t.frames, pose, t.rate, max_gap=10, window=1)
    long = [g for g in cleaned.gaps if not g.filled]
    assert len(long) == 1 and long[0].frames >= 150
    touched = {int(long[0].start_s // 4) + 1, int(long[0].end_s // 4) + 1}
    motion = per_period(cleaned, 4.0)
    assert {p.k for p in motion.periods if not p.usable} == touched
    net = pc.net_motion(pc.PAPER, SQUARE)
    # short gaps filled linearly: the per-period motion is still the simulation's, to the filling error
    assert np.abs(motion.values()[:, 0] - net.x * 0.01).max() < 2e-4


def test_dropped_frames_of_a_trimmed_take_are_gaps_too():
    frames = np.array([0, 1, 2, 3, 10, 11, 12, 13, 14, 15])
    values = np.column_stack([frames * 0.5, frames * 0.0, frames * 0.1]).astype(float)
    cleaned = clean(frames, values, 10.0, max_gap=10, window=1)
    assert [(g.first_frame, g.last_frame, g.filled) for g in cleaned.gaps] == [(4, 9, True)]
    assert cleaned.pose[:, 0] == pytest.approx(np.arange(16) * 0.5)  # linear motion: filled exactly


def test_the_moving_average_keeps_a_line_and_stays_away_from_gaps():
    values = np.column_stack([np.arange(40.0), np.zeros(40), np.zeros(40)])
    values[20:30] = np.nan
    cleaned = clean(np.arange(40), values, 1.0, max_gap=3, window=5)
    x = cleaned.pose[:, 0]
    assert x[2:18] == pytest.approx(np.arange(2.0, 18.0))  # a line is its own average
    assert np.all(np.isnan(x[18:32]))  # the gap, and two frames either side of it
    assert np.all(np.isnan(x[:2])) and np.all(np.isnan(x[-2:]))  # where the window does not fit
    assert x[2] == pytest.approx(2.0)


@pytest.mark.parametrize(
    ("period", "start", "fragment"),
    [
        (0.0, 0.0, "positive number of seconds"),
        (30.0, 0.0, "longer than the take"),
        (4.0, 25.0, "outside the take"),
        (11.0, 0.0, "at least 2 are needed"),
    ],
)
def test_periods_that_cannot_be_measured_are_refused(take, period, start, fragment):
    pose = pose_from_markers(take.markers["J1"], take.markers["J2"])
    cleaned = clean(take.frames, pose, take.rate, window=1)
    with pytest.raises(pc.DataError, match=fragment):
        per_period(cleaned, period, start)


def test_cleaning_refuses_what_it_cannot_do():
    with pytest.raises(pc.DataError, match="odd number"):
        clean(np.arange(5), np.zeros((5, 3)), 1.0, window=4)
    with pytest.raises(pc.DataError, match="do not increase: frame 1 follows frame 2"):
        clean(np.array([0, 2, 1]), np.zeros((3, 3)), 1.0)
