"""Clearances between links (purcell.optimize._clearance): the clash rule as constraints with gradients."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from pytest import approx

from purcell import EQUAL3, EQUAL5, EQUAL7, PAPER, SPERM, GaitError, Swimmer, clashing, outline
from purcell._geometry import _point_segment, _segment_distance
from purcell.optimize._clearance import (
    clearance,
    clearance_count,
    clearance_gradient,
    clearance_labels,
    clearance_length_gradient,
)

TWO = Swimmer.chain([1.0, 0.6], 0.02, name="two")
SEVEN = Swimmer.chain([0.3, 0.2, 0.25, 0.15, 0.2, 0.3, 0.1], 0.01, frame_link=2, name="seven")
SWIMMERS = [PAPER, EQUAL3, EQUAL5, TWO, SEVEN, EQUAL7, SPERM]
IDS = [s.name for s in SWIMMERS]
DEG = np.pi / 180


def _random_shapes(swimmer: Swimmer, count: int, seed: int) -> np.ndarray:
    """Joint angles: a third uniform in [-pi, pi], a third of those scaled towards straight, a third
    near folded flat (+-pi): clashing and not, for few links as for many."""
    rng = np.random.default_rng(seed)
    j = swimmer.n_joints
    uniform = rng.uniform(-np.pi, np.pi, (count, j))
    scaled = uniform * rng.uniform(0.0, 1.0, (count, 1)) ** 0.5
    folded = rng.choice([-1.0, 1.0], (count, j)) * (np.pi - rng.exponential(0.3, (count, j)))
    pick = rng.integers(0, 3, count)[:, None]
    return np.where(pick == 0, uniform, np.where(pick == 1, scaled, np.clip(folded, -np.pi, np.pi)))


def _boundary_shapes(swimmer: Swimmer, rays: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Shapes just clean of and just clashing at the first clash along random rays from straight."""
    direction = np.random.default_rng(seed).uniform(-1.0, 1.0, (rays, swimmer.n_joints))
    direction *= np.pi / np.abs(direction).max(axis=-1, keepdims=True)  # to the box's faces: folded
    grid = np.linspace(0.0, 1.0, 17)
    hits = clashing(swimmer, grid[:, None, None] * direction)  # (17, rays)
    keep = hits.any(axis=0)
    first = np.argmax(hits, axis=0)[keep]
    direction = direction[keep]
    clean, hit = grid[first - 1], grid[first]
    for _ in range(52):
        middle = 0.5 * (clean + hit)
        bad = clashing(swimmer, middle[:, None] * direction)
        hit, clean = np.where(bad, middle, hit), np.where(bad, clean, middle)
    return clean[:, None] * direction, hit[:, None] * direction


def _with_chain_length(swimmer: Swimmer, link: int, length: float) -> Swimmer:
    """The swimmer with chain link ``link``'s length replaced, everything else (frame link, spheres) kept."""
    own = [k for k in range(swimmer.n_links) if swimmer.chain_index(k) == link][0]
    lengths = list(swimmer.link_lengths)
    lengths[own] = length
    return dataclasses.replace(swimmer, link_lengths=tuple(lengths))


def _central(f, x: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """Central differences of ``f`` along each coordinate of ``x (n, P)`` and the spread between the
    one-sided ones (large where a kink lies within ``h``)."""
    columns, spread = [], []
    base = f(x)
    for p in range(x.shape[-1]):
        e = np.zeros(x.shape[-1])
        e[p] = h
        up, down = f(x + e), f(x - e)
        columns.append((up - down) / (2 * h))
        spread.append(np.abs((up - base) - (base - down)) / h)
    return np.stack(columns, axis=-1), np.stack(spread, axis=-1)


def test_number_and_labels_of_the_checks():
    assert [clearance_count(n) for n in (2, 3, 5, 7)] == [2, 5, 14, 27]
    for swimmer in SWIMMERS:
        assert clearance(swimmer, np.zeros(swimmer.n_joints)).shape == (clearance_count(swimmer.n_links),)
        assert len(clearance_labels(swimmer.n_links)) == clearance_count(swimmer.n_links)
    assert clearance_labels(2) == ("front end of link 0 to link 1", "back end of link 1 to link 0")
    assert clearance_labels(5)[8:11] == ("link 0 to link 2", "link 0 to link 3", "link 0 to link 4")


@pytest.mark.parametrize("swimmer", SWIMMERS, ids=IDS)
def test_agrees_with_clashing_on_random_shapes(swimmer):
    shapes = _random_shapes(swimmer, 1500, seed=swimmer.n_links)
    clash = clashing(swimmer, shapes)
    assert 0.05 < clash.mean() < 0.95  # both kinds are tried
    for signed in (True, False):
        c = clearance(swimmer, shapes, signed=signed)
        assert np.array_equal(np.any(c < 0, axis=-1), clash)


@pytest.mark.parametrize("swimmer", [PAPER, EQUAL5, TWO, SEVEN], ids=lambda s: s.name)
def test_plain_distances_are_those_of_clashing_bit_for_bit(swimmer):
    """The distances are clashing's own (purcell._geometry's point-segment and segment distances of
    purcell.outline's end points), to the last bit, so the two agree even at exact ties."""
    shapes = _random_shapes(swimmer, 500, seed=20 + swimmer.n_links)
    links = outline(swimmer, shapes).links[
        ..., [swimmer.chain_index(c) for c in range(swimmer.n_links)], :, :
    ]
    back, front = links[..., 0, :], links[..., 1, :]
    hinged = np.stack(
        [
            _point_segment(front[..., :-1, :], back[..., 1:, :], front[..., 1:, :]),
            _point_segment(back[..., 1:, :], back[..., :-1, :], front[..., :-1, :]),
        ],
        axis=-1,
    ).reshape(len(shapes), -1)  # per joint: front end of k to k + 1, back end of k + 1 to k
    i, j = np.triu_indices(swimmer.n_links, k=2)
    apart = _segment_distance(back[..., i, :], front[..., i, :], back[..., j, :], front[..., j, :])
    expected = np.concatenate([hinged, apart], axis=-1)
    assert np.array_equal(clearance(swimmer, shapes, signed=False), expected - 2 * swimmer.radius)


@pytest.mark.parametrize("swimmer", SWIMMERS, ids=IDS)
def test_agrees_with_clashing_at_the_clash_boundary(swimmer):
    clean, hit = _boundary_shapes(swimmer, 120, seed=10 + swimmer.n_links)
    assert len(clean) == 120
    for shapes in (clean, hit):
        c = clearance(swimmer, shapes)
        assert np.array_equal(np.any(c < 0, axis=-1), clashing(swimmer, shapes))
        # at the boundary the least clearance is zero, to the bisection's resolution
        scale = swimmer.total_length
        assert np.abs(c.min(axis=-1)) == approx(0.0, abs=1e-12 * scale)
    assert not clashing(swimmer, clean).any() and clashing(swimmer, hit).all()


def test_closed_form_outer_links_of_equal3():
    """phi = (b, b), 90 < b < 120 deg: the outer links' free ends face each other at height l sin b,
    l (1 + 2 cos b) apart; each free end is l sin b from the middle link (and the middle link's ends
    as far from the outer ones)."""
    length, gap = 1 / 3, 2 * EQUAL3.radius
    b = np.radians([95.0, 100.0, 110.0, 117.0])
    shapes = np.stack([b, b], axis=-1)
    c = clearance(EQUAL3, shapes)
    sin, cos = np.sin(b), np.cos(b)
    expected = np.stack([length * sin] * 4 + [length * (1 + 2 * cos)], axis=-1) - gap
    assert c == approx(expected, rel=1e-13, abs=1e-15)
    outer = clearance_gradient(EQUAL3, shapes)[:, 4]  # d/dphi of the ends' distance
    assert outer == approx(np.stack([-length * sin, -length * sin], axis=-1), rel=1e-12)
    lengths = clearance_length_gradient(EQUAL3, shapes)[:, 4]  # front, middle, back
    assert lengths == approx(np.stack([cos, np.ones_like(b), cos], axis=-1), rel=1e-12, abs=1e-15)
    # below 90 deg every nearest point is a joint: the checks are l - 2a, flat in the angles
    straightish = clearance(EQUAL3, [[0.3, 0.5], [1.0, -1.2]])
    assert straightish == approx(np.full((2, 5), length - gap), rel=1e-13)
    assert clearance_gradient(EQUAL3, [0.3, 0.5]) == approx(np.zeros((5, 2)), abs=1e-15)


def test_closed_form_two_links():
    """Links of 1 and 2 at phi = 150 deg: the free end of the short link is 1 sin 30 deg from the long
    one; the long link's free end is nearest the short link's free end, sqrt(1 + 4 + 4 cos 150)."""
    two = Swimmer.chain([1.0, 2.0], 0.02)
    phi = 150 * DEG
    d = np.sqrt(5 + 4 * np.cos(phi))
    assert clearance(two, [phi]) == approx([0.5 - 0.04, d - 0.04], rel=1e-13)
    assert clearance_gradient(two, [phi])[:, 0] == approx([np.cos(phi), -2 * np.sin(phi) / d], rel=1e-12)
    expected = [[np.sin(phi), 0.0], [(1 + 2 * np.cos(phi)) / d, (2 + np.cos(phi)) / d]]
    assert clearance_length_gradient(two, [phi]) == approx(np.array(expected), rel=1e-12, abs=1e-15)
    assert clearance_labels(2) == clearance_labels(two.n_links)  # no pairs but the hinged one


def test_crossing_lines_are_signed():
    """EQUAL3 at phi = (150, 150) deg: the outer links cross. Signed, the check is minus the least
    end-to-link distance (less than -2a, with a gradient); plain, the distance is zero (exactly -2a)."""
    gap = 2 * EQUAL3.radius
    shape = np.radians([150.0, 140.0])
    signed, plain = clearance(EQUAL3, shape), clearance(EQUAL3, shape, signed=False)
    assert plain[4] == -gap and signed[4] < -gap and signed[:4] == approx(plain[:4], abs=0)
    assert np.all(clearance_gradient(EQUAL3, shape, signed=False)[4] == 0)
    assert np.abs(clearance_gradient(EQUAL3, shape)[4]).max() > 0.01
    # continuous through the start of the crossing (the free ends meeting at 120 deg)
    b = np.radians(np.linspace(110.0, 130.0, 20001))
    outer = clearance(EQUAL3, np.stack([b, b], axis=-1))[:, 4]
    assert np.abs(np.diff(outer)).max() < 1e-4
    assert outer[0] > 0 > outer[-1]


@pytest.mark.parametrize("swimmer", SWIMMERS, ids=IDS)
def test_angle_gradient_matches_central_differences(swimmer):
    shapes = _random_shapes(swimmer, 120, seed=100 + swimmer.n_links)
    h = 1e-6
    analytic = clearance_gradient(swimmer, shapes)
    numeric, spread = _central(lambda x: clearance(swimmer, x), shapes, h)
    smooth = np.all(spread < 1e-4 * swimmer.total_length, axis=(-1, -2))  # no kink within h
    assert smooth.mean() > 0.9
    assert np.all(np.isfinite(analytic))
    scale = np.abs(numeric).max(axis=-1, keepdims=True) + 1e-3 * swimmer.total_length
    error = np.abs(analytic - numeric)[smooth] / scale[smooth]
    assert error.max() < 1e-6
    crossing = clearance(swimmer, shapes) < -2 * swimmer.radius
    if swimmer.n_links >= 5:
        assert crossing[smooth].any()  # signed crossings are among the shapes checked


@pytest.mark.parametrize("swimmer", [PAPER, EQUAL3, EQUAL5, TWO, SEVEN, SPERM], ids=lambda s: s.name)
def test_length_gradient_matches_rebuilt_swimmers(swimmer):
    shapes = _random_shapes(swimmer, 60, seed=200 + swimmer.n_links)
    analytic = clearance_length_gradient(swimmer, shapes)
    assert analytic.shape == shapes.shape[:-1] + (clearance_count(swimmer.n_links), swimmer.n_links)
    lengths = swimmer.chain_lengths
    base = clearance(swimmer, shapes)
    columns, spread = [], []
    for k, length in enumerate(lengths):
        h = 1e-6 * length
        up = clearance(_with_chain_length(swimmer, k, length + h), shapes)
        down = clearance(_with_chain_length(swimmer, k, length - h), shapes)
        columns.append((up - down) / (2 * h))
        spread.append(np.abs((up - base) - (base - down)) / h)
    numeric, spread = np.stack(columns, axis=-1), np.stack(spread, axis=-1)
    smooth = np.all(spread < 1e-4, axis=(-1, -2))
    assert smooth.mean() > 0.9
    scale = np.abs(numeric).max(axis=-1, keepdims=True) + 1e-3
    assert (np.abs(analytic - numeric)[smooth] / scale[smooth]).max() < 1e-6


def test_frame_link_and_layout_do_not_change_the_checks():
    shapes = _random_shapes(SEVEN, 50, seed=3)
    other = Swimmer.chain(list(SEVEN.chain_lengths), SEVEN.radius, frame_link=5)
    for f in (clearance, clearance_gradient, clearance_length_gradient):
        np.testing.assert_allclose(f(other, shapes), f(SEVEN, shapes), rtol=1e-12, atol=1e-12)
    chain = Swimmer.chain(list(PAPER.chain_lengths), PAPER.radius, frame_link=0)  # not the paper layout
    paper_shapes = _random_shapes(PAPER, 50, seed=4)
    for f in (clearance, clearance_gradient, clearance_length_gradient):
        np.testing.assert_allclose(f(chain, paper_shapes), f(PAPER, paper_shapes), rtol=1e-12, atol=1e-12)


def test_batches_and_degenerate_points():
    shapes = _random_shapes(EQUAL5, 12, seed=5).reshape(3, 4, 4)
    c, g, gl = (
        clearance(EQUAL5, shapes),
        clearance_gradient(EQUAL5, shapes),
        clearance_length_gradient(EQUAL5, shapes),
    )
    assert c.shape == (3, 4, 14) and g.shape == (3, 4, 14, 4) and gl.shape == (3, 4, 14, 5)
    assert c[1, 2] == approx(clearance(EQUAL5, shapes[1, 2]), abs=0)
    assert g[1, 2] == approx(clearance_gradient(EQUAL5, shapes[1, 2]), abs=0)
    # folded flat: the free ends lie on the other links, distance exactly zero, gradient finite
    folded = np.array([np.pi, -np.pi])
    assert clearance(EQUAL3, folded)[:4] == approx(np.full(4, -2 * EQUAL3.radius), abs=1e-15)
    assert np.all(np.isfinite(clearance_gradient(EQUAL3, folded)))
    assert np.all(np.isfinite(clearance_length_gradient(EQUAL3, folded)))


def test_refuses_wrong_shapes():
    with pytest.raises(GaitError, match="shapes must be"):
        clearance(EQUAL5, np.zeros(2))
    with pytest.raises(GaitError, match="shapes must be"):
        clearance_gradient(PAPER, 0.0)
    with pytest.raises(TypeError, match="real shapes"):
        clearance(PAPER, np.zeros(2, dtype=complex))
