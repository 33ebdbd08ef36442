"""Modal wheel: the radial point receptance as a sum over modes (thesis eq. 6.8).

Modes from ``vehicle.wheel.modes`` (a list of ``{frequency: Hz, modal_mass: kg, damping: loss
factor}``) or ``vehicle.wheel.modes_file`` (a CSV file with those three columns, one header line
allowed; a relative path is taken from the working directory; a regular UTF-8 text file of at most
16 MB, :func:`railfw.parameter_tables.read_text_file`). A mode of frequency 0 is a
rigid-body mode: the unsprung mass enters as ``{frequency: 0, modal_mass: 600, damping: 0}``.
Modal masses belong to mode shapes normalised to 1 at the contact point.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from railfw import plausibility
from railfw.errors import ConfigError
from railfw.interfaces import WheelModel
from railfw.kernels.wheels import modal_wheel_receptance
from railfw.parameter_tables import read_text_file

__all__ = ["ModalWheel", "MODE_FIELDS"]

#: columns of a mode (config mapping keys and CSV columns): Hz, kg, loss factor
MODE_FIELDS: tuple[str, ...] = ("frequency", "modal_mass", "damping")
_LIMITS = {
    "frequency": plausibility.Limit("Hz", (0.0, 1e5), None),
    "modal_mass": plausibility.Limit("kg", (1e-3, 1e5), None),
    "damping": plausibility.Limit("", (0.0, 1.0), (0.0, 0.1)),
}


def _number(value: Any, key: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(float(value)):
        raise ConfigError(key, value, "must be a finite number")
    return float(value)


def _check(rows: list[list[float]], key: str) -> NDArray:
    if not rows:
        raise ConfigError(key, rows, "at least one mode (frequency Hz, modal_mass kg, damping)")
    table = np.asarray(rows, dtype=float)
    for j, field in enumerate(MODE_FIELDS):
        for value in table[:, j]:
            if field == "modal_mass" and value <= 0:
                raise ConfigError(f"{key}.{field}", float(value), "modal masses in kg, all > 0")
            if value < 0:
                raise ConfigError(f"{key}.{field}", float(value), f"{field} must not be negative")
            plausibility.check(f"{key}.{field}", float(value), _LIMITS[field])
    return table


def _from_list(raw: Any) -> NDArray:
    key = "vehicle.wheel.modes"
    if isinstance(raw, str | bytes) or not isinstance(raw, list | tuple):
        raise ConfigError(key, raw, "a list of {frequency: Hz, modal_mass: kg, damping: loss factor}")
    rows = []
    for mode in raw:
        if not isinstance(mode, Mapping) or set(mode) != set(MODE_FIELDS):
            raise ConfigError(key, mode, f"each mode a mapping with exactly the keys {', '.join(MODE_FIELDS)}")
        rows.append([_number(mode[f], f"{key}.{f}") for f in MODE_FIELDS])
    return _check(rows, key)


def _from_file(path: Any) -> NDArray:
    key = "vehicle.wheel.modes_file"
    what = "a CSV file (columns frequency Hz, modal_mass kg, damping)"
    if not isinstance(path, str) or not path:
        raise ConfigError(key, path, f"a path to {what}")
    text = read_text_file(path, key, what=what)
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    rows = []
    for number, line in enumerate(lines):
        cells = [c.strip() for c in line.split(",")]
        try:
            rows.append([float(c) for c in cells])
        except ValueError:
            if number == 0:
                continue  # header line
            raise ConfigError(key, path, f"line {number + 1}: three numbers (frequency, modal_mass, damping)") from None
        if len(cells) != 3 or not all(math.isfinite(v) for v in rows[-1]):
            raise ConfigError(key, path, f"line {number + 1}: three finite numbers (frequency, modal_mass, damping)")
    return _check(rows, key)


class ModalWheel(WheelModel):
    """alpha_W = sum_n 1/(m_n (omega_n^2 (1 + i eta_n) - omega^2)) over configured modes (eq. 6.8)."""

    name: ClassVar[str] = "modal"
    description: ClassVar[str] = "radial point receptance as a modal sum (eq. 6.8): modes from config or a CSV file"
    reference: ClassVar[str] = "Wu, thesis 6.2.3, eq. 6.8"
    parameter_names: ClassVar[tuple[str, ...]] = ("modes", "modes_file")
    ignored_parameter_names: ClassVar[tuple[str, ...]] = ("mass", "modal_stiffness")

    def __init__(self, params: Mapping[str, Any]) -> None:
        super().__init__(params)
        listed, file = params.get("modes"), params.get("modes_file")
        if (listed is None) == (file is None):
            raise ConfigError("vehicle.wheel.modes", listed,
                              "the modal wheel needs either vehicle.wheel.modes or vehicle.wheel.modes_file (not both)")
        table = _from_list(listed) if listed is not None else _from_file(file)
        self.natural_frequency = 2 * np.pi * table[:, 0]  # rad/s
        self.modal_mass = table[:, 1]
        self.loss_factor = table[:, 2]

    def receptance(self, omega: NDArray) -> NDArray:
        return modal_wheel_receptance(omega, self.natural_frequency, self.modal_mass, self.loss_factor)
