"""Benchmark section ``optimize``: one start of the gait optimiser at K = 5 against a straightforward SLSQP.

Run from the repository root, with purcell installed::

    python -m benchmarks --only optimize            # 3 seeds per objective, straightforward capped at 120 s
    python -m benchmarks --only optimize --quick    # 1 seed, straightforward capped at 30 s

purcell: ``optimize_gait(EQUAL3, objective, harmonics=5, ladder=False, starts=1, seed=s)`` for the
objectives ``displacement`` (``d / L``) and ``efficiency`` (``eta``), and once the default call
``optimize_gait(EQUAL3, "displacement", harmonics=5)`` (the harmonic ladder, then every start at
K = 5, each timed). Before any of it, ``clash_free_bound(EQUAL3)`` (computed once per process, then
cached) and one tiny optimisation per objective (which compiles the numba kernel, or loads it from the
cache) are timed apart.

The straightforward method, same problem: the same 21 coefficients (``FourierParameters(2, 5)`` with
``b_11`` dropped, the phase fix), ``theta = 0`` per period as an equality, ``|phi_j(t_i)| <= bound``
(``clash_free_bound - CLASH_MARGIN``) at 64 times as linear constraints, the same box of
``+-2 pi`` on every coefficient, and the same start vector as purcell's seed-0 start;
``scipy.optimize.minimize(method="SLSQP")`` with its defaults (``jac=None``: 2-point finite
differences of the objective and of the equality, ``maxiter=100``, ``ftol=1e-6``), stopped at the
end of the first iteration after a wall limit (120 s; 30 s with ``--quick``). Its net motion is
``scipy.integrate.solve_ivp`` (DOP853, rtol 1e-8, atol 1e-10) of the reconstruction equation
``qdot = D(theta) G(phi) phidot`` with ``G = purcell.local_connection``, over ``t in [0, 2 pi]``; for
the efficiency the metric length ``Lambda = oint sqrt(phi'^T M phi') dt`` is a fourth component of the
same solve (``M = purcell.dissipation_metric``), ``eta = c_t L d^2 / Lambda^2``. Both optima are then
re-simulated by ``purcell.net_motion`` (adaptive).

The machine may be shared and noisy: read the ratios, not the absolute figures.
"""

from __future__ import annotations

import math
import statistics
import time

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import LinearConstraint, minimize

import purcell
from purcell.optimize import CLASH_MARGIN, FourierParameters, clash_free_bound, optimize_gait
from purcell.optimize._solve import _bound_excess, loop_winding

SWIMMER = purcell.EQUAL3
HARMONICS = 5
OBJECTIVES = ("displacement", "efficiency")
#: The straightforward method's integrator.
ODE = {"method": "DOP853", "rtol": 1e-8, "atol": 1e-10}
BOUND_SAMPLES = 64
COEFFICIENT_LIMIT = 2 * math.pi


try:  # the suite's own timer: python -m benchmarks, or python benchmarks/run.py (this folder on the path)
    from benchmarks.run import timed
except ImportError:
    from run import timed


def ms(seconds):
    return f"{seconds * 1e3:,.2f} ms"


class Straightforward:
    """SLSQP with finite differences on the net motion by solve_ivp, in the 21 free coefficients."""

    def __init__(self, swimmer, harmonics: int, objective: str, bound: float):
        self.swimmer, self.objective = swimmer, objective
        self.layout = FourierParameters(swimmer.n_joints, harmonics)
        self.keep = np.delete(np.arange(self.layout.size), self.layout.index_sin(0, 1))
        self.bound = bound
        self.L = swimmer.total_length
        self.ct = purcell.optimize.reference_drag(swimmer)
        self.cache: dict[bytes, np.ndarray] = {}
        self.solves = 0
        self.solve_time = 0.0

    def full(self, r: np.ndarray) -> np.ndarray:
        p = np.zeros(self.layout.size)
        p[self.keep] = r
        return p

    def state(self, r: np.ndarray) -> np.ndarray:
        """``(x, y, theta[, Lambda])`` after one period by solve_ivp (cached on ``r``)."""
        key = np.asarray(r, dtype=float).tobytes()
        if key in self.cache:
            return self.cache[key]
        mean, a, b = self.layout.split(self.full(r))
        k = np.arange(1, self.layout.harmonics + 1)
        metric = self.objective == "efficiency"
        swimmer = self.swimmer

        def rhs(t, q):
            c, s = np.cos(k * t), np.sin(k * t)
            phi = mean + a @ c + b @ s
            dphi = (b * k) @ c - (a * k) @ s
            xi = purcell.local_connection(swimmer, phi) @ dphi
            ct, st = np.cos(q[2]), np.sin(q[2])
            out = [ct * xi[0] - st * xi[1], st * xi[0] + ct * xi[1], xi[2]]
            if metric:
                out.append(math.sqrt(max(float(dphi @ purcell.dissipation_metric(swimmer, phi) @ dphi), 0.0)))
            return out

        clock = time.perf_counter()
        sol = solve_ivp(rhs, (0.0, 2 * math.pi), [0.0] * (4 if metric else 3), **ODE)
        self.solve_time += time.perf_counter() - clock
        self.solves += 1
        if len(self.cache) > 64:
            self.cache.clear()
        self.cache[key] = out = sol.y[:, -1]
        return out

    def value(self, r: np.ndarray) -> float:
        """``d / L`` or ``eta`` (to maximise)."""
        q = self.state(r)
        d2 = q[0] ** 2 + q[1] ** 2
        if self.objective == "efficiency":
            return float(self.ct * self.L * d2 / q[3] ** 2)
        return float(math.sqrt(d2) / self.L)

    def run(self, p0: np.ndarray, wall: float, maxiter: int = 100):
        t = 2 * math.pi * np.arange(BOUND_SAMPLES) / BOUND_SAMPLES
        A = self.layout.basis(t).reshape(-1, self.layout.size)[:, self.keep]
        history: list[float] = []
        clock = time.perf_counter()
        stopped = []

        def callback(intermediate_result):
            history.append(-float(intermediate_result.fun))
            if time.perf_counter() - clock > wall:
                stopped.append(len(history))
                raise StopIteration

        result = minimize(
            lambda r: -self.value(r),
            np.asarray(p0, dtype=float)[self.keep],
            method="SLSQP",
            bounds=[(-COEFFICIENT_LIMIT, COEFFICIENT_LIMIT)] * self.keep.size,
            constraints=[
                {"type": "eq", "fun": lambda r: self.state(r)[2:3]},
                LinearConstraint(A, -self.bound, self.bound),
            ],
            callback=callback,
            options={"maxiter": maxiter},
        )
        return result, time.perf_counter() - clock, history, bool(stopped)


def _check(layout: FourierParameters, p: np.ndarray, bound: float) -> dict:
    """Re-simulation of ``p`` by ``purcell.net_motion`` (adaptive), and its feasibility."""
    path = layout.to_path(p)
    m = purcell.net_motion(SWIMMER, path)
    eta = purcell.optimize.efficiency(SWIMMER, layout, p).value[0]
    return {
        "d_over_L": float(math.hypot(m.x, m.y) / SWIMMER.total_length),
        "theta": float(m.theta),
        "eta": float(eta),
        "bound_excess": _bound_excess(layout, p, np.full(layout.joints, bound), BOUND_SAMPLES)[1],
        "clash": purcell.find_clash(SWIMMER, path) is not None,
        "winding": loop_winding(layout, p),
    }


def _fmt(objective: str, value: float) -> str:
    return f"{'d/L' if objective == 'displacement' else 'eta'} {value:.6f}"


def section_optimize(rep, quick: bool) -> None:
    import numba

    rep.section(
        "optimize",
        f"optimize_gait on equal3 at K = {HARMONICS}, one start (ladder=False, starts=1), vs SLSQP on "
        "solve_ivp with finite differences",
    )
    seeds = (0,) if quick else (0, 1, 2)
    wall = 30.0 if quick else 120.0
    threads = numba.get_num_threads()
    out: dict = {"harmonics": HARMONICS, "swimmer": "equal3", "numba_threads": threads, "seeds": list(seeds)}

    # ---- warm-up: the clash-free bound (cached per process) and the kernel (compiled or loaded)
    clock = time.perf_counter()
    box = clash_free_bound(SWIMMER)
    out["clash_free_bound_s"] = time.perf_counter() - clock
    bound = box - CLASH_MARGIN
    warm = {}
    for objective in OBJECTIVES:
        clock = time.perf_counter()
        optimize_gait(SWIMMER, objective, harmonics=1, ladder=False, starts=1, maxiter=2)
        warm[objective] = time.perf_counter() - clock
    out["warmup_s"] = warm
    rep.row(
        "warm-up: clash_free_bound(equal3), once per process",
        f"{out['clash_free_bound_s']:.2f} s",
        f"bound {box:.6f} - {CLASH_MARGIN} rad = {np.degrees(bound):.1f} deg",
    )
    rep.row(
        "warm-up: one K = 1 call per objective (numba compile/load)",
        " / ".join(f"{warm[o]:.2f} s" for o in OBJECTIVES),
        "not counted below",
    )

    # ---- purcell: one start per seed
    layout = FourierParameters(SWIMMER.n_joints, HARMONICS)
    Z = layout.reduced_basis()
    runs: dict[str, list] = {}
    for objective in OBJECTIVES:
        rows = []
        for seed in seeds:
            opt = optimize_gait(SWIMMER, objective, harmonics=HARMONICS, ladder=False, starts=1, seed=seed)
            s = opt.starts[0]
            rows.append(
                {
                    "seed": seed,
                    "wall_s": opt.wall_time,
                    "start_wall_s": s.wall_time,
                    "iterations": s.iterations,
                    "evaluations": s.evaluations,
                    "value": s.value,
                    "d_over_L": opt.displacement,
                    "eta": opt.efficiency,
                    "success": bool(opt.success),
                    "physical": bool(s.physical),
                    "clash": bool(s.clash),
                    "winding": s.winding,
                    "message": opt.message,
                    "history": list(s.history),
                    "start": s.start,
                    "parameters": s.parameters,
                    "resimulated_d_over_L": float(math.hypot(*opt.resimulated[:2]) / SWIMMER.total_length),
                    "resimulated_theta": float(opt.resimulated[2]),
                }
            )
        runs[objective] = rows
        # one objective + gradient evaluation at the seed-0 start, directly (as the optimiser calls it)
        p0 = rows[0]["start"]
        metric = objective == "efficiency"
        per_eval, _ = timed(
            lambda p0=p0, metric=metric: purcell.optimize.measures(
                SWIMMER, layout, p0, metric=metric, directions=Z
            ),
            3 if quick else 9,
        )
        walls = [r["wall_s"] for r in rows]
        med = {
            key: statistics.median(r[key] for r in rows) for key in ("wall_s", "iterations", "evaluations")
        }
        out[objective] = {
            "runs": [{k: v for k, v in r.items() if k not in ("start", "parameters")} for r in rows],
            "median_wall_s": med["wall_s"],
            "median_iterations": med["iterations"],
            "median_evaluations": med["evaluations"],
            "ms_per_evaluation_in_run": 1e3
            * statistics.median(r["start_wall_s"] / r["evaluations"] for r in rows),
            "ms_per_evaluation_direct": 1e3 * per_eval,
        }
        rep.row(
            f"purcell {objective}, {len(seeds)} seed(s) ({', '.join(f'{w:.1f}' for w in walls)} s)",
            f"{med['wall_s']:.1f} s",
            f"median; iterations {med['iterations']:g}, evaluations {med['evaluations']:g}",
        )
        for r in rows:
            rep.row(
                f"  seed {r['seed']}: {r['iterations']} it, {r['evaluations']} ev, "
                f"{'converged' if r['success'] else 'NOT converged'}",
                _fmt(objective, r["value"]),
                f"d/L {r['d_over_L']:.6f}, eta {r['eta']:.6f}; physical {r['physical']} (clash "
                f"{r['clash']}, winding {r['winding']}); net_motion d/L {r['resimulated_d_over_L']:.6f}",
            )
        rep.row(
            "  per objective+gradient evaluation (in run / direct)",
            f"{out[objective]['ms_per_evaluation_in_run']:.1f} ms",
            f"direct measures() call {ms(per_eval)} (median of {3 if quick else 9}; "
            f"{Z.shape[1] + 1} complex gaits)",
        )

    # ---- the default call, once
    opt = optimize_gait(SWIMMER, "displacement", harmonics=HARMONICS)
    out["default_call"] = {
        "wall_s": opt.wall_time,
        "value": opt.value,
        "success": bool(opt.success),
        "starts": len(opt.starts),
        "start_wall_s": [s.wall_time for s in opt.starts],
        "start_values": [s.value for s in opt.starts],
        "resimulated_d_over_L": float(math.hypot(*opt.resimulated[:2]) / SWIMMER.total_length),
    }
    rep.row(
        'optimize_gait(EQUAL3, "displacement", harmonics=5), default (once)',
        f"{opt.wall_time:.1f} s",
        f"d/L {opt.value:.6f}, {'converged' if opt.success else 'NOT converged'}; ladder K=1..4 then "
        f"{len(opt.starts)} starts at K=5 ({', '.join(f'{s.wall_time:.1f}' for s in opt.starts)} s)",
    )

    # ---- the straightforward method from purcell's seed-0 start
    for objective in OBJECTIVES:
        mine = runs[objective][0]
        sf = Straightforward(SWIMMER, HARMONICS, objective, bound)
        result, seconds, history, capped = sf.run(mine["start"], wall)
        p_sf = sf.full(result.x)
        value = sf.value(result.x)
        check_sf = _check(layout, p_sf, bound)
        check_pc = _check(layout, mine["parameters"], bound)
        per_solve = sf.solve_time / max(sf.solves, 1)
        ratio = seconds / mine["wall_s"]
        # per SLSQP iteration, and when purcell's run first reached the straightforward's final value
        per_it_sf = seconds / max(int(result.nit), 1)
        per_it_pc = mine["start_wall_s"] / max(mine["iterations"], 1)
        passed = next((i + 1 for i, v in enumerate(mine["history"]) if v >= value), None)
        per_eval_sf = 1e3 * per_solve * (sf.keep.size + 1)
        stop = f"stopped at the {wall:.0f} s wall limit" if capped else str(result.message)
        out[f"straightforward_{objective}"] = {
            "wall_s": seconds,
            "wall_limit_s": wall,
            "maxiter": 100,
            "stopped_by_wall_limit": capped,
            "iterations": int(result.nit),
            "function_evaluations": int(result.nfev),
            "solve_ivp_calls": sf.solves,
            "ms_per_solve": 1e3 * per_solve,
            "ms_per_evaluation": per_eval_sf,
            "value": value,
            "theta_residual": float(sf.state(result.x)[2]),
            "message": str(result.message),
            "check": check_sf,
            "purcell_seed0_check": check_pc,
            "purcell_seed0_value": mine["value"],
            "ratio_wall": ratio,
            "seconds_per_iteration": per_it_sf,
            "purcell_seconds_per_iteration": per_it_pc,
            "ratio_per_iteration": per_it_sf / per_it_pc,
            "purcell_iteration_reaching_value": passed,
            "purcell_seconds_to_value_approx": None if passed is None else passed * per_it_pc,
            "value_difference": mine["value"] - value,
        }
        rep.row(
            f"straightforward {objective} (seed-0 start): {result.nit} it, {sf.solves} solves",
            f"{seconds:.1f} s",
            f"{'>= ' if capped else ''}{ratio:.1f}x purcell's {mine['wall_s']:.1f} s; {stop}",
        )
        rep.row(
            "  per SLSQP iteration: straightforward / purcell",
            f"{per_it_sf:.2f} s / {per_it_pc:.3f} s",
            f"{per_it_sf / per_it_pc:,.0f}x; purcell passed the straightforward's final value at iteration "
            + (f"{passed} (~{passed * per_it_pc:.1f} s)" if passed else "- (never)"),
        )
        rep.row(
            "  value reached: straightforward / purcell (difference)",
            f"{value:.6f} / {mine['value']:.6f}",
            f"({mine['value'] - value:+.2e}); solve_ivp theta {float(sf.state(result.x)[2]):+.1e}",
        )
        rep.row(
            f"  per solve_ivp / per objective+gradient (1 + {sf.keep.size} solves)",
            f"{ms(per_solve)} / {per_eval_sf:,.0f} ms",
            f"{per_eval_sf / out[objective]['ms_per_evaluation_in_run']:.0f}x purcell's per evaluation",
        )
        for who, c in (("straightforward", check_sf), ("purcell", check_pc)):
            rep.row(
                f"  net_motion re-simulation of {who}'s optimum",
                f"d/L {c['d_over_L']:.6f}",
                f"theta {c['theta']:+.1e}, eta {c['eta']:.6f}, bound excess {c['bound_excess']:.1e} rad, "
                f"clash {c['clash']}, winding {c['winding']}",
            )

    rep.results["optimize"].update(out)
    worst = max(out[o]["median_wall_s"] for o in OBJECTIVES)
    rep.target(
        "(optimize) single start at K = 5",
        f"{worst:.1f} s (median, slower objective, {threads} threads)",
        "one start at K = 5 in <= 30 s on two cores",
        worst <= 30.0,
    )
    d, e = out["displacement"], out["efficiency"]
    rep.summary += [
        (
            f"optimize_gait, one start at K = 5 on equal3 (ladder=False), displacement / efficiency "
            f"({threads} threads, median of {len(seeds)})",
            f"{d['median_wall_s']:.1f} s / {e['median_wall_s']:.1f} s",
        ),
        (
            "same, per objective+gradient evaluation",
            f"{d['ms_per_evaluation_in_run']:.1f} ms / {e['ms_per_evaluation_in_run']:.1f} ms",
        ),
        (
            '`optimize_gait(EQUAL3, "displacement", harmonics=5)` (ladder, then '
            f"{out['default_call']['starts']} starts at K = 5)",
            f"{out['default_call']['wall_s']:.1f} s, d/L {out['default_call']['value']:.6f}",
        ),
    ]
    for objective in OBJECTIVES:
        s = out[f"straightforward_{objective}"]
        rep.summary.append(
            (
                f"SLSQP + finite differences + solve_ivp, {objective} (seed-0 start)",
                f"{s['wall_s']:.0f} s{' (wall limit)' if s['stopped_by_wall_limit'] else ''}, "
                f"{'>= ' if s['stopped_by_wall_limit'] else ''}{s['ratio_wall']:.1f}x purcell's whole start, "
                f"{s['ratio_per_iteration']:,.0f}x per iteration; "
                f"{_fmt(objective, s['value'])} vs {s['purcell_seed0_value']:.6f}",
            )
        )
