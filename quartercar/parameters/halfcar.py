"""The half car (pitch plane): two quarter-car corners on one rigid body.

:class:`HalfCar` holds a front and a rear corner (each a :class:`Vehicle`
whose ``m1`` is the sprung mass that axle carries statically), the
wheelbase, the body's pitch inertia as a dynamic index and the driver's seat
(:class:`Seat`). The body's mass is ``M = m1_front + m1_rear`` and its centre
of gravity lies ``a = L m1_rear / M`` behind the front axle, so that each axle
carries its corner's sprung share; the pitch inertia is ``I_y = DI M a b``
(``b = L - a``): a dynamic index of 1 decouples the two axles, each corner
then moving as its own quarter car. :func:`half_car` is the default whole
vehicle (the paper case's front corner and a pickup's rear; assumed values,
docs/model.md).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

from quartercar.errors import ParameterError
from quartercar.fields import check_fields
from quartercar.parameters.core import NonlinearParams, Vehicle

__all__ = ["SEAT_BEHIND_FRONT_AXLE", "HalfCar", "Seat", "half_car"]

#: Default distance [m] of the driver's seat behind the front axle (assumed).
SEAT_BEHIND_FRONT_AXLE = 1.05


@dataclass(frozen=True)
class Seat:
    """Where the driver sits, relative to the centre of gravity.

    Parameters
    ----------
    x : float or None
        Distance [m] ahead of the centre of gravity (negative: behind it);
        None puts the seat :data:`SEAT_BEHIND_FRONT_AXLE` behind the front
        axle (:meth:`HalfCar.seat_x`).
    y : float
        Distance [m] left of the centre line (the full car's roll lever).
    h : float
        Height [m] above the roll and pitch axes (the lever of the fore-aft
        and lateral accelerations).
    """

    x: float | None = None
    y: float = 0.0
    h: float = 0.6
    _section: ClassVar[str] = "seat"

    def __post_init__(self) -> None:
        check_fields(self)


@dataclass(frozen=True)
class HalfCar:
    """A pitch-plane vehicle: front and rear corners on one rigid body.

    Parameters
    ----------
    front, rear : Vehicle
        The corners: each ``m1`` is the sprung mass the axle carries
        statically [kg]; ``m2``, ``k1``, ``k2``, ``c2``, the contact length
        and the non-linear characteristics are the axle's (two wheels of a
        real axle lumped into one, as a half car does).
    wheelbase : float
        ``L = a + b`` [m].
    dynamic_index : float
        ``I_y / (M a b)`` [-]; 1 decouples the axles.
    seat : Seat
        The driver's seat.
    """

    front: Vehicle
    rear: Vehicle
    wheelbase: float
    dynamic_index: float = 0.9
    seat: Seat = field(default_factory=Seat)
    _section: ClassVar[str] = "vehicle"
    #: The vehicle's kind.
    kind: ClassVar[str] = "half"

    def __post_init__(self) -> None:
        for name in ("front", "rear"):
            if not isinstance(getattr(self, name), Vehicle):
                raise ParameterError(
                    f"vehicle.{name} must be a Vehicle (a corner), "
                    f"got {type(getattr(self, name)).__name__}",
                    path=f"vehicle.{name}",
                )
        if not isinstance(self.seat, Seat):
            raise ParameterError(f"vehicle.seat must be a Seat, got {self.seat!r}")
        check_fields(self)
        if self.front.g != self.rear.g:
            raise ParameterError(
                f"the corners' g differ ({self.front.g:g} and {self.rear.g:g} m/s^2): "
                "one vehicle has one gravity",
                path="vehicle.g",
            )

    @property
    def corners(self) -> tuple[Vehicle, Vehicle]:
        """``(front, rear)``."""
        return self.front, self.rear

    @property
    def mass(self) -> float:
        """Body mass ``M = m1_front + m1_rear`` [kg]."""
        return self.front.m1 + self.rear.m1

    @property
    def a(self) -> float:
        """Distance [m] from the front axle back to the centre of gravity."""
        return self.wheelbase * self.rear.m1 / self.mass

    @property
    def b(self) -> float:
        """Distance [m] from the centre of gravity back to the rear axle."""
        return self.wheelbase - self.a

    @property
    def pitch_inertia(self) -> float:
        """``I_y = DI M a b`` [kg m^2]."""
        return self.dynamic_index * self.mass * self.a * self.b

    @property
    def seat_x(self) -> float:
        """The seat's distance [m] ahead of the centre of gravity."""
        if self.seat.x is not None:
            return self.seat.x
        return self.a - SEAT_BEHIND_FRONT_AXLE


def half_car() -> HalfCar:
    """The default whole vehicle, a pickup (assumed; docs/model.md).

    Front: the paper case's corner (m1 578 kg, m2 69.5 kg, k1 40 kN/m, k2
    200 kN/m, c2 150 N s/m, its non-linear characteristics). Rear: m1 420 kg,
    m2 85 kg, k1 45 kN/m, k2 200 kN/m, c2 150 N s/m, the non-linear
    characteristics of the front with the tyre's static deflection derived
    from its own load. Wheelbase 3.095 m, dynamic index 0.9, seat 1.05 m
    behind the front axle on the centre line, 0.6 m above the axes.
    """
    from quartercar.parameters.assumed import paper_case

    front = paper_case().vehicle
    rear_nonlinear = NonlinearParams(spring_coeffs=front.nonlinear.spring_coeffs)
    rear = Vehicle(m1=420.0, m2=85.0, k1=45_000.0, k2=200_000.0, c2=150.0, nonlinear=rear_nonlinear)
    return HalfCar(front=front, rear=rear, wheelbase=3.095, dynamic_index=0.9, seat=Seat(h=0.6))
