"""The compiled kernel itself (numba): imported only by :mod:`purcell._compiled`, where numba imports.

See :mod:`purcell._compiled` for what it computes; the functions are module-level so that numba's
on-disk cache finds them again in the next process.
"""

import math

import numpy as np
from numba import njit, prange

#: Rows of the kernel's scratch block per link (7) and in all (``7 N + 9``): see :func:`velocities`.
ROWS_PER_LINK, EXTRA_ROWS = 7, 9


@njit(cache=True, nogil=True)
def velocities(phi, dphi, link, offset, iso, extra, rot, angle_map, center_map, work, out, q):
    """``xi`` at the first ``q`` columns of shapes ``phi`` (J, .) with rates ``dphi`` (docs/model.md §3).

    Written as the one-shape formula with the loop over the shapes innermost, so that all but the
    link angles' cosines and sines run as vector instructions: link frames and centres (``cx, cy``),
    the centres' velocities from the shape rate (``vx, vy``), then per body its resistance ``P``, the
    sums ``K`` and ``b = B phidot``, and per shape ``-K^(-1) b`` by the closed-form Cholesky
    factorisation of :func:`purcell._batch.cholesky_solve`. ``work`` holds ``7 N + 9`` rows.
    """
    N, J = angle_map.shape
    tx, ty, cx, cy = work[0:N], work[N : 2 * N], work[2 * N : 3 * N], work[3 * N : 4 * N]
    da, vx, vy = work[4 * N : 5 * N], work[5 * N : 6 * N], work[6 * N : 7 * N]
    K, b = work[7 * N : 7 * N + 6], work[7 * N + 6 : 7 * N + 9]
    for k in range(N):
        moving = False
        for i in range(q):
            tx[k, i] = 0.0
            da[k, i] = 0.0
        for j in range(J):
            w = angle_map[k, j]
            if w != 0.0:
                moving = True
                for i in range(q):
                    tx[k, i] += w * phi[j, i]
                    da[k, i] += w * dphi[j, i]
        if moving:
            for i in range(q):
                a = tx[k, i]
                tx[k, i] = np.cos(a)
                ty[k, i] = np.sin(a)
        else:  # the reference link: along x at every shape
            for i in range(q):
                tx[k, i] = 1.0
                ty[k, i] = 0.0
    for k in range(N):  # centres sum_m C[k, m] t_m, and their rates sum_m C[k, m] n_m da_m
        for i in range(q):
            cx[k, i] = cy[k, i] = vx[k, i] = vy[k, i] = 0.0
        for m in range(N):
            c = center_map[k, m]
            if c != 0.0:
                for i in range(q):
                    cx[k, i] += c * tx[m, i]
                    cy[k, i] += c * ty[m, i]
                    vx[k, i] += c * (-ty[m, i]) * da[m, i]
                    vy[k, i] += c * tx[m, i] * da[m, i]
    for r in range(9):
        for i in range(q):
            work[7 * N + r, i] = 0.0
    for body in range(link.size):
        k = link[body]
        u, v = offset[body, 0], offset[body, 1]
        a, c, d = iso[body], extra[body], rot[body]
        for i in range(q):
            t_x, t_y = tx[k, i], ty[k, i]
            nx, ny = -t_y, t_x
            rx = cx[k, i] + u * t_x + v * nx
            ry = cy[k, i] + u * t_y + v * ny
            wx = vx[k, i] + (u * nx - v * t_x) * da[k, i]  # the point's velocity from the shape rate
            wy = vy[k, i] + (u * ny - v * t_y) * da[k, i]
            p00 = a + c * nx * nx
            p01 = c * nx * ny
            p11 = a + c * ny * ny
            px, py = -ry, rx  # omega x r per unit omega
            ppx = p00 * px + p01 * py
            ppy = p01 * px + p11 * py
            K[0, i] += p00
            K[1, i] += p01
            K[2, i] += ppx
            K[3, i] += p11
            K[4, i] += ppy
            K[5, i] += px * ppx + py * ppy + d
            pvx = p00 * wx + p01 * wy
            pvy = p01 * wx + p11 * wy
            b[0, i] += pvx
            b[1, i] += pvy
            b[2, i] += px * pvx + py * pvy + d * da[k, i]
    for i in range(q):  # -K^(-1) b; nan where K is not positive definite
        l00 = np.sqrt(K[0, i])
        l10 = K[1, i] / l00
        l20 = K[2, i] / l00
        l11 = np.sqrt(K[3, i] - l10 * l10)
        l21 = (K[4, i] - l20 * l10) / l11
        l22 = np.sqrt(K[5, i] - l20 * l20 - l21 * l21)
        y0 = b[0, i] / l00
        y1 = (b[1, i] - l10 * y0) / l11
        y2 = (b[2, i] - l20 * y0 - l21 * y1) / l22
        x2 = y2 / l22
        x1 = (y1 - l21 * x2) / l11
        x0 = (y0 - l10 * x1 - l20 * x2) / l00
        out[0, i] = -x0
        out[1, i] = -x1
        out[2, i] = -x2


@njit(cache=True, nogil=True, inline="always")
def sample(p, s, base, slope, t0, span, series, harmonics, cos, sin, phi, dphi, col):
    """``phi[:, col]`` and ``dphi[:, col]``: the shape and ``d phi / ds`` of piece ``p`` at ``s``."""
    J = base.shape[1]
    for j in range(J):
        phi[j, col] = base[p, j] + s * slope[p, j]
        dphi[j, col] = slope[p, j]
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
            phi[j, col] += cos[row, j] * ck + sin[row, j] * sk
            dphi[j, col] += h * order * (sin[row, j] * ck - cos[row, j] * sk)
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
def evaluate(xi, lo, first, stride, s_fine, table, model, scratch):
    """Body velocities at nodes ``first, first + stride, ...`` (of ``s_fine``) of every piece of a gait,
    a piece's nodes at once."""
    base, slope, t0, span, series, harmonics, cos, sin = table[1:]
    link, offset, iso, extra, rot, angle_map, center_map = model
    phi, dphi, work, out = scratch
    for p in range(xi.shape[0]):
        q = 0
        for i in range(first, s_fine.size, stride):
            sample(lo + p, s_fine[i], base, slope, t0, span, series, harmonics, cos, sin, phi, dphi, q)
            q += 1
        velocities(phi, dphi, link, offset, iso, extra, rot, angle_map, center_map, work, out, q)
        q = 0
        for i in range(first, s_fine.size, stride):
            xi[p, i, 0], xi[p, i, 1], xi[p, i, 2] = out[0, q], out[1, q], out[2, q]
            q += 1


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
    width = levels + 1
    scratch = (
        np.empty((J, width), dtype=kind),  # shapes of one piece's nodes
        np.empty((J, width), dtype=kind),  # their rates
        np.empty((ROWS_PER_LINK * N + EXTRA_ROWS, width), dtype=kind),
        np.empty((3, width), dtype=kind),  # their body velocities
    )
    n = first
    stride = levels // n
    evaluate(xi, lo, 0, stride, s_fine, table, model, scratch)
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
        evaluate(xi, lo, half, stride, s_fine, table, model, scratch)  # the odd nodes of the next level
        n, stride = 2 * n, half
    motion[g, 0], motion[g, 1], motion[g, 2] = net[0], net[1], net[2]
    error[g] = err
    nodes[g] = n + 1


@njit(cache=True, parallel=True, nogil=True)
def motions(table, model, chebyshev, settings, out):
    """:func:`one_gait` of every gait of the batch, in parallel (see ``purcell._compiled._run`` for
    how the gaits are handed out)."""
    for g in prange(table[0].size - 1):
        one_gait(g, table, model, chebyshev, settings, out)
