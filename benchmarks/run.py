"""The benchmark suite of the batched net-motion API (issue 7): purcell against a straightforward solve_ivp.

Run from the repository root, with purcell installed::

    python -m benchmarks                 # everything (a few minutes)
    python -m benchmarks --quick         # fewer repeats and smaller cases: a smoke test
    python -m benchmarks --only a,b      # some sections: a b c d e compile cli track optimize
    python -m benchmarks --markdown      # also print the summary as a markdown table (for the README)
    python benchmarks/run.py --json out.json

Sections (all in one process unless said otherwise; times are medians of repeats, and the repeats are
printed beside them):

- ``a``  ``amplitude_sweep`` over 2000 amplitudes of the square gait (preset 1, 1-90 deg) on ``paper``,
  numba (all threads and one thread) and numpy backends, against ``scipy.integrate.solve_ivp`` (DOP853,
  rtol 1e-10, atol 1e-12) of eq. (6) on an evenly spaced subset; errors against solve_ivp at rtol 1e-13.
- ``b``  single-gait latency, warm: ``purcell.net_motion`` (and one-gait ``net_motions``) against one
  solve_ivp gait.
- ``c``  connection evaluations per second on one thread (pieces x nodes per piece, over the time), and
  ``purcell.local_connection`` on a large array of shapes.
- ``d``  peak memory (max RSS) of a 10^6-amplitude sweep in a child process, minus a child that only
  imports purcell.
- ``e``  1000 random 5-harmonic Fourier gaits (``GaitBatch.fourier``), both backends, against solve_ivp
  over the whole loop on a few of them.
- ``compile``  first-call time of the numba kernel in a fresh process, with a cold and a warm cache.
- ``cli``  wall time of ``purcell simulate --swimmer paper --gait 1 --amplitude 55`` as a subprocess.
- ``track``  reading two markers of a synthetic Motive take (10^5 and 10^6 frames, 4 markers) with
  ``purcell.tracking.read_columns``, against a straightforward ``csv.reader`` loop over the rows; and
  the whole ``purcell.tracking.track`` of the 10^5-frame take.
- ``optimize``  one start of ``purcell.optimize.optimize_gait`` at K = 5 on ``equal3`` (displacement and
  efficiency, 3 seeds; 1 with ``--quick``) and the default call once, against SLSQP with finite
  differences of a solve_ivp net motion from the same start (capped at 120 s; 30 s with ``--quick``);
  see ``benchmarks/bench_optimize.py``.

The machine these run on may be shared and noisy: read the ratios, not the absolute figures. The
straightforward method uses purcell's own local connection, so the ratio measures the integrator.
Errors are ``max(|dx| / l0, |dy| / l0, |dtheta|)`` (positions in units of ``l0 = PAPER.l0``, heading in
radians), against a tight reference that is itself good to about 1e-13.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import textwrap
import time
import warnings
from pathlib import Path

import numpy as np
import scipy
from scipy.integrate import solve_ivp

import purcell

SECTIONS = ("a", "b", "c", "d", "e", "compile", "cli", "track", "optimize")
DEFAULT_JSON = Path(__file__).resolve().parent / "results.json"
SWIMMER = purcell.PAPER
L0 = SWIMMER.l0
SCALE = np.array([1 / L0, 1 / L0, 1.0])
#: The straightforward method, and the tight reference the errors are measured against.
IVP = {"rtol": 1e-10, "atol": 1e-12}
REFERENCE = {"rtol": 1e-13, "atol": 1e-15}


# ---- the straightforward method: solve_ivp of eq. (6) ---------------------------------------------


def _rhs(phi, dphi):
    """``qdot = D(theta) G(phi) phidot`` for a shape and shape rate given as functions of the parameter."""

    def rhs(s, q):
        xi = purcell.local_connection(SWIMMER, phi(s)) @ dphi(s)
        c, sn = np.cos(q[2]), np.sin(q[2])
        return [c * xi[0] - sn * xi[1], sn * xi[0] + c * xi[1], xi[2]]

    return rhs


def _compose(a, b):
    """Pose ``b`` applied in the body frame of pose ``a`` (Proposition 1)."""
    c, s = np.cos(a[2]), np.sin(a[2])
    return np.array([a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], a[2] + b[2]])


def ivp_polygon(vertices, rtol, atol):
    """Net motion of a closed polygon gait: solve_ivp along each edge, the edges' poses composed."""
    vertices = np.asarray(vertices, dtype=float)
    pose = np.zeros(3)
    for a, b in zip(vertices, np.roll(vertices, -1, axis=0)):
        d = b - a
        rhs = _rhs(lambda s, a=a, d=d: a + s * d, lambda s, d=d: d)
        sol = solve_ivp(rhs, (0.0, 1.0), [0.0, 0.0, 0.0], method="DOP853", rtol=rtol, atol=atol)
        pose = _compose(pose, sol.y[:, -1])
    return pose


def ivp_fourier(mean, cos, sin, rtol, atol):
    """Net motion of a closed Fourier gait ``(J,), (J, K), (J, K)``: one solve_ivp over t in [0, 2 pi]."""
    k = np.arange(1, cos.shape[1] + 1)

    def phi(t):
        return mean + cos @ np.cos(k * t) + sin @ np.sin(k * t)

    def dphi(t):
        return (sin * k) @ np.cos(k * t) - (cos * k) @ np.sin(k * t)

    sol = solve_ivp(_rhs(phi, dphi), (0.0, 2 * np.pi), [0.0, 0.0, 0.0], method="DOP853", rtol=rtol, atol=atol)
    return sol.y[:, -1]


def square(amplitude):
    """Vertices of preset 1 (Purcell's square) at ``amplitude`` rad, in the order of its edges."""
    return np.array([p.start for p in purcell.gait_preset(1, amplitude).pieces])


def error(a, b):
    """``max(|dx| / l0, |dy| / l0, |dtheta|)`` over all rows."""
    return float(np.max(np.abs(np.atleast_2d(a) - np.atleast_2d(b)) * SCALE))


# ---- timing ----------------------------------------------------------------------------------------


def timed(fn, repeat):
    """Median wall time of ``repeat`` calls of ``fn``, and the last result."""
    samples, out = [], None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        samples.append(time.perf_counter() - t)
    return statistics.median(samples), out


class Report:
    """Rows of the readable table (printed as they come), the JSON results, and the targets."""

    def __init__(self):
        self.results: dict[str, dict] = {}
        self.targets: list[dict] = []
        self.summary: list[tuple[str, str]] = []

    def section(self, key, title):
        self.results[key] = {"title": title}
        print(f"\n[{key}] {title}", flush=True)

    def row(self, label, value, note=""):
        print(f"  {label:58} {value:>22}  {note}".rstrip(), flush=True)

    def target(self, name, measured, goal, passed, note=""):
        verdict = "PASS" if passed else "FAIL"
        self.targets.append({"target": name, "measured": measured, "goal": goal, "pass": bool(passed)})
        print(f"  -> target {name}: {goal}: {verdict} ({measured}){' ' + note if note else ''}", flush=True)


def us(seconds):
    return f"{seconds * 1e6:,.1f} us"


def ms(seconds):
    return f"{seconds * 1e3:,.2f} ms"


def _numba_threads():
    import numba

    return numba, numba.get_num_threads()


def _purcell_calls(quiet_warnings: list):
    """``amplitude_sweep`` that collects (does not hide) the AccuracyWarnings it raises."""

    def sweep(*args, **kwargs):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", purcell.AccuracyWarning)
            out = purcell.amplitude_sweep(*args, **kwargs)
        quiet_warnings.extend(str(w.message) for w in caught)
        return out

    return sweep


# ---- the sections ----------------------------------------------------------------------------------


def _backend_rows(rep, per, ratio, errors, runs, one_thread_note: str, ivp_label: str) -> None:
    """The four rows each throughput section prints: numba on its threads and on one, numpy, solve_ivp."""
    threads, repeats_text, repeat = runs
    rep.row(
        f"numba, {threads} threads ({repeats_text})",
        us(per["numba"]) + "/gait",
        f"{ratio['numba']:,.0f}x  err {errors['numba']:.1e}",
    )
    rep.row(
        f"numba, 1 thread ({repeat} repeats)",
        us(per["numba_1thread"]) + "/gait",
        f"{ratio['numba_1thread']:,.0f}x  {one_thread_note}",
    )
    rep.row(
        f"numpy ({max(1, repeat // 3)} repeats)",
        us(per["numpy"]) + "/gait",
        f"{ratio['numpy']:,.0f}x  err {errors['numpy']:.1e}",
    )
    rep.row(ivp_label, ms(per["solve_ivp"]) + "/gait", f"1x  err {errors['solve_ivp']:.1e}")


def section_a(rep: Report, quick: bool) -> None:
    rep.section("a", "amplitude_sweep: 2000 square-gait amplitudes 1-90 deg on paper, vs solve_ivp")
    numba, threads = _numba_threads()
    n, subset_n = 2000, (8 if quick else 40)
    repeat, ivp_repeat = (3, 1) if quick else (9, 3)
    amps = np.radians(np.linspace(1.0, 90.0, n))
    subset = np.unique(np.round(np.linspace(0, n - 1, subset_n)).astype(int))
    caught: list[str] = []
    sweep = _purcell_calls(caught)
    sweep(SWIMMER, 1, amps)  # compile or load the kernel
    t_numba, m_numba = timed(lambda: sweep(SWIMMER, 1, amps, backend="numba"), repeat)
    numba.set_num_threads(1)
    try:
        t_one, m_one = timed(lambda: sweep(SWIMMER, 1, amps, backend="numba"), repeat)
    finally:
        numba.set_num_threads(threads)
    t_numpy, m_numpy = timed(lambda: sweep(SWIMMER, 1, amps, backend="numpy"), max(1, repeat // 3))

    def ivp_subset(tol):
        return np.array([ivp_polygon(square(amps[i]), **tol) for i in subset])

    t_ivp, m_ivp = timed(lambda: ivp_subset(IVP), ivp_repeat)
    reference = ivp_subset(REFERENCE)
    tight = sweep(SWIMMER, 1, amps[subset], tol=1e-14)
    per = {
        "numba": t_numba / n,
        "numba_1thread": t_one / n,
        "numpy": t_numpy / n,
        "solve_ivp": t_ivp / subset.size,
    }
    errors = {
        "numba": error(m_numba[subset], reference),
        "numba_1thread": error(m_one[subset], reference),
        "numpy": error(m_numpy[subset], reference),
        "solve_ivp": error(m_ivp, reference),
        "purcell_tol1e-14_vs_reference": error(tight, reference),
        "numba_vs_numpy_all": error(m_numba, m_numpy),
    }
    ratio = {k: per["solve_ivp"] / per[k] for k in ("numba", "numba_1thread", "numpy")}
    rep.results["a"].update(
        gaits=n,
        ivp_subset=int(subset.size),
        repeats={"purcell": repeat, "numpy": max(1, repeat // 3), "solve_ivp": ivp_repeat},
        numba_threads=threads,
        seconds_per_gait=per,
        ratio_vs_solve_ivp=ratio,
        max_error_l0=errors,
        accuracy_warnings=caught,
    )
    _backend_rows(
        rep,
        per,
        ratio,
        errors,
        (threads, f"{repeat} repeats of 2000", repeat),
        f"err {errors['numba_1thread']:.1e}  (per core)",
        f"solve_ivp DOP853 rtol 1e-10 ({subset.size} of 2000, {ivp_repeat} repeats)",
    )
    rep.row(
        "reference check: purcell tol 1e-14 vs solve_ivp rtol 1e-13",
        f"{errors['purcell_tol1e-14_vs_reference']:.1e}",
        "(the error floor of this comparison)",
    )
    rep.row("numba vs numpy, all 2000", f"{errors['numba_vs_numpy_all']:.1e}")
    if caught:
        rep.row("AccuracyWarnings raised", str(len(caught)), caught[0][:60])
    worst = max(errors["numba"], errors["numpy"])
    rep.target(
        "(a) sweep ratio",
        f"{ratio['numba']:,.0f}x at error {worst:.1e} l0",
        ">= 3000x at error <= 1e-10 l0",
        ratio["numba"] >= 3000 and worst <= 1e-10,
        ""
        if ratio["numba"] >= 3000
        else f"(minimum 1000x: {'met' if ratio['numba'] >= 1000 and worst <= 1e-10 else 'NOT met'})",
    )
    rep.summary += [
        (
            f"(a) 2000-amplitude sweep, numba {threads} threads, per gait",
            f"{us(per['numba'])} ({ratio['numba']:,.0f}x solve_ivp)",
        ),
        (
            "(a) same, numba 1 thread (per core)",
            f"{us(per['numba_1thread'])} ({ratio['numba_1thread']:,.0f}x)",
        ),
        ("(a) same, numpy backend", f"{us(per['numpy'])} ({ratio['numpy']:,.0f}x)"),
        (f"(a) solve_ivp DOP853 rtol 1e-10, per gait ({subset.size} of 2000)", ms(per["solve_ivp"])),
        ("(a) max error, purcell / solve_ivp (l0)", f"{worst:.1e} / {errors['solve_ivp']:.1e}"),
    ]


def section_b(rep: Report, quick: bool) -> None:
    rep.section("b", "single-gait latency, warm: square gait at 55 deg on paper")
    repeat, ivp_repeat = (50, 2) if quick else (500, 7)
    gait = purcell.gait_preset(1, np.radians(55))
    purcell.net_motion(SWIMMER, gait)
    purcell.net_motions(SWIMMER, [gait])
    purcell.net_motions(SWIMMER, [gait], backend="numpy")
    t_single, m_single = timed(lambda: purcell.net_motion(SWIMMER, gait), repeat)
    t_batch1, m_batch1 = timed(lambda: purcell.net_motions(SWIMMER, [gait]), repeat)
    t_batch1np, _ = timed(lambda: purcell.net_motions(SWIMMER, [gait], backend="numpy"), repeat)
    t_ivp, m_ivp = timed(lambda: ivp_polygon(square(np.radians(55)), **IVP), ivp_repeat)
    reference = ivp_polygon(square(np.radians(55)), **REFERENCE)
    errs = {
        "net_motion": error(m_single.as_array(), reference),
        "net_motions_1": error(m_batch1.motion, reference),
        "solve_ivp": error(m_ivp, reference),
    }
    ratio = t_ivp / t_single
    rep.results["b"].update(
        repeats={"purcell": repeat, "solve_ivp": ivp_repeat},
        seconds={
            "net_motion": t_single,
            "net_motions_1_numba": t_batch1,
            "net_motions_1_numpy": t_batch1np,
            "solve_ivp": t_ivp,
        },
        ratio_vs_solve_ivp={"net_motion": ratio, "net_motions_1_numba": t_ivp / t_batch1},
        max_error_l0=errs,
    )
    rep.row(
        f"purcell.net_motion ({repeat} calls, median)",
        us(t_single),
        f"{ratio:,.0f}x  err {errs['net_motion']:.1e}",
    )
    rep.row(
        f"purcell.net_motions, one gait, numba ({repeat} calls)",
        us(t_batch1),
        f"{t_ivp / t_batch1:,.0f}x  err {errs['net_motions_1']:.1e}",
    )
    rep.row(
        f"purcell.net_motions, one gait, numpy ({repeat} calls)",
        us(t_batch1np),
        f"{t_ivp / t_batch1np:,.0f}x",
    )
    rep.row(
        f"solve_ivp DOP853 rtol 1e-10 ({ivp_repeat} calls)", ms(t_ivp), f"1x  err {errs['solve_ivp']:.1e}"
    )
    rep.target("(b) net_motion latency", us(t_single), "<= 100 us a gait, warm", t_single <= 100e-6)
    rep.summary += [
        ("(b) `net_motion`, one gait, warm", f"{us(t_single)} ({ratio:,.0f}x solve_ivp)"),
        ("(b) `net_motions` with one gait (numba)", us(t_batch1)),
        ("(b) solve_ivp, one gait", ms(t_ivp)),
    ]


def section_c(rep: Report, quick: bool) -> None:
    rep.section("c", "connection evaluations per second, one thread (nodes x pieces over the time)")
    numba, threads = _numba_threads()
    repeat = 3 if quick else 7
    batch = purcell.GaitBatch.scaled(purcell.gait_preset(1, 1.0), np.radians(np.linspace(1.0, 90.0, 2000)))
    out = {}
    for backend in ("numba", "numpy"):
        purcell.net_motions(SWIMMER, batch, backend=backend)
        if backend == "numba":
            numba.set_num_threads(1)
        try:
            t, r = timed(
                lambda backend=backend: purcell.net_motions(SWIMMER, batch, backend=backend),
                repeat if backend == "numba" else max(1, repeat // 3),
            )
        finally:
            numba.set_num_threads(threads)
        evaluations = int(np.sum(batch.pieces * r.nodes))
        out[backend] = {"seconds": t, "evaluations": evaluations, "per_second": evaluations / t}
        rep.row(
            f"net_motions {backend}, 2000 square gaits ({evaluations:,} evaluations)",
            f"{evaluations / t / 1e6:,.2f} M/s",
            f"median of {repeat if backend == 'numba' else max(1, repeat // 3)}",
        )
    shapes = 100_000 if quick else 1_000_000
    phi = np.random.default_rng(7).uniform(-1.0, 1.0, (shapes, 2))
    purcell.local_connection(SWIMMER, phi[:10])
    t, _ = timed(lambda: purcell.local_connection(SWIMMER, phi), 1 if quick else 3)
    out["local_connection"] = {"seconds": t, "evaluations": shapes, "per_second": shapes / t}
    rep.row(
        f"purcell.local_connection on {shapes:,} shapes (numpy)",
        f"{shapes / t / 1e6:,.2f} M/s",
        f"median of {1 if quick else 3}",
    )
    rep.results["c"].update(out, repeats=repeat, threads_used=1)
    rep.summary += [
        (
            "(c) connection evaluations per second per core, numba",
            f"{out['numba']['per_second'] / 1e6:,.2f} M/s",
        ),
        ("(c) same, numpy backend", f"{out['numpy']['per_second'] / 1e6:,.2f} M/s"),
        (
            "(c) `local_connection` on an array of shapes",
            f"{out['local_connection']['per_second'] / 1e6:,.2f} M/s",
        ),
    ]


CHILD = """
import json, resource, sys, time
t = time.perf_counter()
import numpy as np
import purcell
imported = time.perf_counter() - t
out = {"import_s": imported}
exec(sys.argv[1])
out["ru_maxrss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
out["max_rss_mb"] = out["ru_maxrss_mb"]
try:  # the peak of this process's own memory: ru_maxrss also counts the parent's RSS at the fork
    for line in open("/proc/self/status"):
        if line.startswith("VmHWM:"):
            out["max_rss_mb"] = int(line.split()[1]) / 1024
except OSError:
    pass
print(json.dumps(out))
"""


def child(code: str, env: dict | None = None) -> dict:
    """Run ``code`` in a fresh interpreter (after ``import numpy as np, purcell``); its ``out`` dict.

    ``max_rss_mb`` is the child's peak resident memory, ``VmHWM`` of ``/proc/self/status`` where there is
    one: on Linux the child's ``getrusage(RUSAGE_SELF).ru_maxrss`` (kept as ``ru_maxrss_mb``) starts from
    the parent's resident size at the fork, which would hide the sweep behind this benchmark's own memory.
    """
    t = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-c", CHILD, code], capture_output=True, text=True, env={**os.environ, **(env or {})}
    )
    if done.returncode != 0:
        raise RuntimeError(f"child failed ({done.returncode}):\n{code}\n{done.stderr}")
    out = json.loads(done.stdout.strip().splitlines()[-1])
    out["wall_s"] = time.perf_counter() - t
    return out


def section_d(rep: Report, quick: bool) -> None:
    n = 100_000 if quick else 1_000_000
    rep.section("d", f"peak memory of a {n:,}-amplitude sweep (child processes, max RSS)")
    base = child("")
    loaded = child("purcell.amplitude_sweep('paper', 1, np.radians([55.0]))")
    sweep = child(
        textwrap.dedent(f"""
        t = time.perf_counter()
        m = purcell.amplitude_sweep('paper', 1, np.radians(np.linspace(1.0, 90.0, {n})))
        out['sweep_s'] = time.perf_counter() - t
        out['finite'] = bool(np.all(np.isfinite(m)))
    """)
    )
    extra = sweep["max_rss_mb"] - base["max_rss_mb"]
    rep.results["d"].update(
        amplitudes=n,
        baseline_import=base,
        baseline_one_gait=loaded,
        sweep=sweep,
        extra_mb=extra,
        extra_over_one_gait_mb=sweep["max_rss_mb"] - loaded["max_rss_mb"],
    )
    rep.row("child that only imports purcell", f"{base['max_rss_mb']:,.0f} MB", "(VmHWM of the child)")
    rep.row("child that imports purcell and runs one gait (kernel loaded)", f"{loaded['max_rss_mb']:,.0f} MB")
    rep.row(
        f"child that runs the {n:,}-amplitude sweep",
        f"{sweep['max_rss_mb']:,.0f} MB",
        f"sweep {sweep['sweep_s']:.1f} s, all finite: {sweep['finite']}; "
        f"getrusage ru_maxrss {sweep['ru_maxrss_mb']:,.0f} MB",
    )
    rep.row(
        "sweep minus import-only baseline",
        f"{extra:,.0f} MB",
        f"({sweep['max_rss_mb'] - loaded['max_rss_mb']:,.0f} MB over the one-gait child)",
    )
    if quick:
        rep.row("(quick: 10^5 amplitudes, the target is for 10^6 and is not judged)", "")
    else:
        rep.target(
            "(d) 10^6-point sweep memory", f"{extra:,.0f} MB over the baseline", "< 500 MB", extra < 500
        )
    rep.summary += [
        (
            f"(d) peak RSS of a {n:,}-amplitude sweep, minus import-only baseline",
            f"{extra:,.0f} MB ({sweep['max_rss_mb']:,.0f} - {base['max_rss_mb']:,.0f} MB), "
            f"{sweep['sweep_s']:.1f} s",
        ),
    ]


def fourier_gaits(n: int, harmonics: int = 5, seed: int = 20240607):
    """Random closed Fourier gaits whose joint angles stay within 1 rad (the L1 sum of coefficients)."""
    rng = np.random.default_rng(seed)
    k = np.arange(1, harmonics + 1)
    mean = rng.normal(0.0, 0.2, (n, 2))
    cos = rng.normal(0.0, 1.0, (n, 2, harmonics)) / k
    sin = rng.normal(0.0, 1.0, (n, 2, harmonics)) / k
    reach = np.abs(mean) + np.abs(cos).sum(-1) + np.abs(sin).sum(-1)  # (n, 2)
    factor = rng.uniform(0.5, 1.0, (n, 2)) / reach
    return mean * factor, cos * factor[..., None], sin * factor[..., None]


def section_e(rep: Report, quick: bool) -> None:
    n, few = 1000, (2 if quick else 6)
    rep.section("e", f"{n} random 5-harmonic Fourier gaits (|phi| <= 1 rad, fixed seed), GaitBatch.fourier")
    numba, threads = _numba_threads()
    repeat, ivp_repeat = (3, 1) if quick else (7, 3)
    mean, cos, sin = fourier_gaits(n)
    batch = purcell.GaitBatch.fourier(mean, cos, sin)
    caught: list[str] = []

    def run(backend, **kw):
        with warnings.catch_warnings(record=True) as w:
            warnings.simplefilter("always", purcell.AccuracyWarning)
            r = purcell.net_motions(SWIMMER, batch, backend=backend, **kw)
        caught.extend(str(x.message) for x in w)
        return r

    run("numba")
    t_numba, r_numba = timed(lambda: run("numba"), repeat)
    numba.set_num_threads(1)
    try:
        t_one, _ = timed(lambda: run("numba"), repeat)
    finally:
        numba.set_num_threads(threads)
    t_numpy, r_numpy = timed(lambda: run("numpy"), max(1, repeat // 3))
    idx = np.unique(np.round(np.linspace(0, n - 1, few)).astype(int))

    def ivp_few(tol):
        return np.array([ivp_fourier(mean[i], cos[i], sin[i], **tol) for i in idx])

    t_ivp, m_ivp = timed(lambda: ivp_few(IVP), ivp_repeat)
    reference = ivp_few(REFERENCE)
    tight = purcell.net_motions(SWIMMER, batch.select(idx), tol=1e-14).motion
    per = {
        "numba": t_numba / n,
        "numba_1thread": t_one / n,
        "numpy": t_numpy / n,
        "solve_ivp": t_ivp / idx.size,
    }
    ratio = {k: per["solve_ivp"] / per[k] for k in ("numba", "numba_1thread", "numpy")}
    errs = {
        "numba": error(r_numba.motion[idx], reference),
        "numpy": error(r_numpy.motion[idx], reference),
        "solve_ivp": error(m_ivp, reference),
        "purcell_tol1e-14_vs_reference": error(tight, reference),
        "numba_vs_numpy_all": error(r_numba.motion, r_numpy.motion),
    }
    evaluations = int(np.sum(batch.pieces * r_numba.nodes))
    rep.results["e"].update(
        gaits=n,
        harmonics=5,
        pieces_per_gait=int(batch.pieces[0]),
        ivp_subset=int(idx.size),
        repeats={"purcell": repeat, "numpy": max(1, repeat // 3), "solve_ivp": ivp_repeat},
        numba_threads=threads,
        seconds_per_gait=per,
        ratio_vs_solve_ivp=ratio,
        max_error_l0=errs,
        nodes_per_piece=np.unique(r_numba.nodes).tolist(),
        evaluations=evaluations,
        max_abs_phi_bound=float(np.max(np.abs(mean) + np.abs(cos).sum(-1) + np.abs(sin).sum(-1))),
        accuracy_warnings=caught,
    )
    _backend_rows(
        rep,
        per,
        ratio,
        errs,
        (threads, f"{repeat} repeats", repeat),
        f"({evaluations / t_one / 1e6:,.2f} M evaluations/s)",
        f"solve_ivp DOP853 rtol 1e-10, whole loop ({idx.size} gaits, {ivp_repeat} repeats)",
    )
    rep.row(
        "reference check: purcell tol 1e-14 vs solve_ivp rtol 1e-13",
        f"{errs['purcell_tol1e-14_vs_reference']:.1e}",
    )
    rep.row(
        "numba vs numpy, all 1000",
        f"{errs['numba_vs_numpy_all']:.1e}",
        f"nodes per piece {np.unique(r_numba.nodes).tolist()}",
    )
    if caught:
        rep.row("AccuracyWarnings raised", str(len(caught)), caught[0][:60])
    rep.summary += [
        (
            f"(e) 1000 Fourier gaits, numba {threads} threads, per gait",
            f"{us(per['numba'])} ({ratio['numba']:,.0f}x)",
        ),
        ("(e) same, numba 1 thread / numpy", f"{us(per['numba_1thread'])} / {us(per['numpy'])}"),
        (
            "(e) max error, purcell / solve_ivp (l0)",
            f"{max(errs['numba'], errs['numpy']):.1e} / {errs['solve_ivp']:.1e}",
        ),
    ]


def section_compile(rep: Report, quick: bool) -> None:
    rep.section(
        "compile", "first call of the numba kernel in a fresh process (NUMBA_CACHE_DIR = a new folder)"
    )
    code = textwrap.dedent("""
        t = time.perf_counter()
        purcell.net_motions('paper', [purcell.gait_preset(1, 1.0)], backend='numba')
        out['first_call_s'] = time.perf_counter() - t
        t = time.perf_counter()
        purcell.net_motions('paper', [purcell.gait_preset(1, 1.0)], backend='numba')
        out['second_call_s'] = time.perf_counter() - t
    """)
    with tempfile.TemporaryDirectory(prefix="purcell-numba-cache-") as cache:
        cold = child(code, {"NUMBA_CACHE_DIR": cache})
        warm = child(code, {"NUMBA_CACHE_DIR": cache})
    rep.results["compile"].update(cold=cold, warm=warm)
    for name, r in (("cold cache (compiles)", cold), ("warm cache (loads)", warm)):
        rep.row(
            f"{name}: first call",
            f"{r['first_call_s']:.2f} s",
            f"import purcell {r['import_s']:.2f} s, second call {us(r['second_call_s'])}, "
            f"process {r['wall_s']:.1f} s",
        )
    rep.summary += [
        ("numba kernel first call, cold cache (compile)", f"{cold['first_call_s']:.1f} s"),
        ("numba kernel first call, warm cache (load)", f"{warm['first_call_s']:.2f} s"),
    ]


def section_cli(rep: Report, quick: bool) -> None:
    script = Path(sys.executable).parent / "purcell"
    cmd = [str(script)] if script.exists() else [sys.executable, "-m", "purcell"]
    args = ["simulate", "--swimmer", "paper", "--gait", "1", "--amplitude", "55"]
    repeat = 3 if quick else 7
    rep.section("cli", f"`purcell {' '.join(args)}` as a subprocess")
    subprocess.run(cmd + args, check=True, capture_output=True)
    t, _ = timed(lambda: subprocess.run(cmd + args, check=True, capture_output=True), repeat)
    shown = ["purcell"] if script.exists() else ["python", "-m", "purcell"]  # no paths of this machine
    rep.results["cli"].update(command=shown + args, seconds=t, repeats=repeat)
    rep.row(f"wall time ({repeat} runs, median)", ms(t), " ".join(shown))
    rep.summary += [("`purcell simulate --swimmer paper --gait 1 --amplitude 55` wall time", ms(t))]


def _csv_markers(path: Path, first: int, count: int) -> np.ndarray:
    """The straightforward reader: ``csv.reader`` over every row after the ``Frame,`` line, ``count``
    columns from ``first``, empty cells as NaN."""
    import csv

    rows = []
    with path.open(newline="") as f:
        reader = csv.reader(f)
        for row in reader:
            if row and row[0] == "Frame":
                break
        for row in reader:
            rows.append([float(v) if v else np.nan for v in row[first : first + count]])
    return np.array(rows)


def section_track(rep: Report, quick: bool) -> None:
    from purcell.tracking import read_columns, read_info, synthetic_take, track, write_motive

    rep.section("track", "reading a Motive take: purcell.tracking against a csv.reader loop")
    repeat = 2 if quick else 5
    sizes = (10**5,) if quick else (10**5, 10**6)
    gait = purcell.gait_preset(1, np.radians(55))
    with tempfile.TemporaryDirectory() as folder:
        for frames in sizes:
            periods = (frames - 1) // 1600
            take = synthetic_take(SWIMMER, gait, period=16.0, periods=periods, rate=100.0, noise=3e-4,
                                  dropout=0.01, ends=True)  # fmt: skip
            path = Path(folder) / f"take{frames}.csv"
            with path.open("wb") as f:
                write_motive(take, f)
            info = read_info(path)
            columns = info.columns_of("Marker", "J1", "Position") + info.columns_of(
                "Marker", "J2", "Position"
            )
            ours, got = timed(lambda info=info, columns=columns: read_columns(info, columns), repeat)
            plain, want = timed(lambda path=path: _csv_markers(path, 2, 6), 1 if frames > 10**5 else repeat)
            same = bool(np.array_equal(np.isnan(got.values), np.isnan(want)) and np.allclose(
                np.nan_to_num(got.values), np.nan_to_num(want), rtol=0, atol=1e-12))  # fmt: skip
            size = path.stat().st_size / 2**20
            rep.results["track"][str(frames)] = {
                "purcell_s": ours,
                "csv_reader_s": plain,
                "mb": size,
                "same": same,
            }
            rep.row(
                f"{len(take.frames):,} frames ({size:.0f} MB): read_columns",
                ms(ours),
                f"csv.reader {ms(plain)}",
            )
            rep.row("  ratio; same values", f"{plain / ours:.1f}x faster", str(same))
            rep.summary += [
                (
                    f"read 2 markers of a {len(take.frames):,}-frame Motive take",
                    f"{ms(ours)} ({plain / ours:.0f}x csv.reader)",
                )
            ]
            if frames == 10**5:
                whole, _ = timed(lambda path=path: track(path, period=16.0, markers=("J1", "J2")), repeat)
                rep.row("  purcell.tracking.track of it (read, pose, clean, periods)", ms(whole))
                rep.results["track"]["track_s"] = whole


def section_optimize(rep: Report, quick: bool) -> None:
    try:
        from benchmarks.bench_optimize import section_optimize as run
    except ImportError:  # python benchmarks/run.py: this folder is on the path, not its parent
        from bench_optimize import section_optimize as run
    run(rep, quick)


RUN = {
    "a": section_a,
    "b": section_b,
    "c": section_c,
    "d": section_d,
    "e": section_e,
    "compile": section_compile,
    "cli": section_cli,
    "track": section_track,
    "optimize": section_optimize,
}


# ---- machine and output -----------------------------------------------------------------------------


def machine() -> dict:
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    info = {
        "platform": platform.platform(),
        "cpu": cpu,
        "cores": os.cpu_count(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "purcell": getattr(purcell, "__version__", "?"),
        "date": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
        "load_average": list(os.getloadavg()) if hasattr(os, "getloadavg") else None,
    }
    try:
        import numba

        info["numba"] = numba.__version__
        info["numba_threads"] = numba.get_num_threads()
    except ImportError:
        info["numba"] = None
    return info


def markdown(info: dict, rep: Report, quick: bool) -> str:
    load = f"{info['load_average'][0]:.1f}" if info.get("load_average") else "?"
    lines = [
        f"Measured {info['date'][:10]} on {info['cpu']} ({info['cores']} cores, shared), Python "
        f"{info['python']}, numpy {info['numpy']}, scipy {info['scipy']}, numba {info['numba']}"
        f"{' (--quick)' if quick else ''}; load average {load} at the start; medians of repeats, "
        "`python -m benchmarks --markdown`:",
        "",
        "| measurement | result |",
        "|---|---|",
    ]
    lines += [f"| {label} | {value} |" for label, value in rep.summary]
    if rep.targets:
        lines += ["", "| target | measured | |", "|---|---|---|"]
        lines += [
            f"| {t['goal']} | {t['measured']} | {'PASS' if t['pass'] else 'FAIL'} |" for t in rep.targets
        ]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks", description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer repeats and smaller cases (a smoke test)")
    parser.add_argument(
        "--only", default=",".join(SECTIONS), help=f"comma-separated sections of {','.join(SECTIONS)}"
    )
    parser.add_argument(
        "--json", default=str(DEFAULT_JSON), help="where to write the results (default %(default)s)"
    )
    parser.add_argument("--markdown", action="store_true", help="also print the summary as a markdown table")
    args = parser.parse_args(argv)
    only = [s.strip() for s in args.only.split(",") if s.strip()]
    unknown = [s for s in only if s not in SECTIONS]
    if unknown:
        parser.error(f"unknown section(s) {', '.join(unknown)}: choose from {', '.join(SECTIONS)}")
    info = machine()
    print(
        f"purcell benchmarks{' (--quick)' if args.quick else ''}: {info['cpu']}, {info['cores']} cores, "
        f"{info['platform']}"
    )
    print(
        f"python {info['python']}, numpy {info['numpy']}, scipy {info['scipy']}, numba {info['numba']} "
        f"({info.get('numba_threads')} threads), {info['date']}"
    )
    if info["load_average"]:
        print("load average before the run: " + ", ".join(f"{x:.2f}" for x in info["load_average"]))
    print(
        f"errors: max(|dx|/l0, |dy|/l0, |dtheta|) against solve_ivp DOP853 rtol {REFERENCE['rtol']:g}, "
        f"atol {REFERENCE['atol']:g}; straightforward method rtol {IVP['rtol']:g}, atol {IVP['atol']:g}"
    )
    rep = Report()
    start = time.perf_counter()
    for key in SECTIONS:
        if key in only:
            RUN[key](rep, args.quick)
    if rep.targets:
        print("\ntargets:")
        for t in rep.targets:
            print(
                f"  {'PASS' if t['pass'] else 'FAIL'}  {t['target']}: {t['goal']} (measured {t['measured']})"
            )
    text = markdown(info, rep, args.quick)
    if args.markdown:
        print("\n" + text)
    record = {
        "machine": info,
        "quick": args.quick,
        "sections": only,
        "results": rep.results,
        "targets": rep.targets,
        "markdown": text,
        "seconds": time.perf_counter() - start,
    }
    Path(args.json).write_text(json.dumps(record, indent=2, default=float) + "\n")
    print(f"\n{time.perf_counter() - start:.0f} s in all; results written to {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
