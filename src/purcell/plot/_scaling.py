"""The log-log figure of a measured scaling law (:func:`purcell.analysis.scaling`)."""

from __future__ import annotations

import numpy as np

from ..analysis._scaling import ScalingResult

__all__ = ["plot_scaling"]

_LABELS = {"x": r"$|x_f| / l_0$", "y": r"$|y_f| / l_0$", "theta": r"$|\theta_f|$ (rad)"}
_COLORS = {"x": "C0", "y": "C1", "theta": "C2"}


def plot_scaling(
    result: ScalingResult,
    ax=None,
    *,
    amplitude_label: str | None = None,
    angle: bool | None = None,
    prediction=None,
):
    """Draw ``|x_f| / l0``, ``|y_f| / l0`` and ``|theta_f|`` against ``eps`` on log-log axes.

    Parameters
    ----------
    result : ScalingResult
        From :func:`purcell.analysis.scaling`.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure if omitted.
    amplitude_label : str, optional
        What ``eps`` is, for the x-axis label (default: a preset's ``phi0``, or the scale factor of a
        path's angles).
    angle : bool, optional
        ``eps`` is an angle, drawn in degrees (default: for a preset); otherwise a plain factor. The
        fits and their coefficients stay those of ``eps`` in rad.
    prediction : Perturbation or mapping, optional
        Predicted leading terms to draw beside the measurements: a
        :class:`~purcell.analysis.Perturbation` (its ``leading``), or a mapping from component name
        (``"x"``, ``"y"``, ``"theta"``) to ``(order, coefficient)`` or ``None``, the coefficient in the
        swimmer's length unit (``x``, ``y``) or radians (``theta``) for ``eps`` in rad. Each is drawn
        as ``|c| eps^p`` (``x``, ``y`` divided by ``l0``), dash-dotted in its component's colour.

    Returns
    -------
    matplotlib.axes.Axes

    Notes
    -----
    Filled markers are the values fitted, hollow ones those left out because they lie within
    ``result.margin`` times their rounding floor (dotted line). Solid lines are the fitted power laws
    ``c eps^p``, wide pale dash-dotted ones the predicted leading terms of ``prediction`` (if given);
    dashed lines have the slopes of Gutman & Or's Table I (docs/model.md §7), drawn through the middle of
    the fitted values, when the gait is a preset on a swimmer with the symmetries it needs.
    Exact zeros cannot be shown on log axes and are omitted. The legend sits to the right of the axes,
    where it covers no data.

    Examples
    --------
    >>> from purcell import PAPER
    >>> from purcell.analysis._scaling import scaling
    >>> ax = plot_scaling(scaling(PAPER, 3))
    >>> ax.get_xscale(), ax.get_yscale()
    ('log', 'log')
    """
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(9.6, 4.8), layout="constrained")
    angle = result.preset is not None if angle is None else angle
    shown = np.degrees(result.amplitudes) if angle else result.amplitudes
    for c in result.components:
        _draw_component(ax, result, c, shown)
    predicted = _predicted_terms(prediction)
    for name, (order, coefficient) in predicted.items():
        scale = 1.0 if name == "theta" else 1.0 / result.l0
        line = abs(coefficient) * scale * result.amplitudes**order
        # wide and pale under the fit, which it usually covers: both stay visible
        ax.plot(shown, line, "-.", color=_COLORS[name], lw=3.2, alpha=0.45, zorder=1.8)
    ax.set_xscale("log")
    ax.set_yscale("log")
    _plain_eps_ticks(ax)
    if amplitude_label is None:
        amplitude_label = r"$\phi_0$" if result.preset is not None else "scale factor of the gait's angles"
    amplitude_label += " (deg)" if angle else ""
    ylabel = r"net motion per period: $|x_f|$, $|y_f|$ in $l_0$, $|\theta_f|$ in rad"
    ax.set(xlabel=rf"$\varepsilon$: {amplitude_label}", ylabel=ylabel, title=_title(result))
    # beside the axes, not on them: the values fill the plot from corner to corner
    handles = _legend_handles(result) + _prediction_handles(result, predicted)
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize="small")
    return ax


def _draw_component(ax, result: ScalingResult, c, x: np.ndarray) -> None:
    """One component against ``x`` (the amplitudes as drawn); values within their floor are zeros to
    rounding and are not drawn."""
    eps, color = result.amplitudes, _COLORS[c.name]
    scale = 1.0 if c.name == "theta" else 1.0 / result.l0
    size = np.abs(c.values) * scale
    left_out = ~c.used & (size > c.floor * scale)
    ax.plot(x[c.used], size[c.used], "o", color=color)
    ax.plot(x[left_out], size[left_out], "o", mfc="none", color=color)
    ax.plot(x, c.floor * scale, ":", color=color, lw=0.9)
    if c.fit is None:
        return
    ax.plot(x, c.fit.coefficient * scale * eps**c.fit.exponent, "-", color=color, lw=1.2)
    expected = None if result.expected is None else result.expected[c.name]
    if expected is not None:
        middle = float(np.exp(np.mean(np.log(eps[c.used]))))
        anchor = c.fit.coefficient * scale * middle**c.fit.exponent
        ax.plot(x, anchor * (eps / middle) ** expected, "--", color=color, lw=1.0, alpha=0.7)


def _legend_handles(result: ScalingResult) -> list:
    from matplotlib.lines import Line2D

    handles = []
    for c in result.components:
        slope = (
            "vanishes"
            if c.vanishes
            else "slope not measurable"
            if c.fit is None
            else f"slope {c.exponent:.2f}"
        )
        table = "" if result.expected is None else f" (Table I: {_table_slope(result.expected[c.name])})"
        handles.append(
            Line2D([], [], color=_COLORS[c.name], marker="o", label=f"{_LABELS[c.name]}: {slope}{table}")
        )
    grey = {"color": "0.4"}
    handles.append(
        Line2D(
            [],
            [],
            ls="none",
            marker="o",
            mfc="none",
            **grey,
            label="left out: near the floor (zeros not drawn)",
        )
    )
    handles.append(Line2D([], [], ls=":", **grey, label="rounding floor"))
    if result.expected is not None:
        handles.append(Line2D([], [], ls="--", **grey, label="Table I slope"))
    return handles


def _predicted_terms(prediction) -> dict[str, tuple[float, float]]:
    """``{component: (order, coefficient)}`` of the terms predicted, those predicted zero left out."""
    if prediction is None:
        return {}
    leading = getattr(prediction, "leading", prediction)
    out = {}
    for name in _COLORS:
        term = leading.get(name)
        if term is not None and term[1] != 0:
            out[name] = (float(term[0]), float(term[1]))
    return out


def _prediction_handles(result: ScalingResult, predicted: dict[str, tuple[float, float]]) -> list:
    from matplotlib.lines import Line2D

    handles = []
    for name, (order, coefficient) in predicted.items():
        value = abs(coefficient) * (1.0 if name == "theta" else 1.0 / result.l0)
        label = rf"{_LABELS[name]}: predicted {value:.3g} $\varepsilon^{{{order:g}}}$ ($\varepsilon$ in rad)"
        handles.append(Line2D([], [], ls="-.", lw=3.2, alpha=0.45, color=_COLORS[name], label=label))
    return handles


def _table_slope(order: float | None) -> str:
    """A Table I slope for the legend: ``8``, or ``cancels`` (a slope 0 would read as a constant)."""
    return "cancels" if order is None or order == 0 else f"{order:g}"


def _plain_eps_ticks(ax) -> None:
    """Label the ``eps`` axis with plain numbers at 1, 2 and 5 times the powers of ten."""
    from matplotlib.ticker import FuncFormatter

    def label(value: float, _position: object) -> str:
        mantissa = value / 10 ** np.floor(np.log10(value))
        return f"{value:g}" if np.isclose(mantissa, [1, 2, 5]).any() else ""

    ax.xaxis.set_major_formatter(FuncFormatter(label))
    ax.xaxis.set_minor_formatter(FuncFormatter(label))


def _title(result: ScalingResult) -> str:
    precision = "double precision" if result.digits is None else f"{result.digits} digits"
    return f"{result.gait} on {result.swimmer} ({precision})"
