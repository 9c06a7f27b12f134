"""Escape behind a closed barrier (Theorem 4, Lemma 7): the region contiguous to the UP and an evader that stays out.

Where the barrier closes (``rho_v >= tan S / rho_d``, Lemma 7) the barrier is the tangent to the capture circle
at the BUP ``l (sin S, cos S)`` and meets the y-axis at ``y_c = l / cos S = l / rho_v``; with its mirror images the
region contiguous to the UP is ``C = conv(disc of radius l, (0, y_c), (0, -y_c))`` (the front and back "lenses"
with the disc). Its support function over the admissible normals (the unit vectors ``n`` with ``|n_y| <= rho_v``,
at the angle ``beta`` from the heading in ``[S, pi - S]`` or its mirror) is ``l``, so the margin

    ``m(q) = max_{|n_y| <= rho_v} n . q - l = r cos(d(s)) - l``   (``d(s)`` the angle from the bearing ``s`` to that set)

is positive exactly outside ``C``.

:class:`SupportLineEvader` runs at full speed along the maximizing normal ``n*`` (radially away where
``|cos s| <= rho_v``; along the BUP tangent's normal, ``beta = +-S`` or ``+-(pi - S)``, inside the pursuer's cones).
By Danskin's theorem and Eq. (1) (``n . qdot = -nu n_y + omega (n_x y - n_y x) + Ve n . w``), against every pursuer
control with ``|nu| + b |omega| <= Vp`` (Eq. (2)):

    ``dm/dt >= Ve - max(Vp |n*_y|, (Vp / b) |q x n*|)``,

which is ``>= 0`` wherever ``|q x n*| <= rho_v b``. Where that fails the margin exceeds
``eps* = rho_v b / tan S - l`` (:func:`escape_margin`), which is ``>= 0`` exactly where the barrier closes. Hence
behind a closed barrier ``m(t) >= min(m(0), eps*)``: the evader is never captured, whatever the pursuer does.
Where the barrier is open, ``eps* < 0`` and nothing is guaranteed (the pursuer captures: ``theorem-4``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from verify.paper.params import GameParameters, ParameterError, usable_part_angle
from verify.paper.game.protocols import FeedbackEvader
from verify.paper.game.strategies import ConstantSpeed

__all__ = ["SupportLineEvader", "RadialEvader", "support_margin", "escape_margin", "margin_rate_lower_bound"]


def _bearing(x, y):
    """The bearing ``s`` (clockwise from the heading, ``x = r sin s``, ``y = r cos s``), the radius, and the cone data:
    ``fold`` = the angle from the nearest heading ray (front ``0`` or back ``pi``), in ``[0, pi/2]``."""
    x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
    r = np.hypot(x, y)
    s = np.arctan2(x, y)
    fold = np.minimum(np.abs(s), math.pi - np.abs(s))
    return x, y, r, fold


def support_margin(params: GameParameters, x, y, speed: float | None = None) -> np.ndarray:
    """``m(q) = r cos(max(0, S - fold)) - l``: positive exactly outside ``conv(disc, (0, +-y_c))`` (see the module).

    ``speed``: the evader's speed (default ``Ve_max``), which fixes ``S = arccos(speed / Vp_max)``.
    """
    S = usable_part_angle((params.Ve_max if speed is None else speed) / params.Vp_max)
    _, _, r, fold = _bearing(x, y)
    return r * np.cos(np.maximum(0.0, S - fold)) - params.l


def escape_margin(params: GameParameters, speed: float | None = None) -> float:
    """``eps* = rho_v b / tan S - l``: the margin the evader of :class:`SupportLineEvader` keeps behind the barrier.

    ``eps* >= 0`` iff ``rho_v >= tan S / rho_d`` (Lemma 7's closing condition, multiplied by ``l / tan S > 0``).
    """
    rv = (params.Ve_max if speed is None else speed) / params.Vp_max
    return rv * params.b / math.tan(usable_part_angle(rv)) - params.l


def _normal(params: GameParameters, x, y, speed: float | None):
    """The maximizing admissible normal ``n*`` (reduced frame) and the branch code (0 radial, 1-4 the cone normals)."""
    S = usable_part_angle((params.Ve_max if speed is None else speed) / params.Vp_max)
    x, y, r, fold = _bearing(x, y)
    cone = fold < S
    side = np.where(x >= 0, 1.0, -1.0)          # on the axis the evader breaks to the right
    front = y >= 0
    beta = side * np.where(front, S, math.pi - S)
    with np.errstate(invalid="ignore", divide="ignore"):
        nx = np.where(cone, np.sin(beta), x / r)
        ny = np.where(cone, np.cos(beta), y / r)
    code = np.where(cone, np.where(front, 1, 3) + (side < 0), 0).astype(np.int64)
    return nx, ny, code


def margin_rate_lower_bound(params: GameParameters, x, y, speed: float | None = None) -> np.ndarray:
    """``min`` over the wheel box of ``d(n* . q)/dt`` with the evader running along ``n*`` at ``speed``:
    ``Ve - max(Vp |n*_y|, (Vp / b) |n*_x y - n*_y x|)`` (Eq. (1) is affine in the wheels, so the minimum is at a
    vertex of ``|nu| + b |omega| <= Vp``). A lower bound of ``dm/dt`` by Danskin's theorem."""
    V = params.Ve_max if speed is None else speed
    x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
    nx, ny, _ = _normal(params, x, y, speed)
    Vp, b = params.Vp_max, params.b
    return V - np.maximum(Vp * np.abs(ny), (Vp / b) * np.abs(nx * y - ny * x))


@dataclass(eq=False)
class SupportLineEvader(FeedbackEvader):
    """The escape evader behind the barrier: full speed along the admissible normal that maximizes ``n . q``
    (see the module; ``speed`` defaults to ``Ve_max``).

    Branches: 0 radially away (``|cos s| <= rho_v``), 1/2 the front cone's right/left normal (``beta = +-S``),
    3/4 the back cone's (``beta = +-(pi - S)``); the direction is smooth within a branch.
    """

    params: GameParameters
    speed: float | None = None
    schedule: object = None

    def __post_init__(self) -> None:
        v = self.params.Ve_max if self.speed is None else float(self.speed)
        if not 0 < v < self.params.Vp_max:
            raise ParameterError(f"speed: must satisfy 0 < speed < Vp_max = {self.params.Vp_max}, got {v}")
        self.speed = v
        if self.schedule is None:
            self.schedule = ConstantSpeed(v)

    def direction_at(self, x, y, t=None, speed=None) -> tuple[np.ndarray, np.ndarray]:
        """``(sin v2, cos v2) = n*`` at states ``(x, y)`` (``nan`` at the origin)."""
        nx, ny, _ = _normal(self.params, x, y, self.speed)
        return nx, ny

    def direction(self, x, y) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`direction_at` as a plain function of the state (for the sampled loop's ``reduced_evader``)."""
        return self.direction_at(x, y)

    def branch(self, x, y, t=None, speed=None, games=None) -> np.ndarray:
        """The branch code (see the class)."""
        return _normal(self.params, x, y, self.speed)[2]

    def name(self) -> str:
        """``support-line evader``."""
        return "support-line escape evader"


@dataclass(eq=False)
class RadialEvader(FeedbackEvader):
    """The greedy distance maximizer: at full speed directly away from the pursuer (``w = q / |q|``), which maximizes
    ``d|q|/dt`` against every pursuer control (a rotation in place does not change ``|q|``)."""

    params: GameParameters
    speed: float | None = None
    schedule: object = None

    def __post_init__(self) -> None:
        v = self.params.Ve_max if self.speed is None else float(self.speed)
        self.speed = v
        if self.schedule is None:
            self.schedule = ConstantSpeed(v)

    def direction_at(self, x, y, t=None, speed=None) -> tuple[np.ndarray, np.ndarray]:
        """``q / |q|``."""
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        r = np.hypot(x, y)
        with np.errstate(invalid="ignore", divide="ignore"):
            return x / r, y / r

    def direction(self, x, y) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`direction_at` as a plain function of the state."""
        return self.direction_at(x, y)

    def branch(self, x, y, t=None, speed=None, games=None) -> np.ndarray:
        """One smooth branch (off the origin)."""
        return np.zeros(np.shape(x), np.int64)

    def name(self) -> str:
        """``radial evader``."""
        return "radial (distance-greedy) evader"
