"""The figure of an optimal gait: the loop over the constraint curvature (or, on a chain, its joint angles
against the phase), and the objective against the optimiser's iterations."""

from __future__ import annotations

import numpy as np

from ..analysis._geometric import CurvatureMap
from ._geometric import plot_curvature
from ._motion import _plain_ticks, plot_joint_angles

__all__ = ["plot_optimum"]

_LABELS = {
    "displacement": r"$d / L$ per period",
    "efficiency": r"efficiency $\eta = c_t L d^2 / \Lambda^2$ (best timing)",
    "rotation": r"$|\theta|$ per period (rad)",
    "target": r"energy per period $\Lambda^2$ (best timing, period 1)",
}


def plot_optimum(optimum, curvature: CurvatureMap | None = None, axes=None):
    r"""An optimal gait (:class:`purcell.optimize.GaitOptimum`) and how the optimiser reached it.

    Parameters
    ----------
    optimum : GaitOptimum
        From :func:`purcell.optimize.optimize_gait`.
    curvature : CurvatureMap, optional
        From :func:`purcell.analysis.curvature_map`: the loop is drawn over its three panels ``F_x``,
        ``F_y``, ``F_theta`` (angles in degrees). Without one, the joint angles (deg) against the phase
        (any number of joints).
    axes : sequence of Axes, optional
        Four (three maps and the history) with ``curvature``, two without; default a new figure.

    Returns
    -------
    ndarray of Axes
        The gait's panels, then the history: the objective after each SLSQP iteration of the best start
        (every other start drawn thin and grey behind it).
    """
    wanted = 4 if curvature is not None else 2
    if axes is None:
        import matplotlib.pyplot as plt

        if curvature is not None:
            fig = plt.figure(figsize=(15, 8.8), layout="constrained")
            grid = fig.add_gridspec(2, 3, height_ratios=[1.15, 1.0])
            axes = [fig.add_subplot(grid[0, k]) for k in range(3)] + [fig.add_subplot(grid[1, :])]
        else:
            fig, axes = plt.subplots(1, 2, figsize=(13, 4.8), layout="constrained")
        fig.suptitle(_title(optimum))
    axes = np.asarray(axes, dtype=object).ravel()
    if axes.size != wanted:
        raise ValueError(f"give {wanted} axes, got {axes.size}")
    bound = None if optimum.bound is None else float(np.max(optimum.bound))
    if curvature is not None:
        plot_curvature(curvature, optimum.path, axes=axes[:3])
        if bound is not None:
            b = np.degrees(bound)
            for ax in axes[:3]:
                ax.plot([-b, b, b, -b, -b], [-b, -b, b, b, -b], color="0.35", lw=0.9, ls=":")
    else:
        plot_joint_angles(optimum.path, axes[0])
        if bound is not None:
            for sign in (1, -1):
                axes[0].axhline(sign * np.degrees(bound), color="0.35", lw=0.9, ls=":")
            axes[0].plot([], [], color="0.35", lw=0.9, ls=":", label=f"bound ±{np.degrees(bound):.4g}°")
            # outside the panel: J sinusoids leave no free corner inside it
            axes[0].legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small", borderaxespad=0.0)
    _history(axes[-1], optimum)
    return axes


def _title(optimum) -> str:
    K = optimum.layout.harmonics
    head = f"optimal {optimum.objective}, K = {K} harmonics per joint"
    if optimum.symmetry is not None:
        head += f", gait type {optimum.symmetry}"
    if optimum.objective == "rotation":
        body = rf"$\theta$ = {optimum.theta:.6f} rad per period at $x = y = 0$"
    elif optimum.objective == "target":
        x, y, theta = optimum.target
        body = (
            rf"$(x, y, \theta)$ = ({x:.4g}, {y:.4g}, {theta:.4g} rad) per period with energy "
            rf"$\Lambda^2$ = {optimum.energy:.6g}"
        )
    else:
        body = (
            f"$d/L$ = {optimum.displacement:.6f}, "
            rf"$\eta$ = {optimum.efficiency:.6f} (uniform timing {optimum.uniform_efficiency:.6f})"
        )
    title = f"{head}: {body}"
    swimmer = getattr(optimum, "swimmer", None)
    if getattr(optimum, "designed", False) and swimmer is not None:
        ratios = ", ".join(f"{v / swimmer.l0:.4f}" for v in swimmer.chain_lengths)
        title += f"\ndesigned links, front to back over the frame link: {ratios}"
    if optimum.bound is not None:
        title += ("\n" if "\n" not in title else "; ") + (
            f"dotted: the joint-angle bound ±{np.degrees(float(np.max(optimum.bound))):.4g}°"
        )
    return title


def _history(ax, optimum) -> None:
    """The objective against the iteration: every start thin and grey, the chosen one in colour."""
    best = list(optimum.history)
    others = [s.history for s in optimum.starts if tuple(s.history) != tuple(best) and s.history]
    for k, history in enumerate(others):
        label = "other starts" if k == 0 else None
        ax.plot(np.arange(1, len(history) + 1), history, color="0.7", lw=0.9, label=label)
    if best:
        ax.plot(np.arange(1, len(best) + 1), best, "o-", color="C0", ms=3, lw=1.6, label="chosen start")
    ax.axhline(optimum.value, color="C3", lw=0.9, ls="--", label=f"reached {optimum.value:.6g}")
    ax.set(
        xlabel="SLSQP iteration",
        ylabel=_LABELS.get(optimum.objective, "objective"),
        title=f"objective history ({len(optimum.starts)} start{'s' if len(optimum.starts) != 1 else ''}, "
        f"{optimum.iterations} iterations of the chosen one)",
    )
    ax.legend(loc="best", fontsize="small")
    from matplotlib.ticker import MaxNLocator

    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    _plain_ticks(ax)
