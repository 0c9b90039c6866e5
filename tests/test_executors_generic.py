"""The executors' generic ``run``: any top-level function over any items, in this process, in a process
pool or on a Dask cluster, each result once with its index, errors as themselves, early close clean."""

from __future__ import annotations

import multiprocessing
import time

import pytest

import purcell as pc
from purcell.sweep import DaskExecutor, LocalExecutor


class Refused(ValueError):
    """The error ``_cube`` raises for a negative item (a class of the tests' own, to see it come back)."""


def _cube(x: int) -> tuple[int, int]:
    if x < 0:
        raise Refused(f"no cube of {x}")
    return x, x**3


def _slow(x: int) -> int:
    time.sleep(0.2)
    return x


ITEMS = list(range(11))
EXPECTED = {i: (i, i**3) for i in ITEMS}


def _collect(pairs) -> dict:
    pairs = list(pairs)
    indices = [i for i, _ in pairs]
    assert sorted(indices) == list(range(len(ITEMS)))  # every index once
    return dict(pairs)


@pytest.mark.parametrize(("workers", "items"), [(1, list), (2, iter)])
def test_a_pool_and_this_process_give_every_result_once(workers, items):
    assert _collect(LocalExecutor(workers).run(_cube, items(ITEMS), label="cube")) == EXPECTED


def test_a_single_item_or_none_runs_in_this_process():
    assert list(LocalExecutor(2).run(_cube, [3])) == [(0, (3, 27))]
    assert list(LocalExecutor(2).run(_cube, [])) == []
    assert list(LocalExecutor(2).run(lambda x: -x, [5])) == [(0, -5)]  # (never pickled)
    with pytest.raises(pc.DataError, match="label must be a word"):
        LocalExecutor(1).run(_cube, ITEMS, label="two words")


@pytest.mark.parametrize("workers", [1, 2])
def test_an_exception_inside_fn_propagates_as_itself(workers):
    with pytest.raises(Refused, match="no cube of -1"):
        list(LocalExecutor(workers).run(_cube, [2, 3, -1, 4]))


def test_closing_the_generator_early_shuts_the_pool_down():
    before = set(multiprocessing.active_children())
    results = LocalExecutor(2).run(_slow, range(40), count=40)
    first = next(results)
    workers = set(multiprocessing.active_children()) - before
    assert first[0] in range(40) and len(workers) == 2
    start = time.monotonic()
    results.close()
    assert time.monotonic() - start < 5  # no waiting on the 40 calls
    end = time.monotonic() + 20
    while time.monotonic() < end and any(p.is_alive() for p in workers):
        time.sleep(0.1)
    assert not any(p.is_alive() for p in workers)


def test_a_dead_worker_is_a_purcell_error_that_says_so():
    import os
    import signal

    before = set(multiprocessing.active_children())
    results = LocalExecutor(2).run(_slow, range(20), label="multistart")
    next(results)
    for p in set(multiprocessing.active_children()) - before:
        os.kill(p.pid, signal.SIGKILL)
    with pytest.raises(pc.PurcellError, match="a worker process died while running multistart tasks"):
        list(results)


@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        host="127.0.0.1", n_workers=1, threads_per_worker=2, processes=True, dashboard_address=":0"
    ) as c:
        yield c


def test_a_dask_cluster_gives_the_same_results(cluster):
    executor = DaskExecutor(cluster.scheduler_address)
    assert _collect(executor.run(_cube, ITEMS, label="cube")) == EXPECTED
    with pytest.raises(Refused, match="no cube of -2"):
        list(DaskExecutor(cluster.scheduler_address).run(_cube, [1, -2, 3]))
    assert list(DaskExecutor(cluster.scheduler_address).run(_cube, [])) == []


def test_a_dask_run_closed_early_cancels_the_rest(cluster):
    import distributed

    results = DaskExecutor(cluster.scheduler_address).run(_slow, range(40), label="slow")
    assert next(results)[0] in range(40)
    results.close()
    with distributed.Client(cluster.scheduler_address, set_as_default=False) as client:

        def ours() -> list:
            held = list(client.who_has()) + [k for keys in client.processing().values() for k in keys]
            return [k for k in held if str(k).startswith("purcell-slow-")]

        end = time.monotonic() + 10
        while time.monotonic() < end and ours():  # the scheduler forgets the run's calls
            time.sleep(0.1)
        left = ours()
    assert not left


def test_a_lost_dask_scheduler_is_the_executors_lost_error():
    distributed = pytest.importorskip("distributed")
    c = distributed.LocalCluster(  # (threads: quick to start)
        host="127.0.0.1",
        protocol="tcp",
        n_workers=1,
        threads_per_worker=1,
        processes=False,
        dashboard_address=":0",
    )
    try:
        results = DaskExecutor(c.scheduler_address).run(_slow, range(40), label="multistart")
        next(results)
        c.close()
        start = time.monotonic()
        with pytest.raises(pc.DataError, match="was lost while running multistart tasks") as e:
            list(results)
        assert "\n" not in str(e.value) and time.monotonic() - start < 20
    finally:
        c.close()
