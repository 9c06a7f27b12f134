"""The players' strategies as objects (Sec. 5): ``Pi_P(V)``, ``Pi_P(Ve(t))``, ``Gamma_P(V)`` and speed schedules.

Pursuers (``controls(x, y, t, speed) -> (u1, u2)``, ``speed`` the evader's current maximum speed):

* :class:`PartitionStrategy` ``(speed=V)``: ``Pi_P(V)``, the feedback of the fixed partition ``P(V)``
  (Table 1, all quadrants; on the DS a seeded random choice between the two tied rotations).
* :class:`USPursuitPursuer`: ``Pi_P(V)`` with the pursuit law where it rotates beside the y-axis (for
  sampled-data play).
* :class:`InstantaneousPartitionStrategy`: ``Pi_P(Ve(t))``, the partition of the evader's
  *instantaneous* speed (the strategy Theorem 2 is about).

Evaders (the :class:`~verify.paper.game.protocols.Evader` protocol: a speed ``schedule``, the world
``heading(x, y, theta, t, speed)`` of the run and the feedback's ``branch``):

* :class:`EvaderStrategy` ``(speed=V)``: ``Gamma_P(V)``, Eq. (8) for ``P(V)``: run along ``grad V`` of
  that partition's synthesis; ``speed=None`` plays ``Gamma_P(Ve(t))``, the synthesis of the schedule's
  current speed (piecewise-constant schedules only). In Region III and on the US that synthesis is
  not optimal for the evader: see :mod:`verify.paper.game.synthesis`.
* :class:`StraightLineEvader`: given controls, one fixed direction in the realistic space (an
  :class:`~verify.paper.game.protocols.OpenLoopEvader`).

Every class here implements its protocol of :mod:`verify.paper.game.protocols` (the pursuers
:class:`~verify.paper.game.protocols.Pursuer`, the schedules :class:`~verify.paper.game.protocols.SpeedSchedule`).
Schedules give the evader's instantaneous maximum speed ``Ve(t)``, its integral (the distance run,
in closed form) and the times where it jumps (events of the simulator).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from verify.paper.params import GameParameters, ParameterError
from verify.paper.game.partition import Partition
from verify.paper.game.protocols import FeedbackEvader, OpenLoopEvader
from verify.paper.game.synthesis import Synthesis
from derivations.model import wheel_map
from derivations.symbols import b, nu, omega

__all__ = ["PartitionStrategy", "BandedPartitionStrategy", "PursuitStrategy", "USPursuitPursuer",
           "InstantaneousPartitionStrategy", "EvaderStrategy",
           "StraightLineEvader", "ConstantSpeed", "SwitchingSpeed", "DegradingSpeed"]


# ----- speed schedules -------------------------------------------------------------------------------
@dataclass(frozen=True)
class ConstantSpeed:
    """``Ve(t) = value``."""

    value: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.value) and self.value >= 0):
            raise ParameterError(f"ConstantSpeed.value: must be a finite number >= 0, got {self.value!r}")

    def __call__(self, t):
        """The speed at times ``t``."""
        return np.full(np.shape(t), self.value, dtype=float)

    def distance(self, t0, tau):
        """``int_{t0}^{t0+tau} Ve``."""
        return self.value * np.asarray(tau, float)

    def next_change(self, t):
        """The first jump time after ``t`` (``inf``: none)."""
        return np.full(np.shape(t), np.inf)

    @property
    def max_speed(self) -> float:
        """The largest speed the schedule takes."""
        return self.value

    @property
    def piecewise_constant(self) -> bool:
        """Constant between its jump times."""
        return True


@dataclass(frozen=True)
class SwitchingSpeed:
    """Piecewise constant: ``speeds[k]`` on ``[times[k-1], times[k])`` (``times`` increasing, one fewer than speeds).

    With ``period`` set, the pattern repeats: ``Ve(t) = Ve(t mod period)`` (then every time must lie in ``(0, period)``).
    """

    times: tuple[float, ...]
    speeds: tuple[float, ...]
    period: float | None = None

    def __post_init__(self) -> None:
        if len(self.speeds) != len(self.times) + 1:
            raise ParameterError("SwitchingSpeed.speeds: need exactly one more speed than switching times")
        if any(b <= a for a, b in zip(self.times, self.times[1:])):
            raise ParameterError("SwitchingSpeed.times: must be strictly increasing")
        if any(not (math.isfinite(v) and v >= 0) for v in self.speeds):
            raise ParameterError(f"SwitchingSpeed.speeds: every speed must be finite and >= 0, got {self.speeds}")
        if self.period is not None and not (self.period > 0 and all(0 < t < self.period for t in self.times)):
            raise ParameterError("SwitchingSpeed.period: must be > 0 and exceed every switching time")

    def _local(self, t):
        t = np.asarray(t, float)
        if self.period is None:
            return t, np.zeros_like(t)
        k = np.floor(t / self.period)
        return t - k * self.period, k * self.period

    def __call__(self, t):
        """The speed at times ``t``."""
        u, _ = self._local(t)
        return np.asarray(self.speeds, float)[np.searchsorted(self.times, u, side="right")]

    def distance(self, t0, tau):
        """``int_{t0}^{t0+tau} Ve`` (the simulator never lets ``tau`` cross a jump, so one speed suffices)."""
        return self(t0) * np.asarray(tau, float)

    def next_change(self, t):
        """The first jump time strictly after ``t`` (``inf``: none)."""
        t = np.asarray(t, float)
        u, base = self._local(t)
        edges = np.asarray(self.times + ((self.period,) if self.period is not None else ()), float)
        if edges.size == 0:
            return np.full(np.shape(t), np.inf)
        k = np.searchsorted(edges, u, side="right")
        nxt = np.where(k < edges.size, base + edges[np.minimum(k, edges.size - 1)], np.inf)
        # at an edge up to rounding, base + edge can round back to t itself: take the following edge then
        for _ in range(2):
            stuck = np.isfinite(nxt) & (nxt <= t)
            if not stuck.any():
                break
            k = np.where(stuck, k + 1, k)
            wrap = k >= edges.size
            if self.period is not None:
                base = np.where(stuck & wrap, base + self.period, base)
                k = np.where(wrap, k - edges.size, k)
                nxt = np.where(stuck, base + edges[k], nxt)
            else:
                nxt = np.where(stuck & wrap, np.inf, np.where(stuck, base + edges[np.minimum(k, edges.size - 1)], nxt))
        return nxt

    @property
    def max_speed(self) -> float:
        """The largest speed the schedule takes."""
        return max(self.speeds)

    @property
    def piecewise_constant(self) -> bool:
        """Constant between its jump times."""
        return True


@dataclass(frozen=True)
class DegradingSpeed:
    """A battery or fatigue model: ``Ve(t) = v_min + (v0 - v_min) exp(-t / tau)``."""

    v0: float
    v_min: float
    tau: float

    def __post_init__(self) -> None:
        if not (0 <= self.v_min <= self.v0 and self.tau > 0):
            raise ParameterError("DegradingSpeed: need 0 <= v_min <= v0 and tau > 0")

    def __call__(self, t):
        """The speed at times ``t``."""
        return self.v_min + (self.v0 - self.v_min) * np.exp(-np.asarray(t, float) / self.tau)

    def distance(self, t0, tau):
        """``int_{t0}^{t0+tau} Ve`` in closed form."""
        t0, tau = np.asarray(t0, float), np.asarray(tau, float)
        return self.v_min * tau - (self.v0 - self.v_min) * self.tau * np.exp(-t0 / self.tau) * np.expm1(-tau / self.tau)

    def next_change(self, t):
        """No jumps."""
        return np.full(np.shape(t), np.inf)

    @property
    def max_speed(self) -> float:
        """The largest speed the schedule takes (at ``t = 0``)."""
        return self.v0

    @property
    def piecewise_constant(self) -> bool:
        """Continuously varying."""
        return False


# ----- pursuers ---------------------------------------------------------------------------------------
@dataclass
class PartitionStrategy:
    """``Pi_P(V)``: the pursuer's wheel speeds from the partition ``P(V)``; ``seed`` fixes the DS choices."""

    params: GameParameters
    speed: float
    seed: int = 0
    _rng: np.random.Generator = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self.partition = Partition.from_params(self.params, self.speed)
        self._rng = np.random.default_rng(self.seed)

    def controls(self, x, y, t=None, speed=None) -> tuple[np.ndarray, np.ndarray]:
        """``(u1, u2)`` at states ``(x, y)``; ``nan`` inside the capture disc (``t`` and ``speed`` are not used)."""
        return _partition_controls(self.partition, x, y, self._rng)

    def name(self) -> str:
        """``Pi_P(V)`` with the number."""
        return f"Pi_P({self.speed:g})"


def _partition_controls(partition: Partition, x, y, rng, speed=None) -> tuple[np.ndarray, np.ndarray]:
    c = partition.classify(x, y, speed=speed, margins=False)
    return partition.choose_on_ds(x, c.region, c.u1, c.u2, rng)


@dataclass
class BandedPartitionStrategy:
    """``Pi_P(V)`` regularised on the US: straight while ``|x| < band`` beyond ``y_c`` (both half-planes of ``y``).

    As printed (Table 1) the law is ill-posed there: both sides rotate toward the axis and the closed
    loop stalls (the Filippov average of the two rotations, see ``value-bounds``); inside the band the
    pursuer drives along its heading (forward where ``y > 0``, backward where ``y < 0``).
    """

    params: GameParameters
    speed: float
    band: float
    seed: int = 0

    def __post_init__(self) -> None:
        if not self.band > 0:
            raise ParameterError(f"band: must be > 0, got {self.band}")
        self._paper = PartitionStrategy(self.params, self.speed, self.seed)

    def controls(self, x, y, t=None, speed=None) -> tuple[np.ndarray, np.ndarray]:
        """``(u1, u2)`` at states ``(x, y)``."""
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        u1, u2 = self._paper.controls(x, y)
        on = (np.abs(x) < self.band) & (np.abs(y) >= self._paper.partition.surfaces.y_c)
        drive = np.where(y >= 0, 1.0, -1.0) * self.params.Vp_max
        return np.where(on, drive, u1), np.where(on, drive, u2)

    def name(self) -> str:
        """``Pi_P(V)`` with the band."""
        return f"Pi_P({self.speed:g}) with a US band {self.band:g}"


@dataclass
class PursuitStrategy:
    """A continuous pursuit law (not the paper's): turn toward the evader's bearing off the axis of travel, at the full
    turn rate beyond ``phi0`` and proportionally inside it, driving at the largest speed the turn leaves (Eq. (2):
    ``|nu| = Vp - b |omega|``); forward when the evader is ahead (``y >= 0``), backward when it is behind.

    Well posed in closed loop (no chattering on the US), it gives ``value-bounds`` a guarantee where the
    bang-bang laws stall in sampled data.
    """

    params: GameParameters
    phi0: float = 0.2

    def __post_init__(self) -> None:
        if not 0 < self.phi0 <= math.pi / 2:
            raise ParameterError(f"phi0: must satisfy 0 < phi0 <= pi/2, got {self.phi0}")

        W = wheel_map()
        inv = W.matrix.inv() * sp.Matrix([nu, omega])   # (u1, u2) from (nu, omega): Eq. (2) inverted
        self._wheels = sp.lambdify((nu, omega, b), list(inv), "numpy")

    def controls(self, x, y, t=None, speed=None) -> tuple[np.ndarray, np.ndarray]:
        """``(u1, u2)`` at states ``(x, y)``."""
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        Vp, b = self.params.Vp_max, self.params.b
        ahead = np.where(y >= 0, 1.0, -1.0)
        bearing = np.arctan2(x, ahead * y)   # clockwise off the axis of travel
        om = -ahead * np.clip(bearing / self.phi0, -1.0, 1.0) * Vp / b
        nu = ahead * (Vp - b * np.abs(om))
        u1, u2 = self._wheels(nu, om, b)
        return np.asarray(u1, float), np.asarray(u2, float)

    def name(self) -> str:
        """``pursuit`` with its gain angle."""
        return f"pursuit law (phi0 = {self.phi0:g})"


@dataclass
class USPursuitPursuer:
    """``Pi_P(V)`` (Table 1) regularised beside the y-axis: where Pi_P rotates in place and the evader's bearing off
    the axis of travel (front or back) is below ``phi0``, the continuous pursuit law of
    :class:`PursuitStrategy` (turn toward the bearing, proportionally inside ``phi0``, at the
    largest forward speed the turn leaves); the paper's feedback everywhere else (so straight in Region I and on the
    US). For sampled-data play.

    Why: as printed, Pi_P stalls in sampled data where both sides of the US rotate toward it (``value-bounds``'
    filippov-stall), and a drive-straight band on the US
    (:class:`BandedPartitionStrategy`) still stalls against ``Gamma_P`` at the corner
    ``(0, y_c)``, where Region III meets the segment Y of Region I (the state chatters across the axis with no net
    progress). Against the evader's best play a pure pursuit closes the distance only down to ``r* = b / tan S``
    (``Vp = Ve sqrt(1 + b^2 / r^2)``), which lies below ``y_c = l / rho_v`` exactly where the barrier is open
    (``rho_v rho_d < tan S``); near the boundary the margin is thin and the closing slow.
    """

    params: GameParameters
    speed: float
    phi0: float = 0.2
    seed: int = 0

    def __post_init__(self) -> None:
        self._paper = PartitionStrategy(self.params, self.speed, self.seed)
        self._pursuit = PursuitStrategy(self.params, self.phi0)

    def controls(self, x, y, t=None, speed=None) -> tuple[np.ndarray, np.ndarray]:
        """``(u1, u2)`` at states ``(x, y)``."""
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        u1, u2 = self._paper.controls(x, y)
        near = (np.abs(np.arctan2(x, np.abs(y))) < self.phi0) & (u1 != u2)
        if near.any():
            p1, p2 = self._pursuit.controls(x[near], y[near])
            u1, u2 = np.array(u1, float), np.array(u2, float)
            u1[near], u2[near] = p1, p2
        return u1, u2

    def name(self) -> str:
        """What it is."""
        return (f"Pi_P({self.speed:g}) with the pursuit law (phi0 = {self.phi0:g}) where Pi_P rotates within "
                f"{self.phi0:g} rad of the axis")


@dataclass
class InstantaneousPartitionStrategy:
    """``Pi_P(Ve(t))``: the controls of the partition of the evader's current maximum speed (Sec. 5)."""

    params: GameParameters
    seed: int = 0

    def __post_init__(self) -> None:
        self._partitions: dict[float, Partition] = {}
        self._rng = np.random.default_rng(self.seed)

    def partition(self, speed: float) -> Partition:
        """``P(speed)``, built once per speed."""
        key = float(speed)
        if key not in self._partitions:
            self._partitions[key] = Partition.from_params(self.params, key)
        return self._partitions[key]

    def controls(self, x, y, t=None, speed=None) -> tuple[np.ndarray, np.ndarray]:
        """``(u1, u2)`` of ``P(speed)`` at states ``(x, y)`` (``speed``: one value or one per state)."""
        if speed is None:
            raise ValueError("speed: Pi_P(Ve(t)) needs the evader's current speed")
        x, y, sp = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float), np.asarray(speed, float))
        # one code path, every state in the partition of its own speed: a state's controls do not depend on which
        # other states share the call (the simulator batches games and trial states)
        return _partition_controls(self.partition(self.params.Ve_max), x, y, self._rng, speed=sp)

    def name(self) -> str:
        """``Pi_P(Ve(t))``."""
        return "Pi_P(Ve(t))"


# ----- evaders ----------------------------------------------------------------------------------------
@dataclass
class EvaderStrategy(FeedbackEvader):
    """``Gamma_P(V)``: run along ``grad V`` of ``P(V)``'s synthesis at the schedule's speed.

    ``speed=None``: ``Gamma_P(Ve(t))``, the synthesis of the evader's current speed (one synthesis
    per speed value, so the schedule must be piecewise constant). A feedback evader of
    :mod:`verify.paper.game.protocols`: :meth:`direction_at` in the reduced frame, :meth:`branch` the
    synthesis family.
    """

    params: GameParameters
    speed: float | None
    schedule: object = None

    def __post_init__(self) -> None:
        if self.schedule is None:
            if self.speed is None:
                raise ValueError("schedule: Gamma_P(Ve(t)) needs a speed schedule")
            self.schedule = ConstantSpeed(self.speed)
        if self.speed is None and not self.schedule.piecewise_constant:
            raise ValueError("schedule: Gamma_P(Ve(t)) needs a piecewise-constant schedule (one synthesis per speed)")
        self._syntheses: dict[float, Synthesis] = {}
        if self.speed is not None:
            self._syntheses[float(self.speed)] = Synthesis.from_params(self.params, self.speed)

    @property
    def synthesis(self) -> Synthesis:
        """The synthesis of ``P(speed)`` (fixed-partition evaders only)."""
        return self._synthesis_for(self.speed)

    def _synthesis_for(self, v: float) -> Synthesis:
        key = float(v)
        if key not in self._syntheses:
            self._syntheses[key] = Synthesis.from_params(self.params, key)
        return self._syntheses[key]

    def direction(self, x, y, t=0.0) -> tuple[np.ndarray, np.ndarray]:
        """``(sin v2, cos v2)`` at states ``(x, y)`` and times ``t`` (reduced frame, Eq. (8)), at the schedule's speed."""
        x, y, t = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float), np.asarray(t, float))
        return self.direction_at(x, y, t, None if self.speed is not None else self.schedule(t))

    def direction_at(self, x, y, t, speed) -> tuple[np.ndarray, np.ndarray]:
        """``(sin v2, cos v2)`` at states ``(x, y)`` for the evader's current speed ``speed`` (used by
        ``Gamma_P(Ve(t))`` only; ``Gamma_P(V)`` runs ``P(V)``'s synthesis at any speed)."""
        if self.speed is not None:
            return self.synthesis.value(x, y).evader_direction
        x, y, sp = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float), np.asarray(speed, float))
        sx, cy = np.empty(x.shape), np.empty(x.shape)
        for v in np.unique(sp):
            m = sp == v
            sx[m], cy[m] = self._synthesis_for(v).value(x[m], y[m]).evader_direction
        return sx, cy

    def mode(self, x, y, t=0.0) -> np.ndarray:
        """:meth:`branch` at the schedule's speed at times ``t``."""
        x, y, t = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float), np.asarray(t, float))
        return self.branch(x, y, t, None if self.speed is not None else self.schedule(t))

    def branch(self, x, y, t, speed, games=None) -> np.ndarray:
        """The branch of the feedback at states ``(x, y)``: the synthesis family (and the speed for ``Gamma_P(Ve(t))``).

        The direction is smooth while the branch is unchanged; the simulator ends a segment where it changes.
        """
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        sp = np.full(x.shape, float(self.speed)) if self.speed is not None else np.broadcast_to(
            np.asarray(speed, float), x.shape)
        fam = np.empty(x.shape, np.int64)
        for v in np.unique(sp):
            m = sp == v
            fam[m] = self._synthesis_for(v).value(x[m], y[m]).family
        return fam * 10**9 + np.round(sp * 1e6).astype(np.int64)

    def controls(self, x, y, t=0.0) -> tuple[np.ndarray, np.ndarray]:
        """``(v1, v2)`` at states ``(x, y)`` and time ``t``: speed and direction clockwise from the heading."""
        sx, cy = self.direction(x, y, t)
        return self.schedule(np.broadcast_to(t, np.shape(sx))), np.arctan2(sx, cy) % (2 * math.pi)

    def name(self) -> str:
        """``Gamma_P(V)`` with the number."""
        return "Gamma_P(Ve(t))" if self.speed is None else f"Gamma_P({self.speed:g})"


@dataclass(frozen=True)
class StraightLineEvader(OpenLoopEvader):
    """Given controls: the evader runs in the fixed realistic-space direction ``angle`` (radians, counter-
    clockwise from the world x-axis) at the schedule's speed (an open-loop evader of :mod:`verify.paper.game.protocols`)."""

    angle: float
    schedule: object

    @property
    def world_direction(self) -> np.ndarray:
        """The unit vector of the run."""
        return np.array([math.cos(self.angle), math.sin(self.angle)])

    def world_heading(self, t, games=None) -> tuple[np.ndarray, np.ndarray]:
        """:attr:`world_direction` at every time ``t``."""
        shape = np.shape(t)
        return np.full(shape, math.cos(self.angle)), np.full(shape, math.sin(self.angle))

    def name(self) -> str:
        """``straight line`` with the heading."""
        return f"straight line at {self.angle:.4g} rad"
