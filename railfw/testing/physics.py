"""Physics checks of a plugin: passivity, reciprocity, mirror symmetry, closed form against the engine.

Conventions (docs/theory/conventions.md): exp(+i omega t), receptance alpha = displacement / force,
dynamic stiffness Z = force / displacement. The power a force F puts into a receptance matrix G is
(omega / 2) F^H [-(G - G^H) / 2i] F, into a dynamic stiffness Z (omega / 2) u^H [(Z - Z^H) / 2i] u:
passive means these Hermitian parts are positive semi-definite (for one degree of freedom:
Im alpha <= 0, Im Z >= 0, i.e. the real part of the mobility i omega alpha is >= 0). Matrices of
mixed units (displacement and slope) are compared after scaling by the square roots of their
diagonals, so that the thresholds are relative and free of units.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from railfw.errors import ModelDomainError
from railfw.interfaces import RailModel, SupportLaw, SupportPort, SupportValues
from railfw.kernels.waveguide import green_matrix, waveguide_modes
from railfw.models.supports.pad_sleeper_ballast import PadSleeperBallast
from railfw.solvers import ContinuousSolver, DiscreteGreenSolver, TrackProblem, WaveScatteringSolver
from railfw.testing.registration import ConformanceError

__all__ = [
    "RTOL", "PASSIVITY_TOL", "SEPARATIONS", "TRACK_VALUES", "rail_frequencies", "check_dissipative",
    "check_rail_contract", "check_rail_passivity", "check_rail_reciprocity", "check_rail_mirror_symmetry",
    "check_rail_engine", "check_track_solvers", "track_problem", "check_support_law", "check_point_dissipative",
    "check_finite",
]

#: relative tolerance of equalities that hold exactly in exact arithmetic (round-off of the engine: ~1e-13)
RTOL = 1e-9
#: the most negative dissipation allowed, relative to the scaled matrix (round-off only)
PASSIVITY_TOL = 1e-9
#: separations (m) at which free-rail Green's functions are compared
SEPARATIONS = np.array([0.05, 0.3, 0.9, 2.1, 4.5])
#: the chapter 6 ballasted track's supports (per support, SI), three of them different for independence checks
TRACK_VALUES = SupportValues(
    pad_stiffness=np.array([350e6, 120e6, 800e6]), pad_loss_factor=np.array([0.25, 0.1, 0.4]),
    sleeper_mass=np.array([162.0, 120.0, 250.0]), ballast_stiffness=np.array([50e6, 150e6, 30e6]),
    ballast_loss_factor=np.array([1.0, 0.6, 0.3]), pad_rotational_stiffness=np.array([0.65e6, 0.2e6, 1.0e6]),
)
SPACING = 0.6


def _fail(where: str, what: str) -> ConformanceError:
    return ConformanceError(f"{where}: {what}")


def rail_frequencies(cls: type, count: int = 24, low: float = 10.0, high: float = 3000.0) -> NDArray:
    """``count`` log-spaced frequencies (Hz) from ``low`` to ``high`` inside the model's valid range."""
    lo, hi = getattr(cls, "valid_frequency_range", (0.0, np.inf))
    return np.geomspace(max(lo, low), min(hi, high), count)


def check_finite(where: str, value: NDArray, shape: tuple[int, ...], complex_: bool | None = None) -> NDArray:
    """``value`` as an array of ``shape``, finite (and complex, or real, when asked)."""
    value = np.asarray(value)
    if value.shape != shape:
        raise _fail(where, f"shape {value.shape}, expected {shape}")
    if complex_ is True and not np.iscomplexobj(value):
        raise _fail(where, f"dtype {value.dtype}, expected complex")
    if complex_ is False and np.iscomplexobj(value):
        raise _fail(where, f"dtype {value.dtype}, expected real")
    if not np.all(np.isfinite(value)):
        raise _fail(where, "holds NaN or inf")
    return value


def check_dissipative(where: str, matrix: NDArray, sign: float, frequency: NDArray) -> float:
    """Check that sign * (M - M^H) / 2i is positive semi-definite for every leading index of
    ``matrix`` (..., p, p); returns the smallest scaled eigenvalue. ``sign`` = -1 for receptances,
    +1 for dynamic stiffnesses."""
    m = np.asarray(matrix, dtype=complex)
    dissipation = sign * (m - np.conj(np.swapaxes(m, -1, -2))) / 2j
    scale = np.sqrt(np.maximum(np.abs(np.diagonal(m, axis1=-2, axis2=-1)), 1e-300))
    scaled = dissipation / (scale[..., :, None] * scale[..., None, :])
    eigenvalues = np.linalg.eigvalsh(scaled)
    worst = eigenvalues.min(axis=-1)
    if np.any(worst < -PASSIVITY_TOL):
        at = np.unravel_index(np.argmin(worst), worst.shape)
        raise _fail(where, f"not passive: the dissipated power is negative (scaled eigenvalue {worst[at]:.3g}) at "
                    f"{np.atleast_1d(frequency)[at[0]]:.4g} Hz; with exp(+i omega t) a receptance needs Im <= 0, "
                    "a dynamic stiffness Im >= 0 (docs/theory/conventions.md)")
    return float(worst.min())


def _point_matrix(rail: RailModel, omega: NDArray) -> NDArray:
    n = len(rail.dof_names)
    return np.asarray(rail.green_function(omega)(np.zeros(1), np.eye(n), np.eye(n)))[:, 0]


def check_rail_contract(rail: RailModel, frequency: NDArray) -> None:
    """Vectors, outputs, ports and the Green's function have the shapes and kinds of the contract."""
    where = f"railfw.rails:{rail.name}"
    n = len(rail.dof_names)
    if n < 1 or not all(isinstance(d, str) for d in rail.dof_names):
        raise _fail(where, f"dof_names must name the generalised coordinates, got {rail.dof_names!r}")
    excitation = check_finite(f"{where} excitation()", rail.excitation(), (n,))
    if not np.any(excitation):
        raise _fail(where, "excitation() is zero")
    outputs = rail.outputs()
    if not outputs or len({o.name for o in outputs}) != len(outputs):
        raise _fail(where, f"outputs() must be non-empty with distinct names, got {[o.name for o in outputs]}")
    for output in outputs:
        check_finite(f"{where} output {output.name!r}", output.vector, (n,))
    if outputs[0].units != "m/N":
        raise _fail(where, f"outputs()[0] is the point receptance, units 'm/N', got {outputs[0].units!r}")
    ports = rail.support_ports()
    if not ports:
        raise _fail(where, "support_ports() is empty")
    for port in ports:
        check_finite(f"{where} port {port.name!r}", port.vector, (n,))
        if port.kind not in ("translational", "rotational") or not 0.0 <= port.pad_fraction <= 1.0:
            raise _fail(where, f"port {port.name!r}: kind {port.kind!r}, pad_fraction {port.pad_fraction}")
    shares = sum(port.pad_fraction for port in ports if port.kind == "translational")
    if abs(shares - 1.0) > 1e-12:
        raise _fail(where, f"the translational ports' pad_fraction add up to {shares}, not 1")
    if rail.direction not in ("vertical", "lateral"):
        raise _fail(where, f"direction must be 'vertical' or 'lateral', got {rail.direction!r}")
    if not (type(rail).has_waves() or type(rail).green_function is not RailModel.green_function):
        raise _fail(where, "gives neither waveguide matrices, free_waves nor a green_function")
    omega = 2 * np.pi * frequency
    g = rail.green_function(omega)(SEPARATIONS, np.eye(n), np.eye(n))
    check_finite(f"{where} green_function(omega)(z, I, I)", g, (frequency.size, SEPARATIONS.size, n, n), True)


def check_rail_passivity(rail: RailModel, frequency: NDArray) -> float:
    """The free rail's point receptance matrix at the generalised forces dissipates (radiates) power."""
    return check_dissipative(f"railfw.rails:{rail.name} free rail g(0)", _point_matrix(rail, 2 * np.pi * frequency),
                             -1.0, frequency)


def _entry_scale(point: NDArray) -> NDArray:
    d = np.sqrt(np.abs(np.diagonal(point, axis1=-2, axis2=-1)))  # (F, n)
    return d[:, None, :, None] * d[:, None, None, :]  # (F, 1, n, n)


def check_rail_reciprocity(rail: RailModel, frequency: NDArray) -> float:
    """g(z) = g(-z)^T (Maxwell-Betti) for the free rail, entry by entry; returns the largest scaled error."""
    omega = 2 * np.pi * frequency
    n = len(rail.dof_names)
    green = rail.green_function(omega)
    plus = green(SEPARATIONS, np.eye(n), np.eye(n))
    minus = green(-SEPARATIONS, np.eye(n), np.eye(n))
    error = np.abs(plus - np.swapaxes(minus, -1, -2)) / _entry_scale(_point_matrix(rail, omega))
    worst = float(error.max())
    if worst > RTOL:
        f, p, i, j = np.unravel_index(np.argmax(error), error.shape)
        raise _fail(f"railfw.rails:{rail.name}", f"not reciprocal: g_{i}{j}(z) != g_{j}{i}(-z) at z = "
                    f"{SEPARATIONS[p]} m, {frequency[f]:.4g} Hz (scaled error {worst:.3g} > {RTOL})")
    return worst


def check_rail_mirror_symmetry(rail: RailModel, frequency: NDArray) -> float:
    """The point-receptance observable under the unit excitation is even in z (free rail)."""
    omega = 2 * np.pi * frequency
    c = rail.outputs()[0].vector[:, None]
    e = rail.excitation()[:, None]
    green = rail.green_function(omega)
    plus, minus = green(SEPARATIONS, c, e)[..., 0, 0], green(-SEPARATIONS, c, e)[..., 0, 0]
    point = np.abs(green(np.zeros(1), c, e)[..., 0, 0])
    error = np.abs(plus - minus) / point
    worst = float(error.max())
    if worst > RTOL:
        f, p = np.unravel_index(np.argmax(error), error.shape)
        raise _fail(f"railfw.rails:{rail.name}", f"not mirror-symmetric: {rail.outputs()[0].name} at "
                    f"+{SEPARATIONS[p]} m differs from -{SEPARATIONS[p]} m by {worst:.3g} of the point value "
                    f"at {frequency[f]:.4g} Hz")
    return worst


def _compare(where: str, ours: NDArray, engine: NDArray, scale: NDArray, frequency: NDArray) -> float:
    error = np.abs(ours - engine) / scale
    worst = float(error.max())
    if worst > RTOL:
        f = np.unravel_index(np.argmax(error), error.shape)[0]
        raise _fail(where, f"differs from the waveguide engine by {worst:.3g} (scaled) at {frequency[f]:.4g} Hz")
    return worst


def check_rail_engine(rail: RailModel, frequency: NDArray,
                      reference: Callable[[RailModel, NDArray, NDArray], NDArray] | None = None) -> dict[str, float]:
    """Where the model gives a closed form beside what the generic engine can build, the two agree:
    its ``green_function`` against the residue sum of its waves (``kernels.waveguide.green_matrix``),
    its ``free_waves`` against the eigen-decomposition of its matrices, and ``reference(rail, omega,
    z)`` (a closed-form point/transfer receptance (F, P) of the unit excitation, z including 0)
    against the engine. Returns the largest scaled difference of each comparison made (none: {})."""
    cls = type(rail)
    where = f"railfw.rails:{rail.name}"
    omega = 2 * np.pi * frequency
    n = len(rail.dof_names)
    z = np.concatenate([[0.0], SEPARATIONS, -SEPARATIONS])
    found: dict[str, float] = {}
    scale = _entry_scale(_point_matrix(rail, omega))
    if cls.has_waves():
        engine = green_matrix(rail.free_waves(omega), z, np.eye(n), np.eye(n))
        if cls.green_function is not RailModel.green_function:
            found["green_function vs waves"] = _compare(f"{where} green_function", rail.green_function(omega)(
                z, np.eye(n), np.eye(n)), engine, scale, frequency)
        if cls.has_waveguide_matrices() and cls.free_waves is not RailModel.free_waves:
            m = rail.matrices(omega)
            modes = waveguide_modes(omega, m.mass, m.d2, m.d1, m.stiffness)
            found["free_waves vs matrices"] = _compare(f"{where} free_waves", engine,
                                                       green_matrix(modes, z, np.eye(n), np.eye(n)), scale, frequency)
        if reference is not None:
            c, e = rail.outputs()[0].vector[:, None], rail.excitation()[:, None]
            ours = np.asarray(reference(rail, omega, z))
            check_finite(f"{where} reference", ours, (frequency.size, z.size), True)
            projected = green_matrix(rail.free_waves(omega), z, c, e)[..., 0, 0]
            found["reference vs engine"] = _compare(f"{where} closed form (reference)", ours, projected,
                                                    np.abs(projected[:, :1]), frequency)
    return found


def track_problem(rail: RailModel, law: SupportLaw | None = None, count: int = 40, jitter: float = 0.0,
                  support: str = "discrete") -> TrackProblem:
    """``rail`` on ``count`` supports of :data:`TRACK_VALUES` (cycled), spacing 0.6 m, symmetric about
    the excitation at mid-span unless ``jitter`` (m) moves each support at random (seed 0)."""
    z = (np.arange(count) - count / 2 + 0.5) * SPACING
    z = z + np.random.default_rng(0).uniform(-jitter, jitter, count) if jitter else z
    values = TRACK_VALUES.take(np.arange(count) % TRACK_VALUES.count)
    if not jitter:  # mirror-symmetric values as well as positions
        values = values.take(np.minimum(np.arange(count), count - 1 - np.arange(count)) % TRACK_VALUES.count)
    return TrackProblem(rail, law or PadSleeperBallast(), values, z, support, SPACING)


def check_track_solvers(rail: RailModel, frequency: NDArray, law: SupportLaw | None = None) -> dict[str, float]:
    """The rail on a discrete track: the drive-point receptance is passive (dense solver, and the
    continuous foundation where the model supports it), transfer receptances are reciprocal on an
    irregular layout (force at 0 and at 1.3 m), mirror-symmetric on a symmetric one, and the wave
    scattering solver equals the dense one (free far field) where the rail has waves."""
    where = f"track with railfw.rails:{rail.name}"
    omega = 2 * np.pi * frequency
    e = rail.excitation()[:, None]
    found: dict[str, float] = {}
    dense = DiscreteGreenSolver(symmetry="off")
    irregular = track_problem(rail, law, jitter=0.12)
    other = 1.3
    cases = dense.solve_excitations(omega, irregular, np.array([0.0, other]), np.array([-1, -1]),
                                    np.array([0.0, other]), np.zeros(0, dtype=int), e)
    drive = cases.field[0, :, 0, 0]
    found["passivity"] = check_dissipative(f"{where} (dense solver) drive point", drive[:, None, None], -1.0, frequency)
    a, b = cases.field[0, :, 1, 0], cases.field[1, :, 0, 0]
    found["reciprocity"] = _relative(f"{where}: transfer 0 -> {other} m vs {other} -> 0 m (reciprocity)", a, b,
                                     np.abs(drive), frequency)
    symmetric = track_problem(rail, law)
    at = np.array([0.9, 2.1, -0.9, -2.1])
    response = dense.solve(omega, symmetric, at)
    found["mirror symmetry"] = _relative(f"{where}: transfer at +z vs -z on a symmetric track",
                                         response.transfer[:, :2], response.transfer[:, 2:],
                                         np.abs(response.point[:, :1]), frequency)
    if type(rail).has_waves():
        waves = WaveScatteringSolver(far_field="free").solve(omega, symmetric, at)
        found["wave vs dense"] = _relative(f"{where}: wave scattering vs dense solver", waves.transfer,
                                           response.transfer, np.abs(response.point[:, :1]), frequency, 1e-7)
    try:
        _, field = ContinuousSolver().solve_field(omega, track_problem(rail, law, support="continuous"),
                                                  np.zeros(1), e)
    except ModelDomainError:  # a rail with a Green's function of its own but no foundation: dense solver only
        pass
    else:
        found["continuous passivity"] = check_dissipative(f"{where} (continuous foundation) drive point",
                                                          field[:, 0, 0, None, None], -1.0, frequency)
    return found


def _relative(where: str, a: NDArray, b: NDArray, scale: NDArray, frequency: NDArray, rtol: float = RTOL) -> float:
    error = np.abs(a - b) / (scale if np.ndim(scale) == np.ndim(a) else scale[:, None])
    worst = float(np.max(error))
    if worst > rtol:
        f = np.unravel_index(np.argmax(error), error.shape)[0]
        raise _fail(where, f"differ by {worst:.3g} of the point receptance at {frequency[f]:.4g} Hz (> {rtol})")
    return worst


#: port sets a support law is checked with: one port, a pad split over two, a pad and a rotational port
PORT_SETS: tuple[tuple[SupportPort, ...], ...] = (
    (SupportPort("v", np.array([1.0, 0.0])),),
    (SupportPort("head", np.array([1.0, 0.0]), pad_fraction=0.5), SupportPort("foot", np.array([0.0, 1.0]),
                                                                             pad_fraction=0.5)),
    (SupportPort("lateral", np.array([1.0, 0.0])), SupportPort("rotation", np.array([0.0, 1.0]), "rotational")),
)


def check_support_law(law: SupportLaw, frequency: NDArray, values: SupportValues = TRACK_VALUES) -> dict[str, float]:
    """Shapes, passivity ((Z - Z^H)/2i >= 0), reciprocity (Z = Z^T) and independence of the supports
    (reversing the supports reverses the stiffnesses) for each of :data:`PORT_SETS`."""
    where = f"railfw.supports:{law.name}"
    omega = 2 * np.pi * frequency
    found = {"passivity": np.inf, "reciprocity": 0.0}
    for ports in PORT_SETS:
        p, count = len(ports), values.count
        label = f"{where} with ports {[port.name for port in ports]}"
        z = check_finite(f"{label} dynamic_stiffness", law.dynamic_stiffness(omega, values, ports),
                         (frequency.size, count, p, p), True)
        check_finite(f"{label} sleeper_transfer", law.sleeper_transfer(omega, values, ports),
                     (frequency.size, count, p))
        found["passivity"] = min(found["passivity"], check_dissipative(label, z, 1.0, frequency))
        scale = np.sqrt(np.abs(np.diagonal(z, axis1=-2, axis2=-1)))
        error = np.abs(z - np.swapaxes(z, -1, -2)) / np.maximum(scale[..., :, None] * scale[..., None, :], 1e-300)
        found["reciprocity"] = max(found["reciprocity"], float(error.max()))
        if error.max() > RTOL:
            raise _fail(label, f"not reciprocal: Z != Z^T (scaled {error.max():.3g})")
        reverse = np.arange(count)[::-1]
        flipped = law.dynamic_stiffness(omega, values.take(reverse), ports)
        if not np.allclose(flipped, z[:, reverse], rtol=RTOL, atol=0):
            raise _fail(label, "support i depends on other supports' values (reversed supports, different result)")
    return found


def check_point_dissipative(where: str, value: NDArray, sign: float, frequency: NDArray) -> float:
    """One degree of freedom: sign * Im(value) >= -tol |value| (receptance sign -1, dynamic stiffness +1)."""
    return check_dissipative(where, np.asarray(value)[:, None, None], sign, frequency)
