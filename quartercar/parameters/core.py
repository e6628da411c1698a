"""Parameters: vehicle, non-linear characteristics, road and study settings.

All parameters are frozen dataclasses in SI units (speeds in km/h, as the
paper), validated on construction. :func:`paper_case` returns the case of
Lozia & Zdanowicz (2016), the front suspension of an Isuzu D-Max; the values
that the paper's text lost and that quartercar assumes (docs/model.md) are listed in
:data:`ASSUMED` and marked *assumed* wherever they are shown.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace
from typing import Any

from quartercar.errors import ParameterError
from quartercar.parameters.tables import MeasuredTable

#: ISO 8608 road classes: ``S_d(Omega0)`` in m^3/rad at ``Omega0 = 1 rad/m``
#: (the geometric mean of each class). *Assumed*: the paper's values were lost
#: in extraction; these are ISO 8608's class means converted to Omega0 = 1 rad/m.
ISO_CLASSES: dict[str, float] = {
    "A": 1e-6,
    "B": 4e-6,
    "C": 16e-6,
    "D": 64e-6,
    "E": 256e-6,
    "F": 1024e-6,
    "G": 4096e-6,
    "H": 16384e-6,
}


#: Largest number of points of a gamma grid (a guard against typos such as a
#: step of 2e-9 instead of 2e-2).
MAX_GAMMA_POINTS = 10_001


#: Plausible range ``(low, high, unit)`` of every bounded parameter, checked on
#: construction (a value outside is a typo or a unit slip, e.g. grams for
#: kilograms). The bounds are generous: any road vehicle, from a light
#: trailer to a heavy truck axle, lies well inside them.
RANGES: dict[str, tuple[float, float, str]] = {
    "vehicle.m1": (1.0, 1e4, "kg"),
    "vehicle.m2": (1.0, 1e4, "kg"),
    "vehicle.k1": (1e2, 1e8, "N/m"),
    "vehicle.k2": (1e2, 1e8, "N/m"),
    "vehicle.c2": (0.0, 1e5, "N s/m"),
    "vehicle.contact_length": (0.0, 1.0, "m"),
    "vehicle.g": (1.0, 30.0, "m/s^2"),
    "nonlinear.tyre_b3": (-1e10, 1e10, "N/m^3"),
    "nonlinear.tyre_static_deflection": (1e-4, 0.5, "m"),
    "nonlinear.friction_smoothing": (1e-5, 1.0, "m/s"),
    "nonlinear.damper_knee": (1e-3, 10.0, "m/s"),
    "nonlinear.damper_post_knee_ratio": (0.01, 10.0, "-"),
    "nonlinear.compression_factor": (0.01, 10.0, "-"),
    "nonlinear.rebound_factor": (0.01, 10.0, "-"),
    "nonlinear.damper_smoothing": (0.0, 1.0, "m/s"),
    "nonlinear.contact_smoothing": (0.0, 0.01, "m"),
    "road.sd0": (1e-9, 1.0, "m^3/rad"),
    "road.waviness": (0.5, 5.0, "-"),
    "road.wavelength_min": (0.0, 1e3, "m"),
    "road.length": (1.0, 1e6, "m"),
    "study.gamma_max": (0.0, 10.0, "-"),
    "study.travel_limit": (1e-3, 1.0, "m"),
}

#: Largest ``|a_n| (0.1 m)^n`` [N] of a spring polynomial term: 10 MN at 10 cm.
SPRING_TERM_MAX = 1e7

#: Largest speed [km/h] of a study.
SPEED_MAX_KMH = 500.0

#: Largest dry friction ``F_T`` as a fraction of the sprung mass's static load ``m1 g``.
FRICTION_MAX_FRACTION = 0.5


def _check_ranges(obj: object) -> None:
    """Each field of ``obj`` listed in :data:`RANGES` inside its plausible range."""
    section = getattr(obj, "_section", type(obj).__name__)
    for key, (low, high, unit) in RANGES.items():
        table, _, name = key.partition(".")
        if table != section:
            continue
        value = getattr(obj, name)
        if not low <= value <= high:
            raise ParameterError(
                f"{key} = {value:g} {unit} is outside its plausible range "
                f"{low:g} to {high:g} {unit}"
            )


def check_friction(friction: float, vehicle: Vehicle, name: str = "nonlinear.friction") -> None:
    """Dry friction ``F_T`` [N] at most :data:`FRICTION_MAX_FRACTION` of ``m1 g``.

    Raises
    ------
    ParameterError
        Naming ``name`` and the largest friction allowed for this vehicle.
    """
    limit = FRICTION_MAX_FRACTION * vehicle.m1 * vehicle.g
    if friction > limit:
        raise ParameterError(
            f"{name} = {friction:g} N exceeds {FRICTION_MAX_FRACTION:g} m1 g = {limit:.4g} N "
            "(a damper that friction locks; expected a few hundred N)"
        )


#: Largest allowed ``|w_k + w_b - 1|`` of a weight set.
WEIGHT_SUM_TOLERANCE = 1e-9


def _check_positive(obj: object, *names: str, allow_inf: bool = False) -> None:
    for name in names:
        value = getattr(obj, name)
        _check_real(obj, name, value)
        if not (value > 0) or (math.isinf(value) and not allow_inf):
            raise ParameterError(
                f"{_qual(obj, name)} must be a positive finite number, got {value!r}"
            )


def _check_nonnegative(obj: object, *names: str) -> None:
    for name in names:
        value = getattr(obj, name)
        _check_real(obj, name, value)
        if not (value >= 0) or math.isinf(value):
            raise ParameterError(
                f"{_qual(obj, name)} must be a non-negative finite number, got {value!r}"
            )


def _check_real(obj: object, name: str, value: Any) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(f"{_qual(obj, name)} must be a number, got {value!r}")
    if math.isnan(value):
        raise ParameterError(f"{_qual(obj, name)} must be a number, got NaN")


def _qual(obj: object, name: str) -> str:
    section = getattr(obj, "_section", type(obj).__name__)
    return f"{section}.{name}"


@dataclass(frozen=True)
class Vehicle:
    """Quarter-car vehicle parameters (linear part).

    Every value must lie in its plausible range (:data:`RANGES`), and the
    derived ``omega01`` and ``c1kr`` must be finite and positive.

    Parameters
    ----------
    m1 : float
        Sprung mass [kg], 1 to 10 000.
    m2 : float
        Unsprung mass [kg], 1 to 10 000.
    k1 : float
        Suspension stiffness [N/m], 1e2 to 1e8.
    k2 : float
        Tyre radial stiffness [N/m], 1e2 to 1e8.
    c2 : float
        Tyre damping [N s/m], 0 to 1e5 (may be zero).
    contact_length : float
        Tyre contact-patch length ``2 l_op`` [m], 0 to 1, of the
        fixed-footprint enveloping filter; zero switches the filter off.
    g : float
        Gravitational acceleration [m/s^2], 1 to 30.
    """

    m1: float
    m2: float
    k1: float
    k2: float
    c2: float
    contact_length: float = 0.20
    g: float = 9.81
    _section = "vehicle"

    def __post_init__(self) -> None:
        _check_positive(self, "m1", "m2", "k1", "k2", "g")
        _check_nonnegative(self, "c2", "contact_length")
        _check_ranges(self)
        # omega01 and c1kr = 2 m1 omega01 (as quartercar.models.linear computes them)
        b = self.m1 * (self.k1 + self.k2) + self.m2 * self.k1
        disc = math.sqrt(max(b * b - 4.0 * self.m1 * self.m2 * self.k1 * self.k2, 0.0))
        omega01 = math.sqrt(2.0 * self.k1 * self.k2 / (b + disc))
        c1kr = 2.0 * self.m1 * omega01
        if not (math.isfinite(omega01) and omega01 > 0 and math.isfinite(c1kr) and c1kr > 0):
            raise ParameterError(
                f"vehicle: the derived omega01 = {omega01:g} rad/s and c1kr = {c1kr:g} N s/m "
                "must be finite and positive (check m1, m2, k1, k2)"
            )

    @property
    def l_op(self) -> float:
        """Half the contact-patch length [m]."""
        return 0.5 * self.contact_length


@dataclass(frozen=True)
class NonlinearParams:
    """Characteristics of the non-linear quarter-car (docs/model.md).

    Parameters
    ----------
    spring_coeffs : tuple of float
        ``(a2, a3, a4, a5)`` of the suspension spring
        ``Fs1(s) = m1 g + k1 s + a2 s^2 + a3 s^3 + a4 s^4 + a5 s^5``, in
        N/m^2, N/m^3, N/m^4, N/m^5; ``s = z2 - z1`` is the compression [m].
        Each term at most 10 MN at 10 cm: ``|a_n| (0.1 m)^n <= 1e7 N``
        (:data:`SPRING_TERM_MAX`).
    tyre_b3 : float
        Cubic tyre coefficient ``b3`` [N/m^3], -1e10 to 1e10; ``b1`` and
        ``b2`` follow from the static load and the tyre stiffness ``k2`` at
        ``delta0``.
    tyre_static_deflection : float
        Static tyre deflection ``delta0`` [m], 1e-4 to 0.5.
    friction : float
        Dry sliding friction force ``F_T`` [N] (zero switches it off), at
        most half the sprung mass's static load, ``0.5 m1 g``
        (:data:`FRICTION_MAX_FRACTION`, checked by :class:`Params`).
    friction_smoothing : float
        ``v_eps`` [m/s], 1e-5 to 1, of the smoothed sign ``tanh(sdot / v_eps)``.
    damper_knee : float
        Knee velocity ``v_k`` [m/s], 1e-3 to 10, of the broken-line damper.
    damper_post_knee_ratio : float
        Slope ratio ``rho`` beyond the knee [-], 0.01 to 10.
    compression_factor : float
        Factor ``kappa_c`` on the damper force in compression [-], 0.01 to 10.
    rebound_factor : float
        Factor ``kappa_r`` on the damper force in rebound [-], 0.01 to 10.
    damper_smoothing : float
        Half-width ``eps_d`` [m/s], 0 to 1, of the compact C2 blend that rounds the
        damper's corners (the knee and the compression/rebound switch); the
        characteristic is exact outside ``|v - corner| < eps_d``; zero gives
        the hard broken line.
    contact_smoothing : float
        Half-width ``eps_c`` [m], 0 to 0.01, of the blend that rounds the tyre's contact
        switch (lift-off at ``delta = 0``); the ``Fz >= 0`` corner is rounded
        over ``k2 * eps_c`` [N]. Zero gives the hard switch. See
        :mod:`quartercar.models.nonlinear`.
    damper_table : MeasuredTable or None
        A measured damper curve (kind ``"damper"``); it replaces the viscous
        broken-line damper, so ``c1`` (gamma), the knee, ``rho`` and the
        kappa factors do not apply. See :mod:`quartercar.parameters.tables`.
    damper_scale : float
        Factor [-] on the damper table's force (the design variable of a
        measured damper); ignored without a table.
    spring_table : MeasuredTable or None
        A measured spring curve about the static equilibrium (kind
        ``"spring"``, stops included); it replaces ``k1`` and the polynomial
        in the suspension force (``k1`` still sets ``c1kr``).
    """

    spring_coeffs: tuple[float, float, float, float] = (0.0, 1.0e6, 0.0, 4.0e8)
    tyre_b3: float = 1.0e6
    tyre_static_deflection: float = 0.035
    friction: float = 150.0
    friction_smoothing: float = 0.01
    damper_knee: float = 0.3
    damper_post_knee_ratio: float = 1.0
    compression_factor: float = 1.0
    rebound_factor: float = 1.0
    damper_smoothing: float = 0.01
    contact_smoothing: float = 1e-4
    damper_table: MeasuredTable | None = None
    damper_scale: float = 1.0
    spring_table: MeasuredTable | None = None
    _section = "nonlinear"

    def __post_init__(self) -> None:
        coeffs = self.spring_coeffs
        if not isinstance(coeffs, (tuple, list)) or len(coeffs) != 4:
            raise ParameterError(
                "nonlinear.spring_coeffs must be a list of 4 numbers [a2, a3, a4, a5], "
                f"got {coeffs!r}"
            )
        for i, c in enumerate(coeffs):
            if isinstance(c, bool) or not isinstance(c, (int, float)) or not math.isfinite(c):
                raise ParameterError(
                    f"nonlinear.spring_coeffs[{i}] must be a finite number, got {c!r}"
                )
        object.__setattr__(self, "spring_coeffs", tuple(float(c) for c in coeffs))
        _check_real(self, "tyre_b3", self.tyre_b3)
        if not math.isfinite(self.tyre_b3):
            raise ParameterError(f"nonlinear.tyre_b3 must be finite, got {self.tyre_b3!r}")
        _check_positive(self, "tyre_static_deflection", "friction_smoothing", "damper_knee")
        _check_positive(self, "damper_post_knee_ratio", "compression_factor", "rebound_factor")
        _check_nonnegative(self, "friction", "damper_smoothing", "contact_smoothing")
        _check_ranges(self)
        for n, c in enumerate(self.spring_coeffs, start=2):
            if abs(c) * 0.1**n > SPRING_TERM_MAX:
                raise ParameterError(
                    f"nonlinear.spring_coeffs[{n - 2}] = a{n} = {c:g} N/m^{n} is outside its "
                    f"plausible range |a{n}| <= {SPRING_TERM_MAX / 0.1**n:g} N/m^{n} "
                    f"({SPRING_TERM_MAX:g} N at 10 cm)"
                )
        _check_positive(self, "damper_scale")
        for name, kind in (("damper_table", "damper"), ("spring_table", "spring")):
            table = getattr(self, name)
            if table is not None and not (isinstance(table, MeasuredTable) and table.kind == kind):
                raise ParameterError(
                    f"nonlinear.{name} must be a {kind} MeasuredTable (or None), "
                    f"got {type(table).__name__}"
                )

    def tyre_coeffs(self, vehicle: Vehicle) -> tuple[float, float, float]:
        """Return ``(b1, b2, b3)`` of ``Fs2(delta) = b1 d + b2 d^2 + b3 d^3``.

        ``b1`` and ``b2`` are fixed by ``Fs2(delta0) = (m1 + m2) g`` and
        ``Fs2'(delta0) = k2``.

        Raises
        ------
        ParameterError
            If the resulting tyre characteristic is not increasing on
            ``[0, delta0]`` (no physical tyre).
        """
        d0 = self.tyre_static_deflection
        load = (vehicle.m1 + vehicle.m2) * vehicle.g
        b3 = self.tyre_b3
        b2 = (vehicle.k2 * d0 - load - 2.0 * b3 * d0**3) / d0**2
        b1 = vehicle.k2 - 2.0 * b2 * d0 - 3.0 * b3 * d0**2
        # the stiffness b1 + 2 b2 d + 3 b3 d^2 must stay positive on [0, delta0]
        stiff = [b1 + 2 * b2 * d + 3 * b3 * d * d for d in (0.0, 0.5 * d0, d0)]
        if min(stiff) <= 0:
            raise ParameterError(
                "nonlinear.tyre_static_deflection and nonlinear.tyre_b3 give a tyre whose "
                f"stiffness is not positive on [0, delta0] (b1={b1:.4g}, b2={b2:.4g}); "
                "expected delta0 close to (m1+m2) g / k2"
            )
        return b1, b2, b3

    @classmethod
    def linear_limit(cls, vehicle: Vehicle) -> NonlinearParams:
        """Non-linear parameters that reduce the model to the linear one."""
        return cls(
            spring_coeffs=(0.0, 0.0, 0.0, 0.0),
            tyre_b3=0.0,
            tyre_static_deflection=(vehicle.m1 + vehicle.m2) * vehicle.g / vehicle.k2,
            friction=0.0,
            damper_post_knee_ratio=1.0,
            compression_factor=1.0,
            rebound_factor=1.0,
            damper_smoothing=0.0,
            contact_smoothing=0.0,
        )


@dataclass(frozen=True)
class Road:
    """A random road per ISO 8608, ``S_d(Omega) = sd0 (Omega/Omega0)^-w``.

    Parameters
    ----------
    sd0 : float
        Roughness ``S_d(Omega0)`` [m^3/rad] at ``Omega0 = 1 rad/m``,
        one-sided, 1e-9 to 1 (ISO class A is 1e-6, H 1.6e-2).
    name : str
        ISO class letter, or ``"custom"``.
    waviness : float
        Exponent ``w`` [-], 0.5 to 5.
    wavelength_min, wavelength_max : float
        Wavelength band [m]; ``0`` and ``inf`` remove the limits;
        ``wavelength_min`` at most 1000.
    band_hz : float
        Upper frequency limit of the analysis [Hz]; ``inf`` removes it.
    length : float
        Length [m] of a time-domain road realisation, 1 to 1e6.
    seed : int
        Seed of the realisation's random phases.
    """

    sd0: float
    name: str = "custom"
    waviness: float = 2.0
    wavelength_min: float = 0.1
    wavelength_max: float = 100.0
    band_hz: float = 80.0
    length: float = 2000.0
    seed: int = 1
    _section = "road"

    def __post_init__(self) -> None:
        _check_positive(self, "sd0", "waviness", "length")
        _check_nonnegative(self, "wavelength_min")
        _check_positive(self, "wavelength_max", "band_hz", allow_inf=True)
        _check_ranges(self)
        if not self.wavelength_max > self.wavelength_min:
            raise ParameterError(
                "road.wavelength_max must be greater than road.wavelength_min, got "
                f"{self.wavelength_max!r} <= {self.wavelength_min!r}"
            )
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise ParameterError(f"road.seed must be a non-negative integer, got {self.seed!r}")
        if not isinstance(self.name, str) or not self.name:
            raise ParameterError(f"road.name must be a non-empty string, got {self.name!r}")

    @classmethod
    def iso(cls, road_class: str, **kwargs: Any) -> Road:
        """Road of ISO 8608 class ``road_class`` ("A" to "H")."""
        key = road_class.upper() if isinstance(road_class, str) else road_class
        if key not in ISO_CLASSES:
            raise ParameterError(
                f"road class must be one of {', '.join(ISO_CLASSES)}, got {road_class!r}"
            )
        return cls(sd0=ISO_CLASSES[key], name=key, **kwargs)

    def with_class(self, road_class: str) -> Road:
        """This road's band and realisation settings with another ISO class."""
        other = Road.iso(road_class)
        return replace(self, sd0=other.sd0, name=other.name)


@dataclass(frozen=True)
class Study:
    """Settings of a damping study (paper sections 6-7).

    Parameters
    ----------
    speeds_kmh : tuple of float
        Vehicle speeds V [km/h], each above 0 and at most 500.
    roads : tuple of str
        ISO classes of the roads studied.
    gamma_min, gamma_max, gamma_step : float
        Grid of relative damping ``gamma = c1 / c1kr`` [-], ``gamma_max`` at
        most 10.
    weights : tuple of (float, float)
        Weight sets ``(w_k, w_b)`` for comfort and safety, each in [0, 1],
        with ``w_k + w_b = 1`` (to :data:`WEIGHT_SUM_TOLERANCE`), so that Qz
        is a percentage.
    travel_limit : float
        Suspension displacement limit ``r_zg`` [m], 1e-3 to 1; the
        constraint is ``6 sigma_uz <= r_zg``.
    """

    speeds_kmh: tuple[float, ...] = (30.0, 60.0, 90.0, 120.0)
    roads: tuple[str, ...] = ("B", "C", "D")
    gamma_min: float = 0.10
    gamma_max: float = 0.60
    gamma_step: float = 0.02
    weights: tuple[tuple[float, float], ...] = ((0.5, 0.5), (0.4, 0.6))
    travel_limit: float = 0.12
    _section = "study"

    def __post_init__(self) -> None:
        speeds = _as_tuple(self, "speeds_kmh", self.speeds_kmh)
        if not speeds:
            raise ParameterError("study.speeds_kmh must hold at least one speed [km/h]")
        for v in speeds:
            if (
                isinstance(v, bool)
                or not isinstance(v, (int, float))
                or not (math.isfinite(v) and v > 0)
            ):
                raise ParameterError(
                    f"study.speeds_kmh must hold positive finite speeds [km/h], got {v!r}"
                )
            if v > SPEED_MAX_KMH:
                raise ParameterError(
                    f"study.speeds_kmh: {v:g} km/h is outside the plausible range 0 to "
                    f"{SPEED_MAX_KMH:g} km/h"
                )
        object.__setattr__(self, "speeds_kmh", tuple(float(v) for v in speeds))
        roads = _as_tuple(self, "roads", self.roads)
        if not roads:
            raise ParameterError("study.roads must hold at least one ISO class")
        for r in roads:
            if not isinstance(r, str) or r.upper() not in ISO_CLASSES:
                raise ParameterError(
                    f"study.roads must hold ISO classes {', '.join(ISO_CLASSES)}, got {r!r}"
                )
        object.__setattr__(self, "roads", tuple(r.upper() for r in roads))
        _check_positive(self, "gamma_min", "gamma_max", "gamma_step", "travel_limit")
        _check_ranges(self)
        if not self.gamma_max > self.gamma_min:
            raise ParameterError(
                "study.gamma_max must be greater than study.gamma_min, got "
                f"gamma_min={self.gamma_min!r}, gamma_max={self.gamma_max!r}"
            )
        if self.gamma_step > self.gamma_max - self.gamma_min:
            raise ParameterError(
                f"study.gamma_step must not exceed gamma_max - gamma_min, got {self.gamma_step!r}"
            )
        n_grid = (self.gamma_max - self.gamma_min) / self.gamma_step + 1
        if n_grid > MAX_GAMMA_POINTS:
            raise ParameterError(
                f"study.gamma_step gives {n_grid:.3g} grid points; at most "
                f"{MAX_GAMMA_POINTS} are allowed (expected a step of at least "
                f"{(self.gamma_max - self.gamma_min) / (MAX_GAMMA_POINTS - 1):.3g})"
            )
        weights = _as_tuple(self, "weights", self.weights)
        if not weights:
            raise ParameterError("study.weights must hold at least one pair [w_k, w_b]")
        checked = []
        for pair in weights:
            if not isinstance(pair, (tuple, list)) or len(pair) != 2:
                raise ParameterError(f"study.weights must hold pairs [w_k, w_b], got {pair!r}")
            for w in pair:
                if isinstance(w, bool) or not isinstance(w, (int, float)) or not (0.0 <= w <= 1.0):
                    raise ParameterError(
                        f"study.weights: each weight must lie in [0, 1], got {pair!r}"
                    )
            if abs(pair[0] + pair[1] - 1.0) > WEIGHT_SUM_TOLERANCE:
                raise ParameterError(
                    f"study.weights: w_k + w_b must equal 1 (Qz is a percentage), "
                    f"got {pair[0]:g} + {pair[1]:g} = {pair[0] + pair[1]:g}"
                )
            checked.append((float(pair[0]), float(pair[1])))
        object.__setattr__(self, "weights", tuple(checked))

    @property
    def gammas(self) -> tuple[float, ...]:
        """The grid of relative damping, ``gamma_min`` to ``gamma_max`` inclusive."""
        n = math.floor((self.gamma_max - self.gamma_min) / self.gamma_step + 1e-9)
        grid = [round(self.gamma_min + i * self.gamma_step, 12) for i in range(n + 1)]
        if self.gamma_max - grid[-1] > 1e-9 * self.gamma_step:
            grid.append(self.gamma_max)
        return tuple(grid)


def _as_tuple(obj: object, name: str, value: Any) -> tuple:
    if isinstance(value, (tuple, list)):
        return tuple(value)
    raise ParameterError(f"{_qual(obj, name)} must be a list, got {value!r}")


@dataclass(frozen=True)
class Params:
    """Everything a run needs: vehicle, non-linear characteristics, road, study.

    Parameters
    ----------
    vehicle : Vehicle
    nonlinear : NonlinearParams
    road : Road
    study : Study
    source : str or None
        The parameter file the values came from (None: built in Python); not
        part of equality.
    source_sha256 : str or None
        The SHA-256 of that file's bytes, recorded when it was read.
    """

    vehicle: Vehicle
    nonlinear: NonlinearParams = field(default_factory=NonlinearParams)
    road: Road = field(default_factory=lambda: Road.iso("C"))
    study: Study = field(default_factory=Study)
    source: str | None = field(default=None, compare=False)
    source_sha256: str | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        for name, cls in (
            ("vehicle", Vehicle),
            ("nonlinear", NonlinearParams),
            ("road", Road),
            ("study", Study),
        ):
            if not isinstance(getattr(self, name), cls):
                raise ParameterError(f"Params.{name} must be a {cls.__name__}")
        # the tyre characteristic must exist for this vehicle
        self.nonlinear.tyre_coeffs(self.vehicle)
        check_friction(self.nonlinear.friction, self.vehicle)


def field_names(cls: type) -> list[str]:
    """Public field names of a parameter dataclass."""
    return [f.name for f in fields(cls) if not f.name.startswith("_")]
