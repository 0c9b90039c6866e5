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
from dataclasses import dataclass, field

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
    from .._batch import scaled_motions

    with warnings.catch_warnings(record=True) as caught, _no_progress():
        warnings.simplefilter("always")  # (scaled_motions builds the table a bounded part at a time)
        m = scaled_motions(task.swimmer, task.gait, task.amplitudes, tol=task.tol, backend=task.backend)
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
    _watch_parent()


def _watch_parent(interval: float = 0.5) -> None:
    """Exit this worker once its parent is gone (SIGKILL leaves the pool's workers waiting forever on a
    call queue whose writer they hold themselves)."""
    import multiprocessing
    import threading
    import time

    ppid = os.getppid()
    parent = multiprocessing.parent_process()

    def watch() -> None:
        while True:
            time.sleep(interval)
            if os.getppid() != ppid or (parent is not None and not parent.is_alive()):
                os._exit(1)

    threading.Thread(target=watch, name="purcell-parent-watch", daemon=True).start()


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


#: Loggers that distributed writes to (connection attempts, lost comms, tracebacks): quiet in a sweep,
#: which says what went wrong in one line of its own.
_DASK_LOGGERS = ("distributed", "tornado", "asyncio")


def quiet_dask_loggers() -> list[tuple[object, int]]:
    """Set distributed's and tornado's loggers to CRITICAL (each one: distributed's configuration gives
    some, e.g. ``distributed.client``, levels of their own); returns their levels before."""
    import logging

    names = [n for n in logging.root.manager.loggerDict if n.split(".")[0] in _DASK_LOGGERS]
    loggers = [logging.getLogger(n) for n in sorted({*names, *_DASK_LOGGERS})]
    saved = [(lg, lg.level) for lg in loggers]
    for lg in loggers:
        lg.setLevel(logging.CRITICAL)
    return saved


@contextmanager
def _quiet_dask() -> Iterator[None]:
    saved = quiet_dask_loggers()
    try:
        yield
    finally:
        for lg, level in saved:
            lg.setLevel(level)


@contextmanager
def _no_unraisable() -> Iterator[None]:
    """A half-built ``distributed.Client`` collected here prints nothing (its ``__del__`` may fail)."""
    import gc

    hook = sys.unraisablehook
    sys.unraisablehook = lambda unraisable: None
    try:
        gc.collect()
        yield
        gc.collect()
    finally:
        sys.unraisablehook = hook


#: Seconds a sweep waits on a scheduler with no workers before saying so (and then waiting on).
WAIT_NOTICE = 10.0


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

    A worker lost mid-sweep costs only its chunks, which the scheduler runs again elsewhere; the
    scheduler lost is an error (the rows written so far are kept). :meth:`check` connects (the client
    is kept for :meth:`map`, and closed by it or by :meth:`release`).
    """

    address: str
    timeout: float = 5.0
    _state: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def describe(self, chunks: int | None = None) -> str:
        return f"dask scheduler {self.address}"

    def check(self) -> None:
        """Refuse, before any file is written, a scheduler that cannot be reached or does not answer as
        one: the client is connected here, in at most ``timeout + 2`` seconds.

        Raises
        ------
        PurcellError
            ``dask.distributed`` is not installed, the address is not ``tcp://HOST:PORT``, or no Dask
            scheduler answers there within ``timeout`` seconds.
        """
        if self._state.get("client") is None:
            self._state["client"] = self._connect()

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
        """A client of the scheduler, made in a thread of its own so that a listener that is no Dask
        scheduler (one that never answers, or answers garbage) cannot hang or crash the sweep."""
        import threading

        distributed = self._probe()
        box: dict = {}
        lock = threading.Lock()

        def connect() -> None:
            try:
                client = distributed.Client(self.address, timeout=self.timeout, set_as_default=False)
            except BaseException as e:  # noqa: BLE001 - anything at all: reported as no scheduler
                box["error"] = e
                return
            with lock:
                late = box.setdefault("client", client) is not client or box.get("gave_up")
            if late:  # the sweep gave up meanwhile
                try:
                    client.close(timeout=1)
                except BaseException:  # noqa: BLE001
                    pass

        thread = threading.Thread(target=connect, name="purcell-dask-connect", daemon=True)
        with _quiet_dask(), _no_unraisable():  # a half-built client collected here prints nothing
            thread.start()
            thread.join(self.timeout + 2)
        with lock:
            client = box.get("client")
            if client is None:
                box["gave_up"] = True
        if client is None:
            error = box.get("error")
            first = str(error).strip().splitlines()[0] if error is not None and str(error).strip() else ""
            why = f" ({type(error).__name__}: {first})" if first else ""
            raise DataError(
                f"no Dask scheduler answered at {self.address!r} within {self.timeout + 2:g} s{why}: is it "
                "a Dask scheduler's address (`dask scheduler` prints it)?"
            ) from None
        return client

    def release(self) -> None:
        """Close the client that :meth:`check` connected, if :meth:`map` did not."""
        client = self._state.pop("client", None)
        if client is not None:
            with _no_unraisable():
                try:
                    client.close(timeout=self.timeout)
                except BaseException:  # noqa: BLE001 - a scheduler gone: nothing left to close
                    pass

    def lost(self, error: BaseException | None = None) -> DataError:
        first = str(error).strip().splitlines()[0] if error is not None and str(error).strip() else ""
        why = f" ({type(error).__name__}{': ' + first if first else ''})" if error is not None else ""
        return DataError(
            f"the Dask scheduler at {self.address!r} was lost mid-sweep{why}: the rows written so far are "
            "kept; run the same sweep again to resume"
        )

    def map(self, tasks: Iterator[ChunkTask], count: int) -> Iterator[ChunkResult]:
        """:func:`compute_chunk` of each of ``tasks`` on the cluster, yielded as they finish."""
        if count == 0:
            self.release()
            return
        with _quiet_dask():
            yield from self._map(tasks)

    def _map(self, tasks: Iterator[ChunkTask]) -> Iterator[ChunkResult]:
        import time

        import distributed

        self.check()
        client = self._state["client"]
        token = uuid.uuid4().hex
        pending = None
        try:
            try:
                pending = distributed.as_completed(loop=client.loop)
                threads = sum(client.nthreads().values())
                if not threads:  # say so once, then wait on: workers may be on their way
                    end = time.monotonic() + WAIT_NOTICE
                    while not threads and time.monotonic() < end:
                        time.sleep(0.25)
                        threads = sum(client.nthreads().values())
                    if not threads:
                        print(
                            f"purcell: waiting for Dask workers at {self.address} (the scheduler has none)",
                            file=sys.stderr,
                            flush=True,
                        )
            except PurcellError:
                raise
            except Exception as e:
                raise self.lost(e) from None
            window = max(4, 3 * (threads or 1))
            it = iter(tasks)

            def submit() -> bool:
                task = next(it, None)
                if task is None:
                    return False
                key = f"purcell-sweep-{token}-{task.chunk}"
                try:
                    future = client.submit(compute_chunk, task, key=key, pure=False, retries=2)
                except Exception as e:
                    raise self.lost(e) from None
                pending.add(future)
                return True

            for _ in range(window):
                if not submit():
                    break
            done = iter(pending)
            while True:
                try:
                    future = next(done, None)
                    if future is None:
                        break
                    result = future.result()
                    future.release()
                except PurcellError:
                    raise  # the chunk's own error, raised in the worker
                except Exception as e:
                    if _is_lost(e) or client.status not in ("running", "connecting"):
                        raise self.lost(e) from None
                    raise
                yield result
                submit()
        finally:
            self._state.pop("client", None)
            with _no_unraisable():
                try:
                    futures = list(pending.futures) if pending is not None else []
                    if futures and client.status == "running":
                        client.cancel(futures)
                except Exception:  # noqa: BLE001 - a scheduler gone: nothing to cancel
                    pass
                finally:
                    try:
                        client.close(timeout=self.timeout)
                    except Exception:  # noqa: BLE001
                        pass


def _is_lost(error: BaseException) -> bool:
    """Whether ``error`` says the connection to the scheduler is gone (a closed comm, a future
    cancelled because the client lost its scheduler, a timeout)."""
    import asyncio
    import concurrent.futures

    if isinstance(error, OSError | TimeoutError | asyncio.CancelledError | concurrent.futures.CancelledError):
        return True
    name = type(error).__name__
    return name in ("CommClosedError", "FutureCancelledError", "CancelledError", "StreamClosedError")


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
