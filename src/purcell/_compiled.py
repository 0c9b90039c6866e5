"""The compiled kernel: the integrator of :mod:`purcell._batch`, one gait per thread (numba).

Same algorithm, same nodes, same closed-form Cholesky solve as the numpy backend, so both agree to
rounding (the tests hold them to 1e-13 of the largest component). Per node it evaluates the body
velocity ``xi = -K^(-1) (B phidot)`` directly: ``B`` is never formed, only its product with the shape
rate, and the bodies' terms are accumulated in scalars. Fourier series are summed by the
angle-addition recurrence ``cos((k + 1) t) = cos(k t) cos t - sin(k t) sin t`` (and the same for the
sine), so one cosine and one sine per node whatever the number of harmonics.

Compiled on first use and cached on disk (numba's ``cache=True``: beside this file, or in the user's
cache directory where that is read-only), so later processes load it in well under a second.
"""

from __future__ import annotations

import math

import numpy as np

from . import _chebyshev as cheb
from ._hydrodynamics import _bodies

_kernel = None
_why = ""


def _build():
    global _kernel, _why
    if _kernel is not None or _why:
        return _kernel
    try:
        from ._kernel import motions
    except Exception as error:  # not installed, or broken on this platform
        _why = f"numba does not import ({type(error).__name__}: {error})"
        return None
    _kernel = motions
    return _kernel


def available() -> bool:
    return _build() is not None


def why_unavailable() -> str:
    _build()
    return _why


_tables: dict[int, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}


def _chebyshev_tables(levels: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Nodes of degree ``levels`` and every ``Q`` of degree ``1, 2, 4, ..., levels`` (flat, by offset)."""
    if levels not in _tables:
        degrees = [2**k for k in range(int(math.log2(levels)) + 1)]
        offsets = np.zeros(levels + 1, dtype=np.int64)
        blocks, at = [], 0
        for n in degrees:
            offsets[n] = at
            blocks.append(cheb.antiderivative_matrix(n).ravel())
            at += (n + 1) ** 2
        _tables[levels] = (cheb.nodes(levels), np.concatenate(blocks), offsets)
    return _tables[levels]


def net_motions(swimmer, batch, tol: float, fixed: int | None, levels: int):
    """Net motions, errors and nodes of every gait of ``batch`` (see :func:`purcell._batch.net_motions`)."""
    from . import _budget
    from ._batch import _CHUNK_GAITS, FIRST_NODES

    kernel = _build()
    bodies = _bodies(swimmer)
    chain = bodies.chain
    first = fixed or FIRST_NODES
    # what the gaits need: the tables up to the finest level any of them may reach
    s_fine, Qflat, qoff = _chebyshev_tables(levels)
    G = len(batch)
    motion, error, nodes = np.empty((G, 3)), np.empty(G), np.empty(G, dtype=np.int64)
    args = (
        bodies.link.astype(np.int64),
        np.ascontiguousarray(bodies.offset, dtype=float).reshape(-1, 2),
        bodies.isotropic.astype(float),
        bodies.normal_extra.astype(float),
        bodies.rotational.astype(float),
        np.ascontiguousarray(chain.angle_map),
        np.ascontiguousarray(chain.center_map),
        s_fine,
        Qflat,
        qoff,
        int(first),
        int(levels),
        fixed is not None,
        float(tol),
        1.0 / swimmer.l0,
    )
    for lo in range(0, G, _CHUNK_GAITS):
        hi = min(G, lo + _CHUNK_GAITS)
        part = batch.select(np.arange(lo, hi)) if (lo, hi) != (0, G) else batch
        _run(kernel, part, args, motion[lo:hi], error[lo:hi], nodes[lo:hi])
        _budget.progress(f"integrated {hi:,} of {G:,} gaits")
    return motion, error, nodes


def _run(kernel, part, args, motion, error, nodes) -> None:
    kernel(
        part.start,
        np.ascontiguousarray(part.base),
        np.ascontiguousarray(part.slope),
        part.t0,
        part.span,
        part.series,
        part.harmonics,
        np.ascontiguousarray(part.cos),
        np.ascontiguousarray(part.sin),
        *args,
        motion,
        error,
        nodes,
    )
