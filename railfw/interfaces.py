"""Interfaces of the plugin kinds: rail models, support laws, wheel models, studies.

Conventions (docs/theory/conventions.md): SI units; harmonic time dependence exp(+i omega t); hysteretic
damping as complex stiffness K (1 + i eta); receptance = displacement / force (m/N). Arrays
carry a leading frequency axis of length F. A model class is constructed from a mapping of its
parameters (validated, nothing computed in the constructor) and exposes pure array methods.
"""

from __future__ import annotations

import dataclasses
from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar, Literal, Protocol

import numpy as np
from numpy.typing import NDArray

from railfw.errors import ConfigError

if TYPE_CHECKING:
    from railfw.kernels.waveguide import WaveguideModes

__all__ = [
    "GreenFunction", "SectionMatrices", "SupportPort", "RailModel", "SupportLaw", "SupportValues", "Study", "Output",
    "WheelModel",
]


class GreenFunction(Protocol):
    """Green's function matrix of an infinite uniform rail at F fixed frequencies.

    ``g(separation, outputs, inputs)`` returns C^T g(z - z') B with shape (F, P, a, b) for
    separations (P,) in m, observables ``outputs`` (n, a) and generalised forces ``inputs`` (n, b).
    """

    def __call__(self, separation: NDArray, outputs: NDArray, inputs: NDArray) -> NDArray: ...


@dataclass(frozen=True)
class SectionMatrices:
    """Matrices of the waveguide equation D q'' + G q' + (omega^2 M - K) q = 0 (eq. 2.11, 3.13).

    Each is (n, n) or (F, n, n), complex where loss factors apply; per unit length of rail.
    ``stiffness`` is the rail's own K_R; a continuous foundation is added by the solver.
    """

    mass: NDArray
    d2: NDArray
    d1: NDArray
    stiffness: NDArray


@dataclass(frozen=True)
class SupportPort:
    """Where a support acts on the rail.

    ``vector`` (n,) maps q to the port displacement (v^T q) and a port force P to the generalised
    force P v. ``kind`` "translational": connected through its share ``pad_fraction`` of the pad
    to the sleeper mass; "rotational": the pad's rotational stiffness, to ground (eq. 3.28).
    """

    name: str
    vector: NDArray
    kind: Literal["translational", "rotational"] = "translational"
    pad_fraction: float = 1.0


@dataclass(frozen=True)
class Output:
    """A response quantity at the rail: observable ``vector`` (n,) of q, with its name and unit.

    Outputs sharing a ``group`` are stacked into one Dataset variable named after the group with
    an ``output`` dimension (e.g. cross receptances); ungrouped outputs get a variable each.
    """

    name: str
    vector: NDArray
    long_name: str
    units: str = "m/N"
    group: str | None = None


class RailModel(ABC):
    """A beam-type rail as a waveguide (docs/theory/rail_models.md#waveguide-form).

    Subclasses set the class variables and implement :meth:`matrices` (or, in closed form,
    :meth:`free_waves`), :meth:`excitation`, :meth:`outputs` and :meth:`support_ports`.
    ``outputs()[0]`` is the point receptance observable (rail head, vertical; or top of head,
    lateral).
    """

    name: ClassVar[str]
    description: ClassVar[str]
    reference: ClassVar[str] = ""
    dof_names: ClassVar[tuple[str, ...]]
    #: parameter names this model reads from ``rail.*`` besides ``model``
    parameter_names: ClassVar[tuple[str, ...]]
    #: keys a model accepts and deliberately leaves unused (a physical limit it represents, e.g. the
    #: shear properties of a shear-rigid beam), so that presets of a richer model still apply
    ignored_parameter_names: ClassVar[tuple[str, ...]] = ()
    valid_frequency_range: ClassVar[tuple[float, float]] = (0.0, np.inf)
    #: direction of the excitation and the support ports: "vertical" or "lateral" (a lateral rail
    #: takes only the relative stiffening of the vertical preload laws, docs/theory/preload.md)
    direction: ClassVar[str] = "vertical"

    def __init__(self, params: Mapping[str, Any]) -> None:
        self.params = dict(params)

    def matrices(self, omega: NDArray) -> SectionMatrices:
        """Mass, D, G and rail stiffness K_R at angular frequencies ``omega`` (rad/s).

        Models without waveguide matrices skip this and override :meth:`free_waves` (every
        solver then works; the dispersion study and a continuous foundation through the generic
        engine do not) or :meth:`green_function`.
        """
        from railfw.errors import ModelDomainError

        raise ModelDomainError(f"rail model {self.name!r} does not provide waveguide matrices")

    def free_waves(self, omega: NDArray) -> WaveguideModes:
        """Waves of the free rail at ``omega`` (F,) rad/s, split by direction (eq. 2.14-2.17, 2.31).

        Returns :class:`~railfw.kernels.waveguide.WaveguideModes`: n exponents lambda per
        direction (1/m), wave shapes in q (columns) and modal amplitudes per unit generalised
        force (rows), such that g(z > 0) = -Phi_R exp(lambda_R z) P_R and
        g(z < 0) = +Phi_L exp(lambda_L z) P_L. The default eigen-decomposes the state matrix of
        :meth:`matrices`; a closed-form rail overrides this instead of :meth:`matrices`.
        """
        from railfw.errors import ModelDomainError
        from railfw.kernels.waveguide import waveguide_modes

        if not self.has_waveguide_matrices():
            raise ModelDomainError(
                f"rail model {self.name!r} provides neither waveguide matrices nor its free waves"
            )
        mats = self.matrices(omega)
        return waveguide_modes(omega, mats.mass, mats.d2, mats.d1, mats.stiffness)

    def green_function(self, omega: NDArray, foundation: NDArray | None = None) -> GreenFunction:
        """Green's function of the free rail, or of the rail on a continuous foundation.

        ``foundation`` (F, p, p): per-length dynamic stiffness at the support ports (N/m^2), added
        to K as B Z B^T (eq. 2.23), which needs :meth:`matrices` (a rail with waves only overrides
        this for the supported case). The free rail is built from :meth:`free_waves` (eq. 2.31).
        """
        import functools

        from railfw.kernels.waveguide import green_matrix, supported_stiffness, waveguide_modes

        if foundation is None:
            return functools.partial(green_matrix, self.free_waves(omega))
        mats = self.matrices(omega)
        b = np.stack([port.vector for port in self.support_ports()], axis=1).astype(float)
        stiffness = supported_stiffness(mats.stiffness, b, foundation)
        modes = waveguide_modes(omega, mats.mass, mats.d2, mats.d1, stiffness)
        return functools.partial(green_matrix, modes)

    @abstractmethod
    def excitation(self) -> NDArray:
        """Generalised force vector (n,) of a unit external force (eq. 2.27b, B17)."""

    @abstractmethod
    def outputs(self) -> tuple[Output, ...]:
        """Observables at the excitation point; the first is the point receptance."""

    @abstractmethod
    def support_ports(self) -> tuple[SupportPort, ...]:
        """How pads, sleepers and ballast attach to the rail."""

    def rotation_port(self) -> tuple[SupportPort, Output] | None:
        """The rotation of the rail seat for the pad's rotational stiffness on a vertical rail
        (thesis Appendix A, eq. A4), and the slope observable it gives (``slope_receptance``,
        rad/N); None (default): the rail has no such port. Rails whose :meth:`support_ports`
        already hold a rotational port (the lateral models) carry the pad rotation themselves."""
        return None

    @classmethod
    def has_waveguide_matrices(cls) -> bool:
        """Whether the model gives M, D, G, K_R (else only closed-form waves or Green's function)."""
        return cls.matrices is not RailModel.matrices

    @classmethod
    def has_waves(cls) -> bool:
        """Whether :meth:`free_waves` works: waveguide matrices, or the model's own waves."""
        return cls.has_waveguide_matrices() or cls.free_waves is not RailModel.free_waves

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.params})"


#: relative tolerance below which two per-support values count as equal (mirror symmetry, uniformity)
SUPPORT_VALUE_RTOL = 1e-12


@dataclass(frozen=True)
class SupportValues:
    """Per-support parameters (arrays of length N, SI units per support).

    A continuous foundation uses per-length values: per-support value / spacing (docs/theory/conventions.md).
    A field may hold one value standing for every support (length 1); :meth:`broadcast` expands it.
    """

    pad_stiffness: NDArray
    pad_loss_factor: NDArray
    sleeper_mass: NDArray
    ballast_stiffness: NDArray
    ballast_loss_factor: NDArray
    pad_rotational_stiffness: NDArray

    @property
    def count(self) -> int:
        """Number of supports N."""
        return int(np.size(self.pad_stiffness))

    def fields(self) -> dict[str, NDArray]:
        """The per-support arrays by field name, in declaration order."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}

    def mean(self) -> SupportValues:
        """The uniform support whose values are the means over all supports."""
        return SupportValues(*(np.array([np.mean(v)]) for v in self.fields().values()))

    def scaled(self, factor: float) -> SupportValues:
        """Stiffnesses and masses times ``factor`` (e.g. 1/spacing for per-length values)."""
        return SupportValues(
            self.pad_stiffness * factor,
            self.pad_loss_factor,
            self.sleeper_mass * factor,
            self.ballast_stiffness * factor,
            self.ballast_loss_factor,
            self.pad_rotational_stiffness * factor,
        )

    def broadcast(self, count: int | None = None) -> SupportValues:
        """Every field as an array of ``count`` supports (default :attr:`count`); length-1 fields repeat."""
        count = self.count if count is None else int(count)
        return SupportValues(*(np.broadcast_to(np.asarray(v), (count,)) for v in self.fields().values()))

    def take(self, index: Any) -> SupportValues:
        """The supports at ``index`` (integer indices, a slice or a boolean mask), each field at least 1-D."""
        return SupportValues(*(np.atleast_1d(np.broadcast_to(np.asarray(v), (self.count,))[index])
                               for v in self.fields().values()))

    def replace(self, **columns: Any) -> SupportValues:
        """A copy with the named fields replaced (e.g. ``replace(pad_stiffness=k)``)."""
        unknown = set(columns) - set(self.fields())
        if unknown:
            raise TypeError(f"SupportValues has no field {sorted(unknown)[0]!r}")
        return dataclasses.replace(self, **columns)

    def concatenate(self, *others: SupportValues) -> SupportValues:
        """These supports followed by those of ``others``, field by field."""
        parts = [self, *others]
        return SupportValues(*(np.concatenate([np.broadcast_to(np.asarray(getattr(v, name)), (v.count,))
                                               for v in parts]) for name in self.fields()))

    def is_uniform(self, rtol: float = SUPPORT_VALUE_RTOL) -> bool:
        """True when every field has one value for all supports (to ``rtol``)."""
        return all(np.allclose(np.asarray(v), np.asarray(v).flat[0], rtol=rtol, atol=0) for v in self.fields().values())

    def is_mirror_symmetric(self, mirror: NDArray, rtol: float = SUPPORT_VALUE_RTOL) -> bool:
        """True when support ``i`` and support ``mirror[i]`` have the same values (to ``rtol``), for all ``i``."""
        full = self.broadcast()
        return all(np.allclose(v, v[mirror], rtol=rtol, atol=0) for v in full.fields().values())


class SupportLaw(ABC):
    """Dynamic stiffness of a support as seen from the rail's support ports."""

    name: ClassVar[str]
    description: ClassVar[str]
    reference: ClassVar[str] = ""
    #: ``track.*`` keys this law reads, dotted below ``track`` (e.g. ``"pad.stiffness"``); None:
    #: undeclared, so keys below ``track`` other than the track builder's are not checked
    parameter_names: ClassVar[tuple[str, ...] | None] = None

    @abstractmethod
    def dynamic_stiffness(
        self, omega: NDArray, values: SupportValues, ports: tuple[SupportPort, ...]
    ) -> NDArray:
        """Port dynamic stiffness matrices, shape (F, N, p, p), N/m per support (or N/m^2 per length).

        ``p`` is the number of ports; supports are independent of each other.
        """

    def sleeper_transfer(self, omega: NDArray, values: SupportValues, ports: tuple[SupportPort, ...]) -> NDArray:
        """Sleeper displacement per port displacement, shape (F, N, p) (eq. 2.19); zeros if no sleeper."""
        return np.zeros((np.size(omega), values.count, len(ports)), dtype=complex)


class DamperModel(ABC):
    """A rail damper: a point impedance clamped to the rail, one per entry of ``offsets`` in every span.

    Constructed from its config node (``track.damper``: ``model``, ``offsets`` and the model's own
    parameters; ``prefix`` names the node in errors). ``offsets`` (m, >= 0) place one damper per
    entry in every span, measured from each support in +z (docs/theory/dampers.md). The damper
    pushes on the rail with -Z(omega) y, y the rail's displacement along its excitation direction
    (the rail head, vertical), like a wheel (:class:`railfw.solvers.base.Attachments`).
    """

    name: ClassVar[str]
    description: ClassVar[str]
    reference: ClassVar[str] = ""
    #: parameter names this model reads besides ``model`` and ``offsets``
    parameter_names: ClassVar[tuple[str, ...]] = ()

    def __init__(self, params: Mapping[str, Any], prefix: str = "track.damper") -> None:
        self.params = dict(params)
        self.prefix = prefix
        raw = params.get("offsets")
        if (not isinstance(raw, list | tuple) or not raw
                or any(isinstance(a, bool) or not isinstance(a, int | float) or not np.isfinite(a) or a < 0
                       for a in raw)):
            raise ConfigError(f"{prefix}.offsets", raw, "a list of positions (m, >= 0) from each support in +z, "
                              "one damper per entry in every span")
        if len(set(float(a) for a in raw)) != len(raw):
            raise ConfigError(f"{prefix}.offsets", list(raw), "distinct positions")
        self.offsets = np.sort(np.asarray(raw, dtype=float))

    @abstractmethod
    def dynamic_stiffness(self, omega: NDArray) -> NDArray:
        """Z (F,) complex, N/m, of one damper at angular frequencies ``omega`` (rad/s)."""

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.params})"


__all__ += ["DamperModel"]


class WheelModel(ABC):
    """A wheel as seen from the rail: its point receptance at the contact (thesis 6.2.3; docs/theory/wheels.md).

    Constructed from its parameters (the ``vehicle.wheel.*`` keys, without ``model``), validated
    in the constructor (:class:`~railfw.errors.ConfigError` naming the full key); nothing is
    computed there. Instances must be picklable (solves run in worker processes). The contact
    spring is not part of the wheel: it is added by the vehicle (``vehicle.contact.*``).
    """

    name: ClassVar[str]
    description: ClassVar[str]
    reference: ClassVar[str] = ""
    #: keys this model reads below ``vehicle.wheel`` (besides ``model``)
    parameter_names: ClassVar[tuple[str, ...]]
    #: keys it accepts and deliberately leaves unused, so that presets written for another model still apply
    ignored_parameter_names: ClassVar[tuple[str, ...]] = ()

    def __init__(self, params: Mapping[str, Any]) -> None:
        self.params = dict(params)

    @abstractmethod
    def receptance(self, omega: NDArray) -> NDArray:
        """Point receptance alpha_W (F,) complex, m/N, at the contact, along the rail's excitation direction."""

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.params})"


class Study(ABC):
    """A computation from a validated configuration to an :class:`xarray.Dataset`, in two steps.

    :meth:`prepare` checks everything the study reads and assembles a *plan* without computing
    (so every bad input is refused before a run directory or a tracking run exists);
    :meth:`compute` turns the plan into the Dataset. The configuration reaching :meth:`prepare` is
    a plain dict that :func:`railfw.config.validation.validate` has checked once already (unknown
    keys, the run settings, the capability flags below); a study never validates it again.
    :meth:`run` is the two steps together. The built-in studies are the examples
    (``railfw/studies/``); the contract is the same for a third-party study (``railfw.studies``
    entry-point group, docs/design.md).
    """

    name: ClassVar[str]
    description: ClassVar[str]
    #: ``study.*`` keys this study reads (``name`` included); None: undeclared, ``study.*`` not checked
    config_keys: ClassVar[tuple[str, ...] | None] = None
    #: capability flag: the study reads ``track.random.*`` (a random track); others refuse the node
    reads_random_track: ClassVar[bool] = False
    #: capability flag: the study computes one realisation of ``track.random.*`` where
    #: ``track.random.sample`` is set (it passes the seed to :func:`railfw.assembly.track.build_track`)
    random_realisation: ClassVar[bool] = False
    #: top-level config nodes of this study's own (name -> the keys it reads), e.g. ``calibration``;
    #: refused in a configuration of any other study
    config_nodes: ClassVar[dict[str, tuple[str, ...]]] = {}
    #: result variables a ``study.uncertainty`` Monte Carlo samples (:mod:`railfw.studies.uncertainty`);
    #: empty: the study takes no ``study.uncertainty``
    uncertainty_outputs: ClassVar[tuple[str, ...]] = ()

    @classmethod
    def check_rail_model(cls, rail_cls: type[RailModel]) -> None:
        """Refuse (:class:`~railfw.errors.ConfigError` on ``rail.model``) a rail model class this
        study cannot work with; called by the validator before :meth:`prepare`. Default: any rail."""

    @abstractmethod
    def prepare(self, cfg: Mapping[str, Any]) -> Any:
        """Check what the study reads in ``cfg`` (plain dict) and return its plan; compute nothing.

        Errors are :class:`~railfw.errors.ConfigError` naming the key. The plan is picklable
        and holds everything :meth:`compute` needs (no reference back to ``cfg`` is required).
        """

    @abstractmethod
    def compute(self, plan: Any, progress: bool = False) -> Any:
        """The result Dataset of a plan from :meth:`prepare` (README, "Results"); ``progress``
        shows a progress bar on long runs."""

    def run(self, cfg: Mapping[str, Any], progress: bool = False) -> Any:
        """:meth:`prepare` then :meth:`compute`."""
        return self.compute(self.prepare(cfg), progress=progress)

    def summary(self, dataset: Any) -> dict[str, float]:
        """Scalar summary metrics of a result (logged to MLflow); empty by default."""
        return {}

    def result_params(self, dataset: Any) -> dict[str, str]:
        """Values found by the run, logged to MLflow as params after it (e.g. fitted values); none by default."""
        return {}

    def result_files(self, dataset: Any) -> dict[str, str]:
        """Text files (name -> content) written into the run folder beside ``result.nc`` and kept with
        the MLflow run (e.g. ``fitted.yaml``); none by default."""
        return {}

    def plot(self, dataset: Any, path: Any) -> Any:
        """Draw ``dataset`` into the PNG ``path`` and return the path; None (default): the
        receptance plot is drawn. The built-in studies' plots live in :mod:`railfw.results.plots`
        (the results layer sits above the studies), so their hook stays None."""
        return None


# --- noise building blocks: roughness and radiation (docs/theory/noise.md) -----------------------

__all__ += ["RoughnessModel", "RadiationModel"]


class RoughnessModel(ABC):
    """A roughness spectrum in one-third-octave wavelength bands (docs/theory/noise.md#roughness).

    Constructed from the mapping of its parameters (``prefix`` is the config node it came from, e.g.
    ``study.roughness.rail``, used in error messages); validated in the constructor.
    """

    name: ClassVar[str]
    description: ClassVar[str]
    reference: ClassVar[str] = ""
    #: parameter names this model reads besides ``model``
    parameter_names: ClassVar[tuple[str, ...]] = ()

    def __init__(self, params: Mapping[str, Any], prefix: str = "roughness") -> None:
        self.params = dict(params)
        self.prefix = prefix

    @abstractmethod
    def spectrum(self, wavelength_bands: NDArray) -> NDArray:
        """Band levels, dB re 1 um, of the one-third-octave wavelength bands centred at ``wavelength_bands`` (m)."""

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.params})"


class RadiationModel(ABC):
    """Sound power radiated per unit mean-square velocity of a vibrating track component.

    Normalisation (docs/theory/noise.md#radiation): W = P(f) <v^2>, with <v^2> the time-averaged
    (mean-square, i.e. |v|^2 / 2 for amplitude |v|) normal velocity of the component, spatially
    averaged. P is in W/(m/s)^2 per metre of rail for the rail, per sleeper for sleepers and per
    wheel for wheels.
    """

    name: ClassVar[str]
    description: ClassVar[str]
    reference: ClassVar[str] = ""
    #: parameter names this model reads besides ``model``
    parameter_names: ClassVar[tuple[str, ...]] = ()
    #: components the model may describe: "rail" (per metre), "sleeper" (per sleeper), "wheel" (per wheel)
    applies_to: ClassVar[tuple[str, ...]] = ("rail", "sleeper")

    def __init__(self, params: Mapping[str, Any], prefix: str = "radiation") -> None:
        self.params = dict(params)
        self.prefix = prefix

    @abstractmethod
    def sound_power_per_velocity(self, frequency: NDArray) -> NDArray:
        """P(f) (W/(m/s)^2, per metre of rail or per sleeper) at frequencies ``frequency`` (Hz)."""

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.params})"
