"""The flow regime of a swimmer: its Reynolds number, from quantities written with their units.

``Re = v L / nu``, with ``nu`` the fluid's kinematic viscosity (a dynamic viscosity ``mu`` gives
``nu = mu / rho``) and, where the speed is a joint's angular speed ``omega``, the paper's typical
velocity ``v = 0.5 L omega`` (docs/model.md §9: 60000 cSt silicone oil, ``L = l2 = 14 cm``,
``omega = 0.24 rad/s``: ``v = 0.0168 m/s``, ``Re ~ 0.039``). purcell's model is Stokes flow (no
inertia, docs/model.md §3): it is the right model only while ``Re`` is much smaller than 1.

Units are read from a small table (:data:`UNITS`), not from a units library: the few units of these
four kinds are all this needs, and a dependency such as ``pint`` would add its import time (a large
part of a second) to every run of the command line.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from .._errors import DataError

__all__ = [
    "UNITS",
    "KINDS",
    "STOKES_LIMIT",
    "WATER_DENSITY",
    "Regime",
    "reynolds",
    "parse_quantity",
    "read_quantity",
]

#: Above this Reynolds number the Stokes-flow model is questionable (inertia is no longer negligible).
STOKES_LIMIT = 0.1
#: The density a specific gravity is relative to: water (at 4 deg C), kg/m^3.
WATER_DENSITY = 1000.0

#: Each kind of quantity, its units as written, and the factor to SI (m, rad/s, m/s, m^2/s, Pa s, kg/m^3).
UNITS: dict[str, dict[str, float]] = {
    "length": {"m": 1.0, "cm": 1e-2, "mm": 1e-3},
    "angular speed": {"rad/s": 1.0, "deg/s": math.pi / 180, "rpm": 2 * math.pi / 60},
    "speed": {"m/s": 1.0, "cm/s": 1e-2, "mm/s": 1e-3},
    "kinematic viscosity": {"m^2/s": 1.0, "mm^2/s": 1e-6, "cSt": 1e-6, "St": 1e-4},
    "dynamic viscosity": {"Pa*s": 1.0, "Pa.s": 1.0, "mPa*s": 1e-3, "mPa.s": 1e-3, "cP": 1e-3, "P": 0.1},
    "density": {"kg/m^3": 1.0, "g/cm^3": 1e3},
}
KINDS = tuple(UNITS)

#: Other spellings of the same units (exact, case-sensitive: ``mPa*s`` is not ``MPa*s``).
_ALIASES = {"cst": "cSt", "cp": "cP", "RPM": "rpm", "rev/min": "rpm", "Pas": "Pa*s", "mPas": "mPa*s"}
_NUMBER = re.compile(r"^([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|[-+]?(?:inf|infinity|nan))\s*(.*)$", re.I)


def _normal(unit: str) -> str:
    """A unit as looked up: no caret before a power, superscripts as digits, a space or dot-operator
    between units a ``*``."""
    unit = unit.replace("\u00b2", "2").replace("\u00b3", "3").replace("\u00b7", "*").replace("\u22c5", "*")
    unit = re.sub(r"\s+", "*", unit.strip())
    return unit.replace("^", "")


_LOOKUP: dict[str, tuple[str, str]] = {}  # normal spelling -> (kind, unit as in UNITS)
for _kind, _table in UNITS.items():
    for _unit in _table:
        _LOOKUP[_normal(_unit)] = (_kind, _unit)
for _alias, _unit in _ALIASES.items():
    _LOOKUP[_normal(_alias)] = next((k, u) for k, t in UNITS.items() for u in t if u == _unit)


def _a(kind: str) -> str:
    return ("an " if kind[0] in "aeiou" else "a ") + kind


def _accepted(kinds: tuple[str, ...]) -> str:
    return "; ".join(f"{kind}: {', '.join(UNITS[kind])}" for kind in kinds)


def read_quantity(text: str, kinds: tuple[str, ...] | str) -> tuple[str, float, str]:
    """A number with its unit, e.g. ``"60000cSt"`` or ``"0.24 rad/s"``, as ``(kind, value in SI, unit)``.

    Parameters
    ----------
    text : str
        The number, then (with or without a space) one of the units of :data:`UNITS` of ``kinds``.
    kinds : str or tuple of str
        The kinds of quantity accepted, keys of :data:`UNITS`.

    Raises
    ------
    DataError
        No unit, a unit not of ``kinds`` (naming the units accepted), or a value that is not a positive,
        finite number.

    Examples
    --------
    >>> read_quantity("0.24rad/s", ("angular speed", "speed"))
    ('angular speed', 0.24, 'rad/s')
    >>> read_quantity("1.68 cm/s", ("angular speed", "speed"))
    ('speed', 0.0168, 'cm/s')
    """
    kinds = (kinds,) if isinstance(kinds, str) else tuple(kinds)
    unknown = [k for k in kinds if k not in UNITS]
    if unknown:
        raise ValueError(f"unknown kinds of quantity {unknown}: the kinds are {', '.join(KINDS)}")
    shown = text.strip()
    match = _NUMBER.match(shown)
    if match is None:
        raise DataError(f"{shown!r} is not a number with a unit: give e.g. 1.5{next(iter(UNITS[kinds[0]]))}")
    number, unit = match.groups()
    if not unit:
        raise DataError(f"{shown!r} has no unit: give one ({_accepted(kinds)})")
    found = _LOOKUP.get(_normal(unit))
    if found is None or found[0] not in kinds:
        what = (
            f"is {_a(found[0])}, not {' or '.join(map(_a, kinds))}" if found else "is not a unit known here"
        )
        raise DataError(f"{shown!r}: {unit!r} {what} (units accepted: {_accepted(kinds)})")
    value = float(number)
    if not math.isfinite(value) or value <= 0:
        raise DataError(f"{shown!r} must be a positive, finite {found[0]}")
    kind, canonical = found
    si = value * UNITS[kind][canonical]
    if not math.isfinite(si) or si <= 0:
        raise DataError(f"{shown!r} is out of the range of double precision in SI units")
    return kind, si, canonical


def parse_quantity(text: str, kind: str) -> float:
    """The value of ``text`` (a number and a unit of ``kind``, :data:`UNITS`) in SI units.

    Examples
    --------
    >>> parse_quantity("60000cSt", "kinematic viscosity"), parse_quantity("14 cm", "length")
    (0.06, 0.14)
    >>> parse_quantity("14", "length")
    Traceback (most recent call last):
    ...
    purcell._errors.DataError: '14' has no unit: give one (length: m, cm, mm)
    """
    return read_quantity(text, (kind,))[1]


@dataclass(frozen=True)
class Regime:
    """The Reynolds number of a swimmer and what it was computed from, in SI units.

    Attributes
    ----------
    reynolds : float
        ``Re = v L / nu``.
    speed : float
        ``v``, m/s (``0.5 L omega`` where an angular speed was given).
    length : float
        ``L``, m.
    kinematic_viscosity : float
        ``nu``, m^2/s.
    angular_speed : float or None
        ``omega``, rad/s, where given.
    dynamic_viscosity : float or None
        ``mu = nu rho``, Pa s, where given or where a density makes it known.
    density : float or None
        ``rho``, kg/m^3, where given.
    from_dynamic : bool
        ``nu`` was computed as ``mu / rho`` from a dynamic viscosity.
    """

    reynolds: float
    speed: float
    length: float
    kinematic_viscosity: float
    angular_speed: float | None = None
    dynamic_viscosity: float | None = None
    density: float | None = None
    from_dynamic: bool = False

    @property
    def stokes(self) -> bool:
        """Whether ``Re`` is at most :data:`STOKES_LIMIT` (Stokes flow, purcell's model, applies)."""
        return self.reynolds <= STOKES_LIMIT

    @property
    def formula(self) -> str:
        """How ``Re`` was computed, e.g. ``"Re = v L / nu, v = 0.5 L omega"``."""
        parts = ["Re = v L / nu"]
        if self.angular_speed is not None:
            parts.append("v = 0.5 L omega")
        if self.from_dynamic:
            parts.append("nu = mu / rho")
        return ", ".join(parts)


def reynolds(
    *,
    length: float,
    kinematic_viscosity: float | None = None,
    dynamic_viscosity: float | None = None,
    density: float | None = None,
    angular_speed: float | None = None,
    speed: float | None = None,
) -> Regime:
    """The Reynolds number ``Re = v L / nu`` of a swimmer of length ``L`` (SI units throughout).

    Parameters
    ----------
    length : float
        ``L``, m (the paper takes a side link, ``l2``).
    kinematic_viscosity, dynamic_viscosity : float
        ``nu`` in m^2/s, or ``mu`` in Pa s (which needs ``density``): exactly one.
    density : float, optional
        ``rho``, kg/m^3.
    angular_speed, speed : float
        A joint's angular speed ``omega``, rad/s (then ``v = 0.5 L omega``, the paper's typical
        velocity), or the speed ``v`` itself, m/s: exactly one.

    Returns
    -------
    Regime

    Raises
    ------
    DataError
        A value that is not positive and finite, or not exactly one of each pair.

    Examples
    --------
    >>> r = reynolds(length=0.14, kinematic_viscosity=0.06, angular_speed=0.24)
    >>> round(r.speed, 12), round(r.reynolds, 12), r.stokes
    (0.0168, 0.0392, True)
    """
    if (kinematic_viscosity is None) == (dynamic_viscosity is None):
        raise DataError("give the kinematic viscosity or the dynamic viscosity (with a density), not both")
    if (angular_speed is None) == (speed is None):
        raise DataError("give a joint's angular speed or the linear speed, not both")
    values = {
        "length": length,
        "kinematic viscosity": kinematic_viscosity,
        "dynamic viscosity": dynamic_viscosity,
        "density": density,
        "angular speed": angular_speed,
        "speed": speed,
    }
    for name, value in values.items():
        if value is not None and not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise DataError(f"the {name} must be a positive, finite number, got {value!r}")
    from_dynamic = dynamic_viscosity is not None
    if dynamic_viscosity is not None:
        if density is None:
            raise DataError(
                f"a dynamic viscosity ({dynamic_viscosity:g} Pa s) needs the fluid's density to give the "
                "kinematic viscosity nu = mu / rho"
            )
        kinematic_viscosity = dynamic_viscosity / density
    elif density is not None:
        dynamic_viscosity = kinematic_viscosity * density
    assert kinematic_viscosity is not None
    v = 0.5 * length * angular_speed if angular_speed is not None else speed
    assert v is not None
    re_number = v * length / kinematic_viscosity
    if not (math.isfinite(re_number) and math.isfinite(v) and re_number > 0):
        raise DataError(
            f"the Reynolds number of v = {v:g} m/s, L = {length:g} m, nu = {kinematic_viscosity:g} m^2/s is "
            "beyond double precision: check the units"
        )
    return Regime(
        float(re_number),
        float(v),
        float(length),
        float(kinematic_viscosity),
        None if angular_speed is None else float(angular_speed),
        None if dynamic_viscosity is None else float(dynamic_viscosity),
        None if density is None else float(density),
        from_dynamic,
    )
