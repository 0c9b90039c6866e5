"""Where a sweep's chunks run: in this process, in a local process pool, or on a Dask cluster.

Every executor calls the same :func:`compute_chunk` on the same :class:`~purcell.sweep.ChunkTask`
values (the chunking is the grid's, the backend resolved once in the spec), so the rows are identical
bit for bit whichever ran them. An executor's :meth:`map` yields the results as chunks finish (in any
order), keeping a bounded number in flight, and stops its workers when the generator is closed.
"""

from __future__ import annotations

import os
import signal
import sys
import uuid
import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np

from .._errors import AccuracyWarning, DataError, PurcellError
from ._grid import ChunkTask

__all__ = ["ChunkResult", "compute_chunk", "LocalExecutor", "DaskExecutor"]


@dataclass(frozen=True, eq=False)
class ChunkResult:
    """The net motions of one chunk, and the warnings its integration raised (other than accuracy:
    the error estimates are in the rows)."""

    chunk: int
    start: int
    amplitudes: np.ndarray
    motion: np.ndarray
    error_estimate: np.ndarray
    nodes: np.ndarray
    warnings: tuple[tuple[str, str], ...] = ()


@contextmanager
def _no_progress() -> Iterator[None]:
    """The sweep reports its own progress: the batched integrator's messages are held back."""
    from .. import _budget

    saved = list(_budget._progress)
    _budget._progress.clear()
    try:
        yield
    finally:
        _budget._progress[:] = saved


def compute_chunk(task: ChunkTask) -> ChunkResult:
    """Integrate one chunk: the gait at each of the task's amplitudes on its swimmer."""
    from .._batch import GaitBatch, net_motions

    with warnings.catch_warnings(record=True) as caught, _no_progress():
        warnings.simplefilter("always")
        batch = GaitBatch.scaled(task.gait, task.amplitudes)
        m = net_motions(task.swimmer, batch, tol=task.tol, backend=task.backend)
    seen: dict[tuple[str, str], None] = {}
    for w in caught:
        if not issubclass(w.category, AccuracyWarning):
            seen[(w.category.__name__, str(w.message))] = None
    return ChunkResult(
        task.chunk, task.start, task.amplitudes, m.motion, m.error_estimate, m.nodes, tuple(seen)
    )


def _init_worker() -> None:
    """A pool worker: numba single-threaded (set before anything imports numba), Ctrl-C left to the
    parent (which stops the pool)."""
    os.environ["NUMBA_NUM_THREADS"] = "1"
    if "numba" in sys.modules:  # imported already (a preloaded module): limit its threads instead
        sys.modules["numba"].set_num_threads(1)
    signal.signal(signal.SIGINT, signal.SIG_IGN)


@dataclass(frozen=True)
class LocalExecutor:
    """Chunks on this machine: a process pool of ``workers`` ('spawn' context), or this process alone.

    Parameters
    ----------
    workers : int, optional
        Processes; default ``os.cpu_count()``. With 1 (or a single chunk to do) the chunks run in this
        process, numba with its own threads; pool workers run numba single-threaded
        (``NUMBA_NUM_THREADS=1``), so that workers x threads do not oversubscribe the cores.
    """

    workers: int | None = None

    def __post_init__(self) -> None:
        w = self.workers
        if w is not None and (isinstance(w, bool) or not isinstance(w, int) or w < 1):
            raise DataError(f"workers must be a whole number, at least 1, got {w!r}")

    def describe(self, chunks: int | None = None) -> str:
        """Where ``chunks`` chunks run (a pool runs no more workers than chunks, and one in process)."""
        workers = self.workers or os.cpu_count() or 1
        if chunks is not None:
            workers = min(workers, chunks)
        return "local, in this process" if workers <= 1 else f"local, {workers} worker processes"

    def check(self) -> None:
        """Nothing to check before a local sweep."""

    def map(self, tasks: Iterator[ChunkTask], count: int) -> Iterator[ChunkResult]:
        """:func:`compute_chunk` of each of ``tasks`` (``count`` of them), yielded as they finish."""
        workers = min(self.workers or os.cpu_count() or 1, count)
        if workers <= 1:
            for task in tasks:
                yield compute_chunk(task)
            return
        import multiprocessing
        from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
        from concurrent.futures.process import BrokenProcessPool

        pool = ProcessPoolExecutor(
            workers, mp_context=multiprocessing.get_context("spawn"), initializer=_init_worker
        )
        pending: set = set()
        try:
            for task in tasks:
                pending.add(pool.submit(compute_chunk, task))
                while len(pending) >= 2 * workers:
                    done, pending = wait(pending, return_when=FIRST_COMPLETED)
                    yield from (f.result() for f in sorted(done, key=_order))
            while pending:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                yield from (f.result() for f in sorted(done, key=_order))
        except BrokenProcessPool as e:
            raise PurcellError(
                f"a worker process of the sweep died ({e}): the rows written so far are kept; run the same "
                "sweep again to resume (a script that calls run_sweep with a process pool needs "
                "`if __name__ == '__main__':` around the call)"
            ) from None
        finally:
            # Chunks not started are dropped; those running finish (a chunk takes about a second) and the
            # workers then exit by themselves. A worker is never killed: one killed while it sends its
            # result leaves the pool's reader blocked on half a message, and the process hung at exit.
            pool.shutdown(wait=False, cancel_futures=True)


def _order(future) -> int:
    try:
        return future.result().chunk
    except BaseException:
        return -1


@dataclass(frozen=True)
class DaskExecutor:
    """Chunks on an existing Dask distributed cluster (needs ``dask[distributed]``: the extra
    ``purcell[distributed]``).

    Parameters
    ----------
    address : str
        The scheduler, ``tcp://HOST:PORT``.
    timeout : float, default 5
        Seconds to reach it before giving up with an error.

    A worker lost mid-sweep costs only its chunks, which the scheduler runs again elsewhere.
    """

    address: str
    timeout: float = 5.0

    def describe(self, chunks: int | None = None) -> str:
        return f"dask scheduler {self.address}"

    def check(self) -> None:
        """Refuse, before any file is written, a scheduler that cannot be reached.

        Raises
        ------
        PurcellError
            ``dask.distributed`` is not installed, the address is not ``tcp://HOST:PORT``, or nothing
            answers there within ``timeout`` seconds.
        """
        self._probe()

    def _probe(self):
        try:
            import distributed
        except ImportError:
            raise PurcellError(
                "--scheduler needs dask.distributed, which is not installed: pip install "
                "'purcell[distributed]' (or 'dask[distributed]')"
            ) from None
        host, port = _host_port(self.address)
        import socket

        try:  # a quick probe first: distributed's own failure leaves a client that takes long to die
            socket.create_connection((host, port), timeout=self.timeout).close()
        except OSError as e:
            raise DataError(
                f"cannot reach the Dask scheduler at {self.address!r}: {e.strerror or e} "
                "(is it running? start one with `dask scheduler`)"
            ) from None
        return distributed

    def _connect(self):
        distributed = self._probe()
        try:
            return distributed.Client(self.address, timeout=self.timeout, set_as_default=False)
        except (OSError, TimeoutError, ValueError) as e:
            raise DataError(f"cannot connect to the Dask scheduler at {self.address!r}: {e}") from None

    def map(self, tasks: Iterator[ChunkTask], count: int) -> Iterator[ChunkResult]:
        """:func:`compute_chunk` of each of ``tasks`` on the cluster, yielded as they finish."""
        if count == 0:
            return
        import distributed

        client = self._connect()
        token = uuid.uuid4().hex
        pending = distributed.as_completed(loop=client.loop)
        try:
            threads = sum(client.nthreads().values()) or 1
            window = max(4, 3 * threads)
            it = iter(tasks)

            def submit() -> bool:
                task = next(it, None)
                if task is None:
                    return False
                key = f"purcell-sweep-{token}-{task.chunk}"
                pending.add(client.submit(compute_chunk, task, key=key, pure=False, retries=2))
                return True

            for _ in range(window):
                if not submit():
                    break
            for future in pending:
                result = future.result()
                future.release()
                yield result
                submit()
        finally:
            try:
                futures = list(pending.futures)
                if futures:
                    client.cancel(futures)
            finally:
                client.close(timeout=self.timeout)


def _host_port(address: str) -> tuple[str, int]:
    text = address.strip()
    scheme, sep, rest = text.partition("://")
    if not sep:
        scheme, rest = "tcp", text
    if scheme != "tcp":
        raise DataError(f"--scheduler takes tcp://HOST:PORT, got {address!r}")
    host, colon, port = rest.rpartition(":")
    host = host.strip("[]")
    if not colon or not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise DataError(f"--scheduler takes tcp://HOST:PORT (a port from 1 to 65535), got {address!r}")
    return host, int(port)
