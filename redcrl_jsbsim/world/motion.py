"""Motion models of targets and threats, advanced one decision period at a time.

Every model exposes the same plain float attributes (``e``, ``n`` in metres,
``speed`` in m/s, ``heading`` in radians from north clockwise, ``ve``, ``vn``
in m/s) so the env reads them without calls; ``advance(dt)`` moves it.
Headings follow the aircraft convention so bearings compare directly.
"""

from __future__ import annotations

import math
from typing import Protocol, Sequence

import numpy as np

TAU = 2.0 * math.pi


class Motion(Protocol):
    e: float
    n: float
    speed: float
    heading: float
    ve: float
    vn: float
    moving: bool

    def advance(self, dt: float) -> None: ...


class _Kinematics:
    """Shared state; subclasses set velocity through :meth:`_set_velocity`."""

    __slots__ = ("e", "n", "speed", "heading", "ve", "vn", "moving")

    def __init__(self, e: float, n: float, speed: float, heading: float) -> None:
        self.e, self.n = float(e), float(n)
        self._set_velocity(float(speed), float(heading))
        self.moving = True

    def _set_velocity(self, speed: float, heading: float) -> None:
        self.speed = speed
        self.heading = heading % TAU
        self.ve = speed * math.sin(self.heading)
        self.vn = speed * math.cos(self.heading)


class Stationary(_Kinematics):
    """Does not move (mountains, fixed radars, a parked target)."""

    __slots__ = ()

    def __init__(self, e: float, n: float) -> None:
        super().__init__(e, n, 0.0, 0.0)
        self.moving = False

    def advance(self, dt: float) -> None:
        pass


class ConstantVelocity(_Kinematics):
    """Straight line at constant speed and heading."""

    __slots__ = ()

    def advance(self, dt: float) -> None:
        self.e += self.ve * dt
        self.n += self.vn * dt


class Route(_Kinematics):
    """Drives through ``points`` (the first is the start) at constant speed.

    At the last point it stops (``stop``), heads back to the first and repeats
    (``loop``), or runs the route backwards and forwards (``reverse``). A
    threat's patrol is a looping route.
    """

    __slots__ = ("points", "at_end", "_target", "_step")

    def __init__(self, points: Sequence[tuple[float, float]], speed: float, at_end: str) -> None:
        if at_end not in _AT_END:
            raise ValueError(f"at_end must be stop, loop or reverse, got {at_end!r}")
        self.points = [(float(e), float(n)) for e, n in points]
        self.at_end = at_end
        self._target, self._step = 1, 1
        legs = sum(math.dist(a, b) for a, b in zip(self.points, self.points[1:]))
        super().__init__(*self.points[0], speed, 0.0)
        if len(self.points) < 2 or legs == 0.0 or speed == 0.0:
            self._stop()
        else:
            self._aim()

    def _stop(self) -> None:
        self._set_velocity(0.0, self.heading)
        self.moving = False

    def _aim(self) -> None:
        """Point the velocity at the current target point."""
        te, tn = self.points[self._target]
        if te != self.e or tn != self.n:
            self._set_velocity(self.speed, math.atan2(te - self.e, tn - self.n))

    def _next_target(self) -> bool:
        """Advance the target index; False when the route has ended."""
        last = len(self.points) - 1
        nxt = self._target + self._step
        if 0 <= nxt <= last:
            self._target = nxt
            return True
        return _AT_END[self.at_end](self)

    def _loop_to_start(self) -> bool:
        self._target = 0
        return True

    def _turn_back(self) -> bool:
        self._step = -self._step
        self._target += self._step
        return True

    def _route_ended(self) -> bool:
        return False

    def advance(self, dt: float) -> None:
        if not self.moving:
            return
        remaining = self.speed * dt
        for _ in range(4 * len(self.points) + 4):  # a bounded walk over legs shorter than one step
            te, tn = self.points[self._target]
            de, dn = te - self.e, tn - self.n
            dist = math.hypot(de, dn)
            if dist > remaining:
                self.e += de * (remaining / dist)
                self.n += dn * (remaining / dist)
                return
            self.e, self.n = te, tn
            remaining -= dist
            if not self._next_target():
                self._stop()
                return
            self._aim()


_AT_END = {"stop": Route._route_ended, "loop": Route._loop_to_start, "reverse": Route._turn_back}
"""What a route does at its last point, by the scenario's ``at_end``."""


class RandomHeading(_Kinematics):
    """Constant speed; every ``interval_s`` the heading changes by U(-max_change, max_change).

    The turns are drawn from the env's generator, so a seed fixes them. At the
    zone boundary the entity bounces back inside (mirror reflection).
    """

    __slots__ = ("interval_s", "max_change", "rng", "half_e", "half_n", "_until_turn")

    def __init__(
        self,
        e: float,
        n: float,
        speed: float,
        heading: float,
        interval_s: float,
        max_change: float,
        rng: np.random.Generator,
        half_extent: tuple[float, float],
    ) -> None:
        super().__init__(e, n, speed, heading)
        self.interval_s, self.max_change, self.rng = float(interval_s), float(max_change), rng
        self.half_e, self.half_n = float(half_extent[0]), float(half_extent[1])
        self._until_turn = self.interval_s

    def advance(self, dt: float) -> None:
        self._until_turn -= dt
        if self._until_turn <= 1e-9:
            self._until_turn += self.interval_s
            turn = float(self.rng.uniform(-self.max_change, self.max_change))
            self._set_velocity(self.speed, self.heading + turn)
        self.e += self.ve * dt
        self.n += self.vn * dt
        if abs(self.e) > self.half_e:
            self.e = math.copysign(2.0 * self.half_e, self.e) - self.e
            self._set_velocity(self.speed, -self.heading)
        if abs(self.n) > self.half_n:
            self.n = math.copysign(2.0 * self.half_n, self.n) - self.n
            self._set_velocity(self.speed, math.pi - self.heading)
