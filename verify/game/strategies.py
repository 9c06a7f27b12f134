"""The players' strategies as objects (Sec. 5): ``Pi_P(V)``, ``Gamma_P(V)`` and evader speed schedules.

``PartitionStrategy(speed=V)`` is the pursuer's feedback from the partition ``P(V)``
(Table 1, all quadrants; on the DS a seeded random choice between the two tied
rotations). ``EvaderStrategy(speed=V)`` is the evader's optimal feedback for ``P(V)``
(Eq. (8): run along ``grad V`` of that partition's synthesis) at the speed its schedule
gives (in Region III and on the US that synthesis is not optimal for the evader: see
:mod:`verify.game.synthesis`). Schedules give the evader's instantaneous maximum speed ``Ve(t)``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..params import GameParameters
from .partition import Partition, Region
from .synthesis import Synthesis

__all__ = ["PartitionStrategy", "EvaderStrategy", "ConstantSpeed", "SwitchingSpeed", "DegradingSpeed"]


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

    def controls(self, x, y) -> tuple[np.ndarray, np.ndarray]:
        """``(u1, u2)`` at states ``(x, y)``; ``nan`` inside the capture disc."""
        c = self.partition.classify(x, y)
        u1, u2 = c.u1.copy(), c.u2.copy()
        ds = c.region == Region.DS
        if ds.any():
            a, b = self.partition.ds_controls(np.asarray(x, float)[ds] if np.ndim(x) else x,
                                              self._rng.random(int(ds.sum())) < 0.5)
            u1[ds], u2[ds] = a, b
        return u1, u2


@dataclass(frozen=True)
class ConstantSpeed:
    """``Ve(t) = value``."""

    value: float

    def __call__(self, t):
        """The speed at times ``t``."""
        return np.full(np.shape(t), self.value, dtype=float)


@dataclass(frozen=True)
class SwitchingSpeed:
    """Piecewise constant: ``speeds[k]`` on ``[times[k-1], times[k])`` (``times`` increasing, one fewer than speeds)."""

    times: tuple[float, ...]
    speeds: tuple[float, ...]

    def __post_init__(self) -> None:
        if len(self.speeds) != len(self.times) + 1:
            raise ValueError("speeds: need exactly one more speed than switching times")
        if any(b <= a for a, b in zip(self.times, self.times[1:])):
            raise ValueError("times: must be strictly increasing")

    def __call__(self, t):
        """The speed at times ``t``."""
        return np.asarray(self.speeds, float)[np.searchsorted(self.times, np.asarray(t, float), side="right")]


@dataclass(frozen=True)
class DegradingSpeed:
    """A battery or fatigue model: ``Ve(t) = v_min + (v0 - v_min) exp(-t / tau)``."""

    v0: float
    v_min: float
    tau: float

    def __post_init__(self) -> None:
        if not (0 <= self.v_min <= self.v0 and self.tau > 0):
            raise ValueError("DegradingSpeed: need 0 <= v_min <= v0 and tau > 0")

    def __call__(self, t):
        """The speed at times ``t``."""
        return self.v_min + (self.v0 - self.v_min) * np.exp(-np.asarray(t, float) / self.tau)


@dataclass
class EvaderStrategy:
    """``Gamma_P(V)``: the evader runs along ``grad V`` of ``P(V)``'s synthesis at the schedule's speed."""

    params: GameParameters
    speed: float
    schedule: object = None

    def __post_init__(self) -> None:
        self.synthesis = Synthesis.from_params(self.params, self.speed)
        if self.schedule is None:
            self.schedule = ConstantSpeed(self.speed)

    def controls(self, x, y, t=0.0) -> tuple[np.ndarray, np.ndarray]:
        """``(v1, v2)`` at states ``(x, y)`` and time ``t``: speed and direction clockwise from the heading."""
        F = self.synthesis.value(x, y)
        sx, cy = F.evader_direction
        return self.schedule(np.broadcast_to(t, np.shape(F.V))), np.arctan2(sx, cy) % (2 * math.pi)
