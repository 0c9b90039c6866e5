"""The compiled kernel itself (numba): imported only by :mod:`purcell._compiled`, where numba imports.

See :mod:`purcell._compiled` for what it computes; the functions are module-level so that numba's
on-disk cache finds them again in the next process.
"""

import math

import numpy as np
from numba import njit, prange


@njit(cache=True, nogil=True, inline="always")
def velocity(phi, dphi, link, offset, iso, extra, rot, angle_map, center_map, work, out):
    """``xi`` (3,) at one shape ``phi`` with rate ``dphi`` (docs/model.md §3)."""
    N, J = angle_map.shape
    tx, ty, cx, cy, da = work[0], work[1], work[2], work[3], work[4]
    for k in range(N):
        a = 0.0
        r = 0.0
        for j in range(J):
            a += angle_map[k, j] * phi[j]
            r += angle_map[k, j] * dphi[j]
        da[k] = r
        if a == 0.0:  # the reference link, at every shape: no transcendental needed
            tx[k] = 1.0
            ty[k] = 0.0
        else:
            tx[k] = np.cos(a)
            ty[k] = np.sin(a)
    for k in range(N):
        x = 0.0
        y = 0.0
        for m in range(N):
            x += center_map[k, m] * tx[m]
            y += center_map[k, m] * ty[m]
        cx[k] = x
        cy[k] = y
    k00 = k01 = k02 = k11 = k12 = k22 = 0.0
    b0 = b1 = b2 = 0.0
    for b in range(link.size):
        k = link[b]
        u, v = offset[b, 0], offset[b, 1]
        nx, ny = -ty[k], tx[k]
        rx = cx[k] + u * tx[k] + v * nx
        ry = cy[k] + u * ty[k] + v * ny
        # the point's velocity from the shape rate: sum_m C[k, m] n_m da_m + (u n_k - v t_k) da_k
        vx = 0.0
        vy = 0.0
        for m in range(N):
            vx += center_map[k, m] * (-ty[m]) * da[m]
            vy += center_map[k, m] * tx[m] * da[m]
        vx += (u * nx - v * tx[k]) * da[k]
        vy += (u * ny - v * ty[k]) * da[k]
        a, c = iso[b], extra[b]
        p00 = a + c * nx * nx
        p01 = c * nx * ny
        p11 = a + c * ny * ny
        px, py = -ry, rx  # omega x r per unit omega
        ppx = p00 * px + p01 * py
        ppy = p01 * px + p11 * py
        k00 += p00
        k01 += p01
        k11 += p11
        k02 += ppx
        k12 += ppy
        k22 += px * ppx + py * ppy + rot[b]
        pvx = p00 * vx + p01 * vy
        pvy = p01 * vx + p11 * vy
        b0 += pvx
        b1 += pvy
        b2 += px * pvx + py * pvy + rot[b] * da[k]
    # -K^(-1) b by Cholesky, as purcell._batch.cholesky_solve
    l00 = np.sqrt(k00)  # nan where K is not positive definite
    l10 = k01 / l00
    l20 = k02 / l00
    q = k11 - l10 * l10
    l11 = np.sqrt(q)
    l21 = (k12 - l20 * l10) / l11
    q = k22 - l20 * l20 - l21 * l21
    l22 = np.sqrt(q)
    y0 = b0 / l00
    y1 = (b1 - l10 * y0) / l11
    y2 = (b2 - l20 * y0 - l21 * y1) / l22
    x2 = y2 / l22
    x1 = (y1 - l21 * x2) / l11
    x0 = (y0 - l10 * x1 - l20 * x2) / l00
    out[0] = -x0
    out[1] = -x1
    out[2] = -x2


@njit(cache=True, nogil=True, inline="always")
def sample(p, s, base, slope, t0, span, series, harmonics, cos, sin, phi, dphi):
    """``phi`` and ``d phi / ds`` of piece ``p`` at ``s``."""
    J = base.shape[1]
    for j in range(J):
        phi[j] = base[p, j] + s * slope[p, j]
        dphi[j] = slope[p, j]
    k = series[p]
    if k < 0:
        return
    h = span[p]
    t = t0[p] + h * s
    c1, s1 = math.cos(t), math.sin(t)
    ck, sk = c1, s1
    order = 1.0
    for row in range(harmonics[k], harmonics[k + 1]):
        for j in range(J):
            phi[j] += cos[row, j] * ck + sin[row, j] * sk
            dphi[j] += h * order * (sin[row, j] * ck - cos[row, j] * sk)
        ck, sk = ck * c1 - sk * s1, sk * c1 + ck * s1
        order += 1.0


@njit(cache=True, nogil=True)
def level_net(xi, m, n, stride, Qflat, qoff, out):
    """Net motion from ``xi[:, ::stride]`` (``n + 1`` nodes per piece) into ``out`` (3,).

    ``Qflat[qoff[n]:]`` holds the transpose of the antiderivative matrix of degree ``n``, so that
    ``theta = Q omega`` runs as contiguous multiply-adds over the nodes, one column at a time (each
    ``theta_i`` still sums over ``j`` in order).
    """
    QT = Qflat[qoff[n] : qoff[n] + (n + 1) * (n + 1)].reshape(n + 1, n + 1)
    theta = np.empty(n + 1, dtype=xi.dtype)
    heading = 0.0
    x = 0.0
    y = 0.0
    for p in range(m):
        theta[:] = 0.0
        for j in range(n + 1):
            w = xi[p, j * stride, 2]
            row = QT[j]
            for i in range(n + 1):
                theta[i] += row[i] * w
        ex = 0.0
        ey = 0.0
        weights = QT[:, n]
        for j in range(n + 1):
            w = weights[j]
            c, sn = np.cos(theta[j]), np.sin(theta[j])
            vx, vy = xi[p, j * stride, 0], xi[p, j * stride, 1]
            ex += w * (c * vx - sn * vy)
            ey += w * (sn * vx + c * vy)
        c, sn = np.cos(heading), np.sin(heading)
        x += c * ex - sn * ey
        y += sn * ex + c * ey
        heading += theta[n]
    out[0] = x
    out[1] = y
    out[2] = heading


@njit(cache=True, nogil=True)
def evaluate(xi, lo, first, stride, s_fine, table, model, work, phi, dphi, v):
    """Body velocities at nodes ``first, first + stride, ...`` (of ``s_fine``) of every piece of a gait."""
    base, slope, t0, span, series, harmonics, cos, sin = table[1:]
    link, offset, iso, extra, rot, angle_map, center_map = model
    for p in range(xi.shape[0]):
        for i in range(first, s_fine.size, stride):
            sample(lo + p, s_fine[i], base, slope, t0, span, series, harmonics, cos, sin, phi, dphi)
            velocity(phi, dphi, link, offset, iso, extra, rot, angle_map, center_map, work, v)
            xi[p, i, 0], xi[p, i, 1], xi[p, i, 2] = v[0], v[1], v[2]


@njit(cache=True, nogil=True)
def one_gait(g, table, model, chebyshev, settings, out):
    """The net motion of gait ``g``, doubling its nodes until its error estimate meets ``tol``.

    ``table`` is the batch's arrays (``start, base, slope, t0, span, series, harmonics, cos, sin``),
    ``model`` the swimmer's (``link, offset, iso, extra, rot, angle_map, center_map``), ``chebyshev``
    the nodes and transposed ``Q`` tables, ``settings`` ``(first, levels, fixed, tol, inv_l0)`` and
    ``out`` the ``(motion, error, nodes)`` arrays written at row ``g``.
    """
    start = table[0]
    angle_map = model[5]
    s_fine, Qflat, qoff = chebyshev
    first, levels, fixed, tol, inv_l0 = settings
    motion, error, nodes = out
    lo, hi = start[g], start[g + 1]
    N, J = angle_map.shape
    kind = motion.dtype  # float64, or complex128 for a complex-step derivative
    xi = np.empty((hi - lo, levels + 1, 3), dtype=kind)
    work = np.empty((6, N), dtype=kind)
    phi, dphi, v = np.empty(J, dtype=kind), np.empty(J, dtype=kind), np.empty(3, dtype=kind)
    n = first
    stride = levels // n
    evaluate(xi, lo, 0, stride, s_fine, table, model, work, phi, dphi, v)
    previous, net = np.empty(3, dtype=kind), np.empty(3, dtype=kind)
    level_net(xi, hi - lo, n // 2, 2 * stride, Qflat, qoff, previous)
    while True:
        level_net(xi, hi - lo, n, stride, Qflat, qoff, net)
        err = max(
            abs(net[0] - previous[0]) * inv_l0, abs(net[1] - previous[1]) * inv_l0, abs(net[2] - previous[2])
        )
        if not err == err:  # nan: the doubling cannot help
            err = math.inf
        if err <= tol or fixed or 2 * n > levels or err == math.inf:
            break
        previous[:] = net
        half = stride // 2
        evaluate(
            xi, lo, half, stride, s_fine, table, model, work, phi, dphi, v
        )  # the odd nodes of the next level
        n, stride = 2 * n, half
    motion[g, 0], motion[g, 1], motion[g, 2] = net[0], net[1], net[2]
    error[g] = err
    nodes[g] = n + 1


@njit(cache=True, parallel=True, nogil=True)
def motions(table, model, chebyshev, settings, out):
    """:func:`one_gait` of every gait of the batch, in parallel."""
    for g in prange(table[0].size - 1):
        one_gait(g, table, model, chebyshev, settings, out)
