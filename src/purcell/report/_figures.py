"""The figures of ``purcell reproduce``: Gutman & Or's figures redrawn from the package's results.

Each function takes results already computed (by :mod:`purcell`, :mod:`purcell.analysis` and
:mod:`purcell.report`), draws them with the pieces of :mod:`purcell.plot` and returns a new
:class:`matplotlib.figure.Figure` (constrained layout, never shown); :func:`save_figure` writes one as
PNG and PDF, byte for byte the same on every run. Angles in the shape plane and amplitudes are in
degrees, lengths in ``l0``, times in seconds, headings and their net rotation in radians (Table II's
unit). Each gait keeps its colour (:data:`purcell.plot.GAIT_COLORS`) in every figure.
"""

from __future__ import annotations

import math
import os
import re
import tempfile
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..plot import (
    GAIT_COLORS,
    plot_curvature,
    plot_gait_structure,
    plot_period_history,
    plot_period_snapshots,
    plot_scaling,
)
from ..plot._motion import number as _number
from ..plot._paper import phi0_degrees

__all__ = [
    "figure_loops",
    "figure_histories",
    "figure_scaling",
    "figure_fig15",
    "figure_table2",
    "figure_snapshots",
    "figure_curvature",
    "save_figure",
]

_COMPONENTS = ("x_over_l0", "y_over_l0", "theta")


def _figure(width: float, height: float):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(fig)  # headless, whatever pyplot's backend, and outside pyplot's list of figures
    return fig


def _gait_name(path) -> str:
    """``Purcell's square`` from a preset's name ``preset 1 (Purcell's square, 55 deg)``."""
    match = re.fullmatch(r"preset \d \((.*), [^,]* deg\)", path.name)
    return match.group(1) if match else path.name


def _outside_legend(fig, handles, *, ncols: int) -> None:
    """One legend for the whole figure, under its axes (constrained layout leaves room for it)."""
    fig.legend(handles=handles, loc="outside lower center", ncols=ncols, frameon=False, fontsize="small")


def figure_loops(loops: Sequence[tuple]):
    r"""The gaits in the shape plane with their sub-paths ``gamma1`` and reflection axes (the paper's
    Figs. 1b, 5 and 8b, 8d).

    Parameters
    ----------
    loops : sequence of (int, ShapePath, GaitStructure)
        The gait's number, the gait, and one of its structures
        (:func:`purcell.analysis.gait_structures`).

    Returns
    -------
    matplotlib.figure.Figure
        One panel a gait, three a row, titled ``gait N (name)``; a shared legend in the free slot (or
        under them).
    """
    from matplotlib.lines import Line2D

    n = len(loops)
    cols = min(n, 3)
    rows = -(-n // cols)
    fig = _figure(4.0 * cols + 0.4, 4.3 * rows)
    axes = fig.subplots(rows, cols, squeeze=False).ravel()
    for ax in axes[n:]:
        ax.set_visible(False)
    for ax, (gait, path, structure) in zip(axes, loops):
        plot_gait_structure(path, structure, ax, number=gait)
        ax.set_title(
            f"gait {gait} ({_gait_name(path)})\ntype {structure.type}, "
            rf"$\phi_0$ = {phi0_degrees(path)}$^\circ$",
            fontsize="medium",
        )
    grey = {"color": "0.35", "lw": 1.0}
    handles = [
        Line2D(
            [], [], color="0.5", lw=7, alpha=0.35, label=r"$\gamma_1$, the sub-path the gait is built from"
        ),
        Line2D([], [], color="0.2", marker="o", ls="none", label="start (arrows: direction)"),
        Line2D([], [], ls="--", **grey, label=r"F2 (swap $\phi_1 \leftrightarrow \phi_2$): mirror line"),
        Line2D([], [], ls="-.", **grey, label=r"F1F2: mirror line $\phi_1 = -\phi_2$"),
        Line2D(
            [],
            [],
            marker="o",
            ms=8,
            mfc="white",
            mec="0.25",
            ls="none",
            label=r"F1 ($\phi \to -\phi$): point reflection through the origin",
        ),
    ]
    if n < len(axes):  # the legend in the free slot (the last of the grid)
        fig.legend(
            handles=handles,
            loc="center",
            bbox_to_anchor=((cols - 0.5) / cols, 0.5 / rows),
            frameon=False,
            fontsize="small",
        )
    else:
        _outside_legend(fig, handles, ncols=3)
    return fig


def _run_title(gait: int, swimmer, path, trajectory) -> str:
    return (
        f"gait {gait} on swimmer '{swimmer.name}'\n"
        rf"$\phi_0$ = {phi0_degrees(path)}$^\circ$, T = {_number(trajectory.period)} s"
    )


def figure_histories(runs: Sequence[tuple], *, title: str):
    """The time histories of ``x``, ``y``, ``theta`` over one period, one column a gait (the paper's Figs.
    6 and 9), each with its net motion written at its end.

    Parameters
    ----------
    runs : sequence of (int, Swimmer, ShapePath, Trajectory)
        The gait's number, the swimmer, the gait and its trajectory over one period from ``q = 0``.
    title : str
        The figure's supertitle.

    Returns
    -------
    matplotlib.figure.Figure
        Three rows (``x / l0``, ``y / l0``, ``theta`` in rad) against ``t`` (s), each column sharing its
        time axis.
    """
    n = len(runs)
    fig = _figure(max(4.2 * n, 6.0), 7.2)
    grid = fig.subplots(3, n, squeeze=False, sharex="col")
    for j, (gait, swimmer, path, trajectory) in enumerate(runs):
        axes = grid[:, j]
        plot_period_history(trajectory, axes, l0=swimmer.l0, color=GAIT_COLORS[gait], symbols=j == 0)
        axes[0].set_title(_run_title(gait, swimmer, path, trajectory), fontsize="medium")
    fig.suptitle(title)
    return fig


def figure_scaling(rows: Sequence[tuple]):
    """The small-amplitude scaling of each gait, measured and predicted (the paper's Table I), one
    log-log panel a gait.

    Parameters
    ----------
    rows : sequence of (int, ScalingResult, Perturbation)
        The gait's number, its measured scaling (:func:`purcell.analysis.scaling`) and the predicted
        leading terms (:func:`purcell.analysis.perturbation` of the unit preset).

    Returns
    -------
    matplotlib.figure.Figure
        Two panels a row, each titled ``gait N on SWIMMER`` with its legend beside it.
    """
    n = len(rows)
    cols = 2 if n > 1 else 1
    lines = -(-n // cols)
    fig = _figure(8.2 * cols, 3.9 * lines + 0.4)
    axes = fig.subplots(lines, cols, squeeze=False).ravel()
    for ax, (gait, result, prediction) in zip(axes, rows):
        plot_scaling(result, ax, prediction=prediction)
        ax.set_title(f"gait {gait} on swimmer '{result.swimmer}'", color=GAIT_COLORS[gait], fontweight="bold")
        ax.set_ylabel(r"$|x_f|/l_0$, $|y_f|/l_0$, $|\theta_f|$ (rad)")
    for ax in axes[n:]:
        ax.set_visible(False)
    fig.suptitle(
        r"net motion per period of the gait $\varepsilon\,\Phi$ against its amplitude: measured (markers) "
        "and its fitted power law (solid), predicted by the expansion (pale band), Table I's slope (dashed)"
    )
    return fig


def figure_fig15(fig15):
    """The square gait's forward motion per period against its amplitude (the paper's Fig. 15).

    Parameters
    ----------
    fig15 : purcell.report.Fig15

    Returns
    -------
    matplotlib.figure.Figure
        (a) the paper's range, 20-50 deg; (b) 1-180 deg, the part beyond the first link collision
        dashed and pale, the largest reachable motion and the reversal of direction marked.
    """
    from matplotlib.lines import Line2D

    color = GAIT_COLORS[1]
    deg, x = np.degrees(fig15.phi0), fig15.x_over_l0
    fig = _figure(13.0, 4.8)
    a, b = fig.subplots(1, 2, width_ratios=(1, 1.5))
    inside = fig15.paper_range
    a.plot(deg[inside], x[inside], "-", color=color, lw=2)
    steps = np.arange(20.0, 50.0 + 1e-9, 5.0)  # the paper's amplitudes
    a.plot(steps, np.interp(steps, deg, x), "o", color=color, ms=6)
    a.set(
        title="(a) the paper's range of amplitudes",
        xlabel=r"$\phi_0$ (deg)",
        ylabel=r"$x_f / l_0$ per period",
        xticks=steps,
    )
    reach = fig15.reachable
    b.axhline(0, color="0.7", lw=0.8, zorder=0)
    b.axvspan(20, 50, color="0.93", zorder=0, label="the paper's range (a)")
    b.plot(deg[reach], x[reach], "-", color=color, lw=2, label="reachable")
    if not reach.all():
        last = max(int(np.flatnonzero(reach)[-1]), 0)
        beyond = slice(last, None)  # from the last reachable point, so that the curve is unbroken
        b.plot(
            deg[beyond],
            x[beyond],
            "--",
            color=color,
            lw=1.5,
            alpha=0.55,
            label="beyond the first link collision\n(the links would pass through one another)",
        )
    peak = math.degrees(fig15.peak)
    top = float(np.interp(peak, deg, x))
    b.plot(peak, top, "v", color="k", ms=7)
    b.annotate(
        f"max at {_number(peak, 3)}$^\\circ$\n$x_f/l_0$ = {top:.4g}",
        (peak, top),
        xytext=(0, -24),
        textcoords="offset points",
        ha="center",
        va="top",
        fontsize="small",
    )
    if fig15.clash is not None:
        clash = math.degrees(fig15.clash)
        b.axvline(clash, color="0.3", lw=1.0, ls=":")
        b.text(
            clash,
            0.97,
            f"  links collide at {clash:.1f}$^\\circ$",
            transform=b.get_xaxis_transform(),
            ha="left",
            va="top",
            fontsize="small",
        )
    if fig15.reversal is not None:
        rev = math.degrees(fig15.reversal)
        b.plot(rev, 0.0, "o", mfc="white", mec="k", ms=7)
        b.annotate(
            f"direction reverses\nat {rev:.1f}$^\\circ$",
            (rev, 0.0),
            xytext=(8, 14),
            textcoords="offset points",
            ha="left",
            va="bottom",
            fontsize="small",
        )
    b.set(
        title="(b) all amplitudes", xlabel=r"$\phi_0$ (deg)", ylabel=r"$x_f / l_0$ per period", xlim=(0, 180)
    )
    b.set_xticks(np.arange(0, 181, 30))
    handles, _ = b.get_legend_handles_labels()
    handles.insert(
        0, Line2D([], [], color=color, marker="o", ls="none", label="(a): at the paper's amplitudes")
    )
    _outside_legend(fig, handles, ncols=4)
    fig.suptitle(
        r"gait 1 (Purcell's square) on swimmer 'paper': net forward motion per period against $\phi_0$"
    )
    return fig


def figure_table2(table: dict):
    """Table II as a figure: our simulation, the paper's simulation and its experiment, per gait.

    Parameters
    ----------
    table : dict
        From :func:`purcell.report.table2`.

    Returns
    -------
    matplotlib.figure.Figure
        Three panels (``x_f / l0``, ``y_f / l0``, ``theta_f`` rad), grouped bars per gait: the
        simulations as magnitudes (the paper prints gait 3's as magnitudes, docs/model.md §8), the
        experiment as its signed mean with its standard deviation.
    """
    from matplotlib.patches import Patch

    keys = sorted(table, key=int)
    fig = _figure(13.5, 4.8)
    axes = fig.subplots(1, 3)
    width, where = 0.26, np.arange(len(keys))
    labels = (r"$|x_f| / l_0$", r"$|y_f| / l_0$", r"$|\theta_f|$ (rad)")
    for ax, c, label in zip(axes, _COMPONENTS, labels):
        for i, key in enumerate(keys):
            row, color = table[key], GAIT_COLORS[int(table[key]["gait"])]
            mean, std = row["experiment"][c]
            ours, paper = abs(row["ours"][c]), abs(row["paper"][c])
            ax.bar(i - width, ours, width, color=color, edgecolor=color)
            ax.bar(i, paper, width, color="white", edgecolor=color, hatch="////")
            ax.bar(i + width, mean, width, color=color, alpha=0.3, edgecolor=color)
            ax.errorbar(i + width, mean, yerr=std, color="k", capsize=3, lw=1)
            for dx, top, value in ((-width, ours, ours), (0.0, paper, paper), (width, mean + std, mean)):
                _bar_value(ax, i + dx, top, value)
        ax.axhline(0, color="0.5", lw=0.8)
        low, high = ax.get_ylim()
        ax.set_ylim(low, high + 0.3 * (high - low))  # room for the values written above the bars
        ax.set_xticks(where, [_table2_tick(table[k]) for k in keys], fontsize="small")
        ax.set(ylabel=label, title=label.split(" (")[0].replace("|", "") + " per period")
    grey = "0.35"
    handles = [
        Patch(color=grey, label="ours (simulation; magnitude)"),
        Patch(
            facecolor="white",
            edgecolor=grey,
            hatch="////",
            label="the paper's simulation (as printed: magnitudes)",
        ),
        Patch(facecolor=grey, alpha=0.3, edgecolor=grey, label="the paper's experiment (mean, bar: std)"),
    ]
    _outside_legend(fig, handles, ncols=3)
    fig.suptitle(
        "Table II: net motion per period. Gait 3's simulated y is negative in the model, plotted as a "
        "magnitude;\ngait 4 is our preset on asymmetric, not the paper's loop (docs/model.md §8)",
        fontsize="medium",
    )
    return fig


def _bar_value(ax, x: float, top: float, value: float) -> None:
    """``value`` (4 significant figures, ``0`` for an exact zero) written upwards above a bar at ``top``."""
    text = "0" if abs(value) < 1e-12 else f"{value:.4g}".replace("e-0", "e-")
    ax.annotate(
        text,
        (x, max(top, 0.0)),
        xytext=(0, 2),
        textcoords="offset points",
        rotation=90,
        ha="center",
        va="bottom",
        fontsize=7,
    )


def _table2_tick(row: dict) -> str:
    return f"gait {row['gait']}\n{row['swimmer']}, {_number(row['phi0_deg'])}$^\\circ$"


#: The instants of the snapshots: the start, the middles of the quarters (where the rectilinear gaits are
#: bent: at the quarters themselves gaits 2 and 3 pass through the straight shape), and the end.
_INSTANTS = (0.0, 0.125, 0.375, 0.625, 0.875, 1.0)
_INSTANT_LABELS = ("0", "T/8", "3T/8", "5T/8", "7T/8", "T")


def figure_snapshots(runs: Sequence[tuple]):
    """The swimmer at six instants of one period and the path of its middle link, one panel a gait
    (the paper's Figs. 6 and 9, top rows).

    Parameters
    ----------
    runs : sequence of (int, Swimmer, ShapePath, Trajectory)
        As for :func:`figure_histories`.

    Returns
    -------
    matplotlib.figure.Figure
        Panels with equal scales (lengths in ``l0``), pale (the start) to full colour (the end).
    """
    from matplotlib.lines import Line2D

    n = len(runs)
    cols = min(n, 3)
    lines = -(-n // cols)
    fig = _figure(5.6 * cols, 3.4 * lines + 0.5)
    axes = fig.subplots(lines, cols, squeeze=False).ravel()
    for ax in axes[n:]:
        ax.set_visible(False)
    for ax, (gait, swimmer, path, trajectory) in zip(axes, runs):
        plot_period_snapshots(swimmer, trajectory, ax, color=GAIT_COLORS[gait], fractions=_INSTANTS)
        ax.set_title(_run_title(gait, swimmer, path, trajectory), fontsize="medium")
    shades = [
        Line2D([], [], color="0.2", lw=2.5, alpha=0.2 + 0.8 * i / (len(_INSTANTS) - 1), label=f"t = {f}")
        for i, f in enumerate(_INSTANT_LABELS)
    ]
    path = Line2D([], [], color="k", ls="--", lw=1, label="path of the centre of link 0")
    _outside_legend(fig, shades + [path], ncols=7)
    return fig


def figure_curvature(curvature, gaits: Sequence[tuple]):
    """The constraint-curvature maps ``F_x``, ``F_y``, ``F_theta`` of a swimmer with gaits drawn over them.

    Parameters
    ----------
    curvature : CurvatureMap
        From :func:`purcell.analysis.curvature_map`.
    gaits : sequence of (int, ShapePath)
        The gait's number (its colour) and the gait.

    Returns
    -------
    matplotlib.figure.Figure
        Three heat maps with their colour bars, one legend naming the gaits under them.
    """
    fig = _figure(15.0, 5.3)
    axes = fig.subplots(1, 3)
    drawn = [(f"gait {n} ({_gait_name(p)}, {phi0_degrees(p)}$^\\circ$)", p, GAIT_COLORS[n]) for n, p in gaits]
    plot_curvature(curvature, axes=axes, gaits=drawn)
    handles, _ = axes[0].get_legend_handles_labels()
    fig.legend(handles=handles, loc="outside lower center", ncols=min(len(handles), 3), frameon=False)
    fig.suptitle(
        f"constraint curvature of swimmer '{curvature.swimmer}': a small counter-clockwise loop of area $A$ "
        "(rad$^2$) "
        "moves the swimmer by about $A\\,F$ (body frame)"
    )
    return fig


def save_figure(fig, folder, stem: str, *, dpi: int = 150) -> list[Path]:
    """Write ``stem.png`` and ``stem.pdf`` into ``folder``, the same bytes on every run, and close ``fig``.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    folder : str or Path
        An existing folder.
    stem : str
        The file name without its suffix.
    dpi : int, default 150
        Of the PNG; at least 150.

    Returns
    -------
    list of Path
        The PNG and the PDF written.

    Notes
    -----
    Deterministic: no software name or creation date is written in either file (the PDF's fonts are
    subset deterministically). Atomic: each file is written to a temporary file in ``folder`` and then
    moved over its name, so that a reader never sees half a figure.
    """
    if dpi < 150:
        raise ValueError(f"dpi must be at least 150, got {dpi!r}")
    folder = Path(folder)
    metadata = {
        "png": {"Software": None},
        "pdf": {"Creator": None, "Producer": None, "CreationDate": None},
    }
    written = []
    try:
        for kind in ("png", "pdf"):
            target = folder / f"{stem}.{kind}"
            handle, temporary = tempfile.mkstemp(dir=folder, prefix=f".{stem}.", suffix=f".{kind}.tmp")
            try:
                with os.fdopen(handle, "wb") as out:
                    fig.savefig(out, format=kind, dpi=dpi, metadata=metadata[kind])
                os.chmod(temporary, 0o666 & ~_umask())  # mkstemp's 0600 is for the temporary only
                os.replace(temporary, target)
            except BaseException:
                Path(temporary).unlink(missing_ok=True)
                raise
            written.append(target)
    finally:
        _close(fig)
    return written


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _close(fig) -> None:
    import matplotlib.pyplot as plt

    plt.close(fig)
