"""The half car's body: the static load of each axle, the pitch inertia and the seat."""

from __future__ import annotations

from dataclasses import replace

import pytest

from quartercar.errors import ParameterError
from quartercar.parameters.halfcar import SEAT_BEHIND_FRONT_AXLE, HalfCar, Seat, half_car


def test_each_axle_carries_its_corners_sprung_share() -> None:
    car = half_car()
    # moments about the rear and the front axle of the body's weight M g at the CG
    g = car.front.g
    assert car.mass * g * car.b / car.wheelbase == pytest.approx(car.front.m1 * g, rel=1e-14)
    assert car.mass * g * car.a / car.wheelbase == pytest.approx(car.rear.m1 * g, rel=1e-14)
    assert car.a + car.b == pytest.approx(car.wheelbase, rel=1e-15)


def test_pitch_inertia_and_seat_defaults() -> None:
    car = half_car()
    assert car.pitch_inertia == pytest.approx(0.9 * car.mass * car.a * car.b, rel=1e-14)
    # the seat 1.05 m behind the front axle: x ahead of the CG = a - 1.05
    assert car.seat_x == pytest.approx(car.a - SEAT_BEHIND_FRONT_AXLE, rel=1e-14)
    assert replace(car, seat=Seat(x=-0.2)).seat_x == -0.2


def test_bad_half_car_is_refused_by_path() -> None:
    car = half_car()
    with pytest.raises(ParameterError, match=r"vehicle\.wheelbase") as info:
        HalfCar(front=car.front, rear=car.rear, wheelbase=-1.0)
    assert info.value.path == "vehicle.wheelbase"
    with pytest.raises(ParameterError, match=r"vehicle\.dynamic_index"):
        HalfCar(front=car.front, rear=car.rear, wheelbase=3.0, dynamic_index=0.0)
    with pytest.raises(ParameterError, match=r"vehicle\.rear"):
        HalfCar(front=car.front, rear="rear", wheelbase=3.0)
