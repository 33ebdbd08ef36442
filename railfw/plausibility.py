"""The one table of plausibility ranges for physical config values (documented in docs/plausibility.md).

Each entry maps a full config key to a :class:`Limit`: values outside ``reject`` cannot be meant
(a unit mistake, a non-physical value) and raise :class:`~railfw.errors.ConfigError`; values
inside ``reject`` but outside ``warn`` are possible yet unusual for a railway track and log one
warning line. Either range may be ``None`` (no such check). Sign rules (positive, non-negative)
are applied by :mod:`railfw.params` before the table.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

from railfw.errors import ConfigError

__all__ = [
    "Limit", "LIMITS", "LOSS_FACTOR_MAX", "RAIL_LOSS_FACTOR_MAX", "check", "format_value", "table_row",
    "markdown_table",
]

log = logging.getLogger(__name__)

#: upper bound of support loss factors (pads, ballast): eta = 2 exceeds any real pad or ballast
LOSS_FACTOR_MAX = 2.0
#: upper bound of a rail's loss factor (and of fractions not in the table): steel is far below 1
RAIL_LOSS_FACTOR_MAX = 1.0


@dataclass(frozen=True)
class Limit:
    """Reject and warn ranges (inclusive) of one config value, in ``unit`` (SI; "" if dimensionless)."""

    unit: str
    reject: tuple[float, float] | None = None
    warn: tuple[float, float] | None = None


_KAPPA = Limit("", (0.05, 1.0), (0.2, 1.0))
_LOSS_RAIL = Limit("", (0.0, RAIL_LOSS_FACTOR_MAX), (0.0, 0.1))

#: full config key -> limits; rail keys are shared by every built-in model that reads them
LIMITS: dict[str, Limit] = {
    # rail (steel rails; the wide reject ranges allow other materials and scaled models)
    "rail.E": Limit("Pa", (1e9, 1e13), (1e11, 3e11)),
    "rail.G": Limit("Pa", (1e9, 1e13), (4e10, 1.2e11)),
    "rail.density": Limit("kg/m^3", (100.0, 30000.0), (7000.0, 8500.0)),
    "rail.loss_factor": _LOSS_RAIL,
    "rail.area": Limit("m^2", (1e-4, 0.1), (2e-3, 2e-2)),
    "rail.second_moment": Limit("m^4", (1e-8, 1e-2), (5e-6, 1e-4)),
    "rail.shear_coefficient": _KAPPA,
    "rail.head_area": Limit("m^2", (1e-5, 0.1), (1e-3, 2e-2)),
    "rail.head_second_moment": Limit("m^4", (1e-10, 1e-2), (5e-7, 1e-4)),
    "rail.head_polar_moment": Limit("m^4", (1e-12, 1e-3), (1e-7, 1e-4)),
    "rail.head_torsion_constant": Limit("m^4", (1e-12, 1e-3), (1e-7, 1e-4)),
    "rail.head_shear_coefficient": _KAPPA,
    "rail.foot_area": Limit("m^2", (1e-6, 0.1), (1e-4, 2e-2)),
    "rail.foot_second_moment": Limit("m^4", (1e-12, 1e-2), (1e-8, 1e-4)),
    "rail.foot_polar_moment": Limit("m^4", (1e-12, 1e-3), (1e-8, 1e-4)),
    "rail.foot_torsion_constant": Limit("m^4", (1e-12, 1e-3), (1e-8, 1e-4)),
    "rail.foot_shear_coefficient": _KAPPA,
    "rail.foot_stiffness": Limit("N/m^2", (1e6, 1e13), (1e8, 1e11)),
    "rail.web_area": Limit("m^2", (1e-6, 0.1), (5e-4, 1e-2)),
    "rail.web_second_moment": Limit("m^4/m", (1e-12, 1e-3), (1e-8, 1e-5)),
    "rail.web_torsion_constant": Limit("m^4", (0.0, 1e-3), None),
    "rail.web_height": Limit("m", (1e-3, 1.0), (0.05, 0.25)),
    "rail.head_half_height": Limit("m", (0.0, 0.5), (0.005, 0.06)),
    "rail.foot_half_height": Limit("m", (0.0, 0.5), (0.003, 0.05)),
    # track, per support
    "track.spacing": Limit("m", (0.2, 2.0), (0.4, 1.0)),
    "track.num_supports": Limit("", (1, 100_000), None),
    "track.pad.stiffness": Limit("N/m", (1e5, 1e11), (5e6, 3e9)),
    "track.pad.loss_factor": Limit("", (0.0, LOSS_FACTOR_MAX), (0.0, 1.0)),
    "track.pad.rotational_stiffness": Limit("N m/rad", (0.0, 1e10), (0.0, 1e8)),
    "track.sleeper.mass": Limit("kg", (0.0, 5000.0), (0.0, 500.0)),
    "track.ballast.stiffness": Limit("N/m", (1e5, 1e11), (5e6, 1e9)),
    "track.ballast.loss_factor": Limit("", (0.0, LOSS_FACTOR_MAX), (0.0, 1.5)),
    # random track: bounds of the random factors (track.random.spacing uses track.spacing)
    "track.random.ballast_factor": Limit("", (0.0, 10.0), (0.0, 3.0)),
    "track.random.pad_factor": Limit("", (0.0, 10.0), (0.1, 3.0)),
    "track.random.mass_factor": Limit("", (0.0, 10.0), (0.0, 3.0)),
    # frequency axis
    "frequency.start": Limit("Hz", (0.1, 1e5), (1.0, 2e4)),
    "frequency.stop": Limit("Hz", (0.1, 1e5), (1.0, 2e4)),
    "frequency.num": Limit("", (1, 1_000_000), None),
    # studies
    "study.decay_spans": Limit("", (1, 10_000), (1, 200)),
    "study.roughness": Limit("m", (1e-12, 1e-2), (1e-8, 1e-4)),
    # vehicle: wheels and wheel/rail contact (thesis 6.2.3)
    "vehicle.wheel.mass": Limit("kg", (1.0, 1e5), (100.0, 3000.0)),
    "vehicle.wheel.modal_stiffness": Limit("N/m", (1e6, 1e13), (1e8, 1e11)),
    "vehicle.contact.stiffness": Limit("N/m", (1e6, 1e12), (1e8, 1e10)),
    "vehicle.contact.reference_stiffness": Limit("N/m", (1e6, 1e12), (1e8, 1e10)),
    "vehicle.contact.reference_load": Limit("N", (100.0, 1e6), (10e3, 300e3)),
}


def format_value(value: float) -> str:
    """``value`` as written in a config: integers without a decimal point, other values with %g."""
    if isinstance(value, int) and not isinstance(value, bool):
        return str(value)
    if isinstance(value, float) and value.is_integer() and abs(value) < 1e6:
        return str(int(value))
    return f"{value:g}"


def _span(bounds: tuple[float, float], unit: str) -> str:
    text = f"between {format_value(bounds[0])} and {format_value(bounds[1])}"
    return f"{text} {unit}" if unit else text


def check(key: str, value: float, limit: Limit | None = None) -> None:
    """Reject or warn about ``value`` of config ``key`` by ``limit`` (default: the table's entry, if any)."""
    limit = limit or LIMITS.get(key)
    if limit is None:
        return
    if limit.reject is not None and not limit.reject[0] <= value <= limit.reject[1]:
        units = "; values are SI units" if limit.unit else ""
        raise ConfigError(key, value, f"outside the plausible range ({_span(limit.reject, limit.unit)}){units}")
    if limit.warn is not None and not limit.warn[0] <= value <= limit.warn[1]:
        log.warning("%s=%s is unusual for a railway track (usually %s); check the value and its units",
                    key, format_value(value), _span(limit.warn, limit.unit))


def table_row(limit: Limit) -> tuple[str, str, str]:
    """(unit, reject outside, warn outside) cells of the docs table for ``limit``."""

    def cell(bounds: tuple[float, float] | None) -> str:
        return "-" if bounds is None else f"[{format_value(bounds[0])}, {format_value(bounds[1])}]"

    return limit.unit or "-", cell(limit.reject), cell(limit.warn)


def markdown_table() -> str:
    """The table as Markdown (docs/plausibility.md carries it; a test keeps the two equal)."""
    lines = ["| key | unit | refused outside | warning outside |", "|---|---|---|---|"]
    lines += [f"| `{key}` | {' | '.join(table_row(limit))} |" for key, limit in LIMITS.items()]
    return "\n".join(lines)
